#include "document/weights_service.h"

#include <utility>

#include "common/release_on_worker.h"

namespace posemls::ui {

WeightsService::WeightsService(QObject* parent)
    : QObject(parent),
      job_(new WeightsJob([this](BuiltDeformer built) { accept(std::move(built)); },
                          [this](const QString& message, bool cancelled) { failed(message, cancelled); }, this)) {
  connect(job_, &WeightsJob::progress, this, &WeightsService::progress);
}

bool WeightsService::holdsFor(const Rig& rig, const DeformOptions& options) const {
  return deformer_ && !rig.handles.empty() && deformer_->weightsHoldFor(rig.deformationHandles(), options);
}

void WeightsService::update(const Mesh& rest, const Rig& rig, const DeformOptions& options, FirstFrameRequest first) {
  frameOptions_ = options;
  if (rig.handles.empty()) {
    cancel();
    current_ = false;
    return;
  }
  if (holdsFor(rig, options)) {  // an edit the weights do not depend on, or back to them (an undo)
    cancel();
    deformer_->setFrameOptions(options);
    current_ = true;
    return;
  }
  current_ = false;
  std::vector<Handle> handles = rig.deformationHandles();
  if (requested_ && job_->running() && sameWeightOptions(options.weights, requestedOptions_) &&
      sameWeightInputs(handles, requestedHandles_))
    return;  // that build is running already
  requested_ = true;
  requestedHandles_ = handles;
  requestedOptions_ = options.weights;
  job_->start(rest, std::move(handles), options, std::move(first));
  emit started();
}

void WeightsService::refresh(const Rig& rig, const DeformOptions& options) {
  current_ = holdsFor(rig, options);
  if (current_) deformer_->setFrameOptions(options);
}

void WeightsService::install(std::shared_ptr<Deformer> deformer, const Rig& rig, const DeformOptions& options) {
  cancel();
  releaseOnWorker(std::exchange(deformer_, std::move(deformer)));
  frameOptions_ = options;
  current_ = holdsFor(rig, options);
  if (current_) deformer_->setFrameOptions(options);
}

void WeightsService::clear() {
  cancel();
  releaseOnWorker(std::exchange(deformer_, nullptr));
  current_ = false;
}

void WeightsService::accept(BuiltDeformer built) {
  requested_ = false;
  // The replaced deformer (its weights: hundreds of MB at a million vertices) is freed on
  // a worker, not in the middle of the event loop.
  releaseOnWorker(std::exchange(deformer_, std::move(built.deformer)));
  const DeformOptions& builtWith = deformer_->options();
  if (builtWith.mode != frameOptions_.mode || builtWith.frameWeight != frameOptions_.frameWeight)
    built.positions.clear();  // the first frame was deformed in settings changed since
  deformer_->setFrameOptions(frameOptions_);
  current_ = true;
  emit ready(built);
  emit finished(true, {});
}

void WeightsService::failed(const QString& message, bool cancelled) {
  requested_ = false;
  emit finished(false, cancelled ? tr("cancelled") : message);
}

bool WeightsService::computing() const { return job_->running(); }

void WeightsService::cancel() {
  requested_ = false;
  job_->cancel();  // the failed handler hears "cancelled" when a build ran
}

std::vector<float> WeightsService::influence(int handle) const {
  const Deformer* d = current();
  if (!d || handle < 0 || std::size_t(handle) >= d->weights().handleCount) return {};
  const float* w = d->weights().weightsOf(std::size_t(handle));
  return std::vector<float>(w, w + d->weights().vertexCount);
}

}  // namespace posemls::ui
