// The document's scene editing: selection, pose, rig, options, clip and frame, the undo
// commands' restores, and keeping the deformer (weights) in step with the rig.

#include <QElapsedTimer>
#include <algorithm>
#include <exception>
#include <utility>

#include "common/release_on_worker.h"
#include "document/document.h"
#include "document/snapshot_command.h"
#include "document/weights_job.h"
#include "posemls/base/errors.h"
#include "posemls/rig/rig_io.h"
#include "posemls/rig/rig_ops.h"

namespace posemls::ui {

namespace commands {
using PoseCommand = SnapshotCommand<PoseState, kPoseCommand>;
using RigCommand = SnapshotCommand<RigState, kRigCommand>;
using OptionsCommand = SnapshotCommand<DeformOptions, kOptionsCommand>;
}  // namespace commands

namespace {

bool samePosedHandles(const std::vector<PosedHandle>& a, const std::vector<PosedHandle>& b) {
  return std::equal(a.begin(), a.end(), b.begin(), b.end(), [](const PosedHandle& x, const PosedHandle& y) {
    return x.head == y.head && x.tail == y.tail && x.linear == y.linear && x.rotation == y.rotation;
  });
}

bool sameTransform(const LocalTransform& a, const LocalTransform& b) {
  return a.translation == b.translation && a.rotation.coeffs() == b.rotation.coeffs() && a.scale == b.scale;
}

}  // namespace

// ---- Selection ---------------------------------------------------------------------------

void Document::setSelection(std::vector<int> handles) {
  std::vector<int> clean;
  for (int h : handles) {
    if (h < 0 || h >= int(rig().handles.size())) continue;
    std::erase(clean, h);
    clean.push_back(h);
  }
  if (clean == selection_) return;
  selection_ = std::move(clean);
  emit selectionChanged();
}

void Document::selectHandle(int handle, bool add) {
  if (!add) {
    setSelection(handle < 0 ? std::vector<int>{} : std::vector<int>{handle});
    return;
  }
  std::vector<int> next = selection_;
  if (!next.empty() && next.back() == handle) next.pop_back();  // shift-click on the active one deselects it
  else next.push_back(handle);
  setSelection(std::move(next));
}

void Document::remapSelection(const Rig& oldRig) {
  std::vector<int> next;
  for (int h : selection_) {
    if (h < 0 || h >= int(oldRig.handles.size())) continue;
    const int index = rig().find(oldRig.handles[std::size_t(h)].name);
    if (index >= 0) next.push_back(index);
  }
  if (next == selection_) return;
  selection_ = std::move(next);
  emit selectionChanged();
}

// ---- Pose --------------------------------------------------------------------------------

void Document::previewPose(const Pose& pose) {
  if (pose.locals.size() != rig().handles.size()) {
    throw SolveError("pose: " + std::to_string(pose.locals.size()) + " transforms for a rig of " +
                     std::to_string(rig().handles.size()) + " handles");
  }
  pose_ = pose;
  updateDisplay();
  emit poseChanged();
}

void Document::commitPose(const PoseState& before, const QString& text, int mergeKey) {
  if (autoKey_) {
    std::vector<std::string> changed;
    for (std::size_t i = 0; i < pose_.locals.size() && i < before.pose.locals.size(); ++i) {
      if (!sameTransform(pose_.locals[i], before.pose.locals[i])) changed.push_back(rig().handles[i].name);
    }
    if (!changed.empty()) {
      insertPoseKeys(project_->clip(), rig(), pose_, project_->currentFrame, changed);
      emit clipChanged();
    }
  }
  undoStack_.push(new commands::PoseCommand(
      before, poseState(), [this](const PoseState& s) { restorePoseState(s); }, text, mergeKey));
}

void Document::setPose(const Pose& pose, const QString& text, int mergeKey) {
  const PoseState before = poseState();
  previewPose(pose);
  commitPose(before, text, mergeKey);
}

void Document::restorePoseState(const PoseState& state) {
  pose_ = state.pose;
  project_->clip() = state.clip;
  updateDisplay();
  emit clipChanged();
  emit poseChanged();
}

// ---- Rig ---------------------------------------------------------------------------------

void Document::matchPoseToRig(const Rig& oldRig) {
  Pose next = Pose::rest(rig().handles.size());
  for (std::size_t i = 0; i < rig().handles.size(); ++i) {
    const int old = oldRig.find(rig().handles[i].name);
    if (old >= 0 && std::size_t(old) < pose_.locals.size()) next.locals[i] = pose_.locals[std::size_t(old)];
  }
  pose_ = std::move(next);
}

void Document::previewRig(const Rig& rig) {
  validateRig(rig, "rig '" + rig.name + "'");
  const Rig old = std::exchange(project_->rig, rig);
  matchPoseToRig(old);
  refreshDeformerCurrent();
  updateDisplay();
  remapSelection(old);
  emit rigChanged();
  emit poseChanged();
}

void Document::commitRig(const RigState& before, const QString& text, int mergeKey) {
  requestWeights();
  undoStack_.push(new commands::RigCommand(
      before, rigState(), [this](const RigState& s) { restoreRigState(s); }, text, mergeKey));
}

void Document::setRig(const Rig& rig, const QString& text, int mergeKey) {
  const RigState before = rigState();
  previewRig(rig);
  commitRig(before, text, mergeKey);
}

void Document::renameHandle(int index, const QString& name) {
  const RigState before = rigState();
  Rig next = rig();
  const std::string old = index >= 0 && index < int(next.handles.size()) ? next.handles[std::size_t(index)].name : "";
  posemls::renameHandle(next, index, name.trimmed().toStdString());  // throws RigError
  const std::string renamed = next.handles[std::size_t(index)].name;
  if (renamed == old) return;
  for (Clip& clip : project_->clips) {
    if (auto track = clip.tracks.extract(old)) {
      track.key() = renamed;
      clip.tracks.insert_or_assign(renamed, std::move(track.mapped()));
    }
  }
  project_->rig = std::move(next);  // same handles in the same order: the pose stays as it is
  refreshDeformerCurrent();
  emit rigChanged();
  emit clipChanged();
  commitRig(before, tr("Rename '%1'").arg(name));
}

void Document::restoreRigState(const RigState& state) {
  const Rig old = std::exchange(project_->rig, state.rig);
  pose_ = state.pose;
  project_->clips = state.clips;
  refreshDeformerCurrent();
  requestWeights();
  updateDisplay();
  remapSelection(old);
  emit rigChanged();
  emit clipChanged();
  emit poseChanged();
}

// ---- Options, clip, frame -----------------------------------------------------------------

void Document::setOptions(const DeformOptions& options, const QString& text, int mergeKey) {
  const DeformOptions before = project_->deformation;
  restoreOptions(options);
  undoStack_.push(new commands::OptionsCommand(
      before, options, [this](const DeformOptions& o) { restoreOptions(o); }, text, mergeKey));
}

void Document::restoreOptions(const DeformOptions& options) {
  project_->deformation = options;
  if (deformer_) deformer_->setMode(options.mode);
  refreshDeformerCurrent();
  requestWeights();
  updateDisplay();
  emit optionsChanged();
}

void Document::replaceClip(const Clip& clip, const QString& text, int mergeKey) {
  validateClip(clip, "clip '" + clip.name + "'");
  const Clip before = project_->clip();
  restoreClip(clip);
  undoStack_.push(new commands::ClipCommand(before, clip, [this](const Clip& c) { restoreClip(c); },
                                            text, mergeKey));
}

void Document::restoreClip(const Clip& clip) {
  project_->clip() = clip;
  pose_ = sampleClip(project_->clip(), rig(), project_->currentFrame);
  updateDisplay();
  emit clipChanged();
  emit poseChanged();
}

void Document::setCurrentFrame(double frame) {
  const bool moved = frame != project_->currentFrame;
  project_->currentFrame = frame;
  pose_ = sampleClip(project_->clip(), rig(), frame);
  updateDisplay();
  if (moved) emit currentFrameChanged(frame);  // only on a change: receivers may set it back
  emit poseChanged();
}

void Document::setEditingRig(bool on) {
  if (on == editingRig_) return;
  editingRig_ = on;
  updateDisplay();
  emit editingRigChanged(on);
}

// ---- Display and weights ------------------------------------------------------------------

void Document::updateDisplay() {
  const Rig& r = rig();
  if (updateProxy()) return;
  fullStale_ = false;
  timings_ = {0.0, 0.0, rest_.vertexCount()};
  // Normals only for positions that changed: at a million vertices they cost 10-35 ms, and
  // the rest mesh's (shown on opening) came from the reader's thread.
  bool moved = true;
  try {
    if (editingRig_ || r.handles.empty() || pose_.locals.size() != r.handles.size()) {
      globals_.assign(r.handles.size(), Eigen::Affine3f::Identity());
      moved = positions_ != rest_.positions || normals_.size() != rest_.positions.size();
      if (moved) positions_ = rest_.positions;
    } else {
      const Pose solved = solvedPose();
      globals_ = globalTransforms(r, solved);
      if (const Deformer* d = deformer()) {
        QElapsedTimer timer;
        timer.start();
        positions_.resize(rest_.positions.size());
        d->deform(poseRig(r, solved), positions_);
        timings_.deformMs = double(timer.nsecsElapsed()) * 1e-6;
        emit deformed(timings_.deformMs);
      } else {
        moved = false;  // the last positions stay until the weights arrive
      }
    }
  } catch (const std::exception& e) {
    // A failed deformation (a non-finite result names its handle) shows the rest mesh and
    // the message, never NaN positions that draw nothing.
    positions_ = rest_.positions;
    moved = true;
    emit errorOccurred(QString::fromStdString(e.what()));
  }
  if (moved) {
    QElapsedTimer normalsTimer;
    normalsTimer.start();
    normalIndex_->compute(positions_, normals_);
    timings_.normalsMs = double(normalsTimer.nsecsElapsed()) * 1e-6;
  }
  emit positionsChanged();
}

std::string Document::weightsKey() const {
  const DeformOptions& o = options();
  Rig weighted = rig();
  weighted.ikChains.clear();  // the chains do not change the weights
  return rigToJsonText(weighted) + "|" + std::to_string(o.weights.alpha) + "|" + std::to_string(int(o.weights.distance)) +
         "|" + std::to_string(o.weights.knnNeighbours) + "|" + std::to_string(o.frameWeight) + "|" +
         falloffName(o.weights.falloff) + "|" + std::to_string(o.weights.band) + "|" + std::to_string(o.weights.reach);
}

void Document::refreshDeformerCurrent() {
  deformerCurrent_ = deformer_ && !rig().handles.empty() && deformerKey_ == weightsKey();
}

void Document::requestWeights() {
  if (rig().handles.empty()) {
    if (weightsJob_->running()) weightsJob_->cancel();
    requestedKey_.clear();
    deformerCurrent_ = false;
    return;
  }
  const std::string key = weightsKey();
  if (deformer_ && key == deformerKey_) {  // back to what the deformer has (an undo, say)
    if (weightsJob_->running()) weightsJob_->cancel();
    requestedKey_.clear();
    deformerCurrent_ = true;
    return;
  }
  deformerCurrent_ = false;
  if (weightsJob_->running() && key == requestedKey_) return;
  requestedKey_ = key;
  weightsJob_->start(rest_, rig(), options(), firstFrameRequest());
  emit weightsStarted();
}

void Document::acceptDeformer(BuiltDeformer built) {
  // The replaced deformer (its weights: hundreds of MB at a million vertices) is freed on
  // a worker, not in the middle of the event loop.
  releaseOnWorker(std::exchange(deformer_, nullptr));
  deformer_ = std::move(built.deformer);
  const bool sameMode = deformer_->options().mode == options().mode;
  deformer_->setMode(options().mode);
  deformerKey_ = std::exchange(requestedKey_, std::string());
  refreshDeformerCurrent();
  if (!sameMode || !showPrecomputedFrame(built)) updateDisplay();
  emit weightsFinished(true, {});
}

FirstFrameRequest Document::firstFrameRequest() const {
  if (editingRig_ || rig().handles.empty() || pose_.locals.size() != rig().handles.size()) return {};
  try {
    return {poseRig(rig(), solvedPose()), normalIndex_};
  } catch (const std::exception&) {
    return {};  // the arrival deforms on the GUI thread and reports the problem
  }
}

bool Document::showPrecomputedFrame(BuiltDeformer& built) {
  if (built.posed.empty() || built.positions.size() != rest_.positions.size() || !deformer() || editingRig_ ||
      interacting() || pose_.locals.size() != rig().handles.size())
    return false;
  try {
    const Pose solved = solvedPose();
    if (!samePosedHandles(poseRig(rig(), solved), built.posed)) return false;
    globals_ = globalTransforms(rig(), solved);
  } catch (const std::exception&) {
    return false;  // updateDisplay reports it
  }
  fullStale_ = showingProxy_ = false;
  positions_ = std::move(built.positions);
  normals_ = std::move(built.normals);
  timings_ = {built.deformMs, built.normalsMs, rest_.vertexCount()};
  emit deformed(timings_.deformMs);
  emit positionsChanged();
  return true;
}

void Document::weightsFailed(const QString& message, bool cancelled) {
  requestedKey_.clear();
  emit weightsFinished(false, cancelled ? tr("cancelled") : message);
}

bool Document::computingWeights() const { return weightsJob_->running(); }

void Document::cancelWeights() { weightsJob_->cancel(); }

std::vector<float> Document::influence(int handle) const {
  const Deformer* d = deformer();
  if (!d || handle < 0 || std::size_t(handle) >= d->weights().handleCount) return {};
  const float* w = d->weights().weightsOf(std::size_t(handle));
  return std::vector<float>(w, w + d->weights().vertexCount);
}

}  // namespace posemls::ui
