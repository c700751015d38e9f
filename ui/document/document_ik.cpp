// The document's IK chains: adding one, moving a target or pole (keyed), baking to FK.

#include "document/command_ids.h"
#include "document/document.h"
#include "posemls/animation/pose_evaluation.h"
#include "posemls/rig/ik.h"

namespace posemls::ui {

std::vector<IkControls> Document::ikControls() const {
  return sampleIkControls(shownClip(), project_->rig, project_->currentFrame);
}

Pose Document::solvedPose() const { return solvePose(shownClip(), project_->rig, project_->currentFrame, pose_); }

void Document::addIkChain(int end) {
  Rig changed = rig();
  // Placed on the joints as shown, so that adding the chain at a posed frame moves nothing.
  const IkChain chain =
      makeIkChain(changed, end, globals().size() == changed.handles.size() ? globals() : std::vector<Eigen::Affine3f>{});
  changed.ikChains.push_back(chain);
  setRig(changed, tr("Add IK Chain %1").arg(QString::fromStdString(chain.name)));
}

void Document::moveIkControl(int chain, bool pole, const Eigen::Vector3f& world, int mergeKey) {
  const Rig& r = rig();
  if (chain < 0 || std::size_t(chain) >= r.ikChains.size()) return;
  const IkChain& c = r.ikChains[std::size_t(chain)];
  if (pole && !c.poleHandle.empty()) return;  // a pole handle is posed as a handle
  // The control's space is a handle outside the chain, so the shown globals place it.
  const std::vector<Eigen::Affine3f> globals =
      this->globals().size() == r.handles.size() ? this->globals() : globalTransforms(r, pose_);
  const int parent = r.find(pole ? c.poleParent : c.targetParent);
  const Eigen::Vector3f offset = ikOffsetFor(parent, pole ? c.pole : c.target, globals, world);
  Clip clip = project_->clip();
  insertKey(clip, pole ? ikPoleTrack(c) : c.name, TranslationKey{project_->currentFrame, offset});
  replaceClip(clip, pole ? tr("Move IK Pole") : tr("Move IK Target"), mergeKey);
}

void Document::bakeIkToFk() {
  Clip clip = project_->clip();
  posemls::bakeIkToFk(clip, rig());
  replaceClip(clip, tr("Bake IK to FK Keys"));
}

}  // namespace posemls::ui
