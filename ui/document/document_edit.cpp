// The document's scene editing: selection, pose, rig, options, clip and frame, the undo
// commands' restores, and telling the display and the weights what the scene now is.

#include <QElapsedTimer>
#include <algorithm>
#include <exception>
#include <utility>

#include "document/display_state.h"
#include "document/document.h"
#include "document/snapshot_command.h"
#include "document/weights_service.h"
#include "posemls/animation/auto_key.h"
#include "posemls/animation/pose_evaluation.h"
#include "posemls/base/errors.h"
#include "posemls/rig/rig_ops.h"

namespace posemls::ui {

namespace commands {
using PoseCommand = SnapshotCommand<PoseState, kPoseCommand>;
using RigCommand = SnapshotCommand<RigState, kRigCommand>;
using OptionsCommand = SnapshotCommand<DeformOptions, kOptionsCommand>;
}  // namespace commands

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
  else
    next.push_back(handle);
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
  showScene();
  emit poseChanged();
}

void Document::commitPose(const PoseState& before, const QString& text, int mergeKey) {
  if (autoKey_ && before.pose.locals.size() == pose_.locals.size() &&
      !posemls::autoKey(project_->clip(), rig(), before.pose, pose_, project_->currentFrame).empty())
    emit clipChanged();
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
  showScene();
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
  weights_->refresh(project_->rig, options());  // no new weights until the edit is committed
  showScene();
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
  project_->rig = std::move(next);      // same handles in the same order: the pose stays as it is
  weights_->refresh(rig(), options());  // renamed handles keep their weights
  showScene();
  emit rigChanged();
  emit clipChanged();
  commitRig(before, tr("Rename '%1'").arg(name));
}

void Document::addClip(Clip clip, const QString& text, const Rig* rig) {
  validateClip(clip, "clip '" + clip.name + "'");
  for (const Clip& c : project_->clips)
    if (c.name == clip.name) throw ProjectError("the project has a clip '" + clip.name + "' already");
  const RigState before = rigState();
  if (rig) previewRig(*rig);
  project_->clips.push_back(std::move(clip));
  switchToClip(int(project_->clips.size()) - 1);
  commitRig(before, text);
}

void Document::setActiveClip(int index) {
  if (index < 0 || index >= int(project_->clips.size()) || index == project_->activeClip) return;
  const RigState before = rigState();
  switchToClip(index);
  commitRig(before, tr("Show Clip '%1'").arg(QString::fromStdString(project_->clips[std::size_t(index)].name)));
}

void Document::switchToClip(int index) {
  project_->activeClip = index;
  clipPreview_.reset();
  resamplePose();
  showScene();
  emit clipChanged();
  emit poseChanged();
}

void Document::restoreRigState(const RigState& state) {
  const Rig old = std::exchange(project_->rig, state.rig);
  pose_ = state.pose;
  project_->clips = state.clips;
  project_->activeClip = std::clamp(state.activeClip, 0, int(project_->clips.size()) - 1);
  clipPreview_.reset();
  requestWeights();
  showScene();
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
  requestWeights();  // a change of mode or frame weight keeps the weights
  showScene();
  emit optionsChanged();
}

void Document::replaceClip(const Clip& clip, const QString& text, int mergeKey) {
  validateClip(clip, "clip '" + clip.name + "'");
  const Clip before = project_->clip();
  if (clipsEqual(before, clip)) {
    endClipPreview();
    return;
  }
  restoreClip(clip);
  undoStack_.push(new commands::ClipCommand(
      before, clip, [this](const Clip& c) { restoreClip(c); }, text, mergeKey));
}

void Document::restoreClip(const Clip& clip) {
  project_->clip() = clip;
  clipPreview_.reset();
  resamplePose();
  showScene();
  emit clipChanged();
  emit poseChanged();
}

void Document::previewClip(const Clip& preview) {
  clipPreview_ = preview;
  resamplePose();
  showScene();
  emit poseChanged();
}

void Document::endClipPreview() {
  if (!clipPreview_) return;
  clipPreview_.reset();
  resamplePose();
  showScene();
  emit poseChanged();
}

void Document::insertKeys(const std::vector<std::string>& handles) {
  Clip clip = project_->clip();
  insertPoseKeys(clip, rig(), pose_, project_->currentFrame, handles);  // throws RigError for a missing name
  replaceClip(clip, tr("Insert key"));
}

const Clip& Document::shownClip() const { return clipPreview_ ? *clipPreview_ : project_->clip(); }

void Document::resamplePose() { pose_ = sampleClip(shownClip(), rig(), project_->currentFrame); }

void Document::setCurrentFrame(double frame) {
  const bool moved = frame != project_->currentFrame;
  project_->currentFrame = frame;
  resamplePose();
  showScene();
  if (moved) emit currentFrameChanged(frame);  // only on a change: receivers may set it back
  emit poseChanged();
}

void Document::setEditingRig(bool on) {
  if (on == editingRig_) return;
  editingRig_ = on;
  showScene();
  emit editingRigChanged(on);
}

// ---- Display and weights ------------------------------------------------------------------

void Document::showScene() {
  const Rig& r = rig();
  if (editingRig_ || r.handles.empty() || pose_.locals.size() != r.handles.size()) {
    display_->showRest(r);
    return;
  }
  Pose solved;
  try {
    solved = solvedPose();
  } catch (const std::exception& e) {
    display_->showRest(r);
    emit errorOccurred(QString::fromStdString(e.what()));
    return;
  }
  display_->showPose(r, solved, weights_->current() ? weights_->shared() : nullptr);
}

const Deformer* Document::deformer() const { return weights_->current(); }

const std::vector<Eigen::Affine3f>& Document::globals() const { return display_->globals(); }

void Document::requestWeights() { weights_->update(rest_, rig(), options(), firstFrameRequest()); }

FirstFrameRequest Document::firstFrameRequest() const {
  if (editingRig_ || rig().handles.empty() || pose_.locals.size() != rig().handles.size() || weights_->holdsFor(rig(), options()))
    return {};
  try {
    FirstFrameRequest request;
    request.solved = solvedPose();
    request.globals = globalTransforms(rig(), request.solved);
    request.rig = rig();
    request.normalIndex = display_->normalIndex();
    return request;
  } catch (const std::exception&) {
    return {};  // the arrival deforms on the GUI thread and reports the problem
  }
}

void Document::weightsReady(BuiltDeformer& built) {
  if (!editingRig_ && pose_.locals.size() == rig().handles.size() && deformer()) {
    try {
      if (display_->showPrecomputed(rig(), solvedPose(), weights_->shared(), built)) return;
    } catch (const std::exception&) {
      // showScene reports it
    }
  }
  showScene();
}

}  // namespace posemls::ui
