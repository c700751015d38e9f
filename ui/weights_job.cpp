#include "weights_job.h"

#include <QThread>
#include <exception>
#include <utility>

#include "posemls/progress.h"

namespace posemls::ui {

WeightsJob::WeightsJob(ReadyHandler ready, FailedHandler failed, QObject* parent)
    : QObject(parent), ready_(std::move(ready)), failed_(std::move(failed)) {}

WeightsJob::~WeightsJob() {
  if (current_) current_->cancel = true;
  current_.reset();
  for (const QPointer<QThread>& thread : threads_) {
    if (thread) thread->wait();
  }
}

void WeightsJob::start(Mesh rest, Rig rig, DeformOptions options) {
  if (current_) current_->cancel = true;  // its result will be dropped
  auto run = std::make_shared<Run>();
  current_ = run;
  QThread* thread = QThread::create([this, run, rest = std::move(rest), rig = std::move(rig), options] {
    std::shared_ptr<Deformer> deformer;
    QString error;
    bool cancelled = false;
    double reported = -1.0;
    const ProgressCallback onProgress = [&](double fraction) {
      if (run->cancel) return false;
      if (fraction - reported >= 0.01) {
        reported = fraction;
        QMetaObject::invokeMethod(
            this, [this, run, fraction] { if (run == current_) emit progress(fraction); }, Qt::QueuedConnection);
      }
      return true;
    };
    try {
      deformer = std::make_shared<Deformer>(rest, rig, options, onProgress);
    } catch (const Cancelled&) {
      cancelled = true;
    } catch (const std::exception& e) {
      error = QString::fromStdString(e.what());
    }
    if (run->cancel) cancelled = true;
    QMetaObject::invokeMethod(
        this, [this, run, deformer, error, cancelled] { finish(run, deformer, error, cancelled); }, Qt::QueuedConnection);
  });
  thread->setParent(this);
  connect(thread, &QThread::finished, thread, &QObject::deleteLater);
  std::erase_if(threads_, [](const QPointer<QThread>& t) { return t.isNull(); });
  threads_.emplace_back(thread);
  thread->start(QThread::LowPriority);
}

void WeightsJob::cancel() {
  if (!current_) return;
  current_->cancel = true;
  current_.reset();
  if (failed_) failed_(tr("cancelled"), true);
}

void WeightsJob::finish(const std::shared_ptr<Run>& run, std::shared_ptr<Deformer> deformer, const QString& error,
                        bool cancelled) {
  if (run != current_) return;  // stale: a newer build was started, or this one was cancelled
  current_.reset();
  if (deformer) {
    if (ready_) ready_(std::move(deformer));
  } else if (failed_) {
    failed_(cancelled ? tr("cancelled") : error, cancelled);
  }
}

}  // namespace posemls::ui
