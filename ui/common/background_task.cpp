#include "common/background_task.h"

#include <exception>

namespace posemls::ui {

BackgroundTask::BackgroundTask(QObject* parent, QThread::Priority priority) : QObject(parent), priority_(priority) {}

BackgroundTask::~BackgroundTask() {
  abandon();
  for (const QPointer<QThread>& thread : threads_) {
    if (thread) thread->wait();
  }
}

bool BackgroundTask::start(Work work, Done done) {
  if (run_) return false;
  launch(std::move(work), std::move(done));
  return true;
}

void BackgroundTask::restart(Work work, Done done) {
  abandon();
  launch(std::move(work), std::move(done));
}

void BackgroundTask::launch(Work work, Done done) {
  auto run = std::make_shared<Run>();
  run_ = run;
  done_ = std::move(done);
  QThread* thread = QThread::create([this, run, work = std::move(work)]() mutable {
    double reported = -1.0;
    const ProgressCallback progress = [&](double fraction) {
      if (run->cancel) return false;
      if (fraction - reported >= 0.01 || fraction >= 1.0) {
        reported = fraction;
        QMetaObject::invokeMethod(
            this,
            [this, run, fraction] {
              if (run == run_) emit progressed(fraction);
            },
            Qt::QueuedConnection);
      }
      return true;
    };
    QString error;
    bool cancelled = false;
    try {
      work(progress);
    } catch (const Cancelled&) {
      cancelled = true;
    } catch (const std::exception& e) {
      error = QString::fromStdString(e.what());
    } catch (...) {
      error = tr("unexpected error");
    }
    // What the work captured (a copy of a big mesh, say) is freed here, not on the GUI
    // thread, which would otherwise free it with the thread object.
    work = nullptr;
    if (run->cancel) cancelled = true;
    QMetaObject::invokeMethod(
        this, [this, run, error, cancelled] { finish(run, error, cancelled); }, Qt::QueuedConnection);
  });
  thread->setParent(this);
  connect(thread, &QThread::finished, thread, &QObject::deleteLater);
  std::erase_if(threads_, [](const QPointer<QThread>& t) { return t.isNull(); });
  threads_.emplace_back(thread);
  run->thread = thread;
  thread->start(priority_);
}

void BackgroundTask::cancel() {
  if (run_) run_->cancel = true;
}

void BackgroundTask::abandon() {
  if (!run_) return;
  run_->cancel = true;
  run_.reset();
  done_ = nullptr;
}

void BackgroundTask::finish(const std::shared_ptr<Run>& run, const QString& error, bool cancelled) {
  if (run != run_) return;  // abandoned
  run_.reset();
  if (run->thread) run->thread->wait();  // it has left the work: wait for it to end before the next start
  if (Done done = std::move(done_)) done(error, cancelled);
}

}  // namespace posemls::ui
