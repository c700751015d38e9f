#include "document/weights_job.h"

#include <QElapsedTimer>
#include <exception>
#include <utility>

#include "common/background_task.h"
#include "posemls/animation/pose_evaluation.h"

namespace posemls::ui {

WeightsJob::WeightsJob(ReadyHandler ready, FailedHandler failed, QObject* parent)
    : QObject(parent),
      ready_(std::move(ready)),
      failed_(std::move(failed)),
      task_(new BackgroundTask(this, QThread::LowPriority)) {
  connect(task_, &BackgroundTask::progressed, this, &WeightsJob::progress);
}

namespace {

double millisecondsSince(const QElapsedTimer& timer) { return double(timer.nsecsElapsed()) * 1e-6; }

}  // namespace

void WeightsJob::start(Mesh rest, std::vector<Handle> handles, DeformOptions options, FirstFrameRequest first) {
  auto built = std::make_shared<BuiltDeformer>();
  task_->restart(
      [built, rest = std::move(rest), handles = std::move(handles), options,
       first = std::move(first)](const ProgressCallback& progress) {
        built->deformer = std::make_shared<Deformer>(rest, handles, options, progress);
        if (!first.rig || !first.normalIndex) return;
        try {
          QElapsedTimer timer;
          timer.start();
          built->positions.resize(rest.positions.size());
          deformPose(*built->deformer, *first.rig, first.solved, built->positions);
          built->deformMs = millisecondsSince(timer);
          timer.restart();
          first.normalIndex->compute(built->positions, built->normals);
          built->normalsMs = millisecondsSince(timer);
          built->globals = first.globals;
        } catch (const std::exception&) {
          built->positions.clear();  // the GUI thread deforms again and shows the message
        }
      },
      [this, built](const QString& error, bool cancelled) {
        if (built->deformer && !cancelled) {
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
