#include "document/weights_job.h"

#include <utility>

#include "common/background_task.h"

namespace posemls::ui {

WeightsJob::WeightsJob(ReadyHandler ready, FailedHandler failed, QObject* parent)
    : QObject(parent),
      ready_(std::move(ready)),
      failed_(std::move(failed)),
      task_(new BackgroundTask(this, QThread::LowPriority)) {
  connect(task_, &BackgroundTask::progressed, this, &WeightsJob::progress);
}

void WeightsJob::start(Mesh rest, Rig rig, DeformOptions options) {
  auto built = std::make_shared<std::shared_ptr<Deformer>>();
  task_->restart(
      [built, rest = std::move(rest), rig = std::move(rig), options](const ProgressCallback& progress) {
        *built = std::make_shared<Deformer>(rest, rig, options, progress);
      },
      [this, built](const QString& error, bool cancelled) {
        if (*built && !cancelled) {
          if (ready_) ready_(std::move(*built));
        } else if (failed_) {
          failed_(cancelled ? tr("cancelled") : error, cancelled);
        }
      });
}

void WeightsJob::cancel() {
  if (!task_->running()) return;
  task_->abandon();
  if (failed_) failed_(tr("cancelled"), true);
}

bool WeightsJob::running() const { return task_->running(); }

}  // namespace posemls::ui
