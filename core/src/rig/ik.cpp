#include "posemls/rig/ik.h"

#include <algorithm>
#include <cmath>

#include "posemls/base/errors.h"

namespace posemls {

namespace {

Eigen::Matrix3f rotationOf(const std::vector<Eigen::Affine3f>& globals, int index) {
  return index >= 0 ? nearestRotation(globals[index].linear()) : Eigen::Matrix3f::Identity();
}

Eigen::Vector3f pivotOf(const Rig& rig, const std::vector<Eigen::Affine3f>& globals, int index) {
  return globals[index] * rig.handles[index].pivot();
}

// Turns handle `index` about its posed pivot by the world rotation `world`: in the
// parent's frame that is the conjugate Rp^T W Rp applied before the local rotation.
void turnInWorld(const Rig& rig, const std::vector<Eigen::Affine3f>& globals, int index, const Eigen::Matrix3f& world,
                 Pose& pose) {
  const Eigen::Matrix3f parent = rotationOf(globals, rig.handles[index].parent);
  const Eigen::Quaternionf local(Eigen::Matrix3f(parent.transpose() * world * parent));
  LocalTransform& l = pose.locals[index];
  l.rotation = (local.normalized() * l.rotation.normalized()).normalized();
}

Eigen::Vector3f perpendicular(const Eigen::Vector3f& v, const Eigen::Vector3f& unitAxis) {
  return v - v.dot(unitAxis) * unitAxis;
}

}  // namespace

std::vector<IkControls> restIkControls(const Rig& rig) {
  std::vector<IkControls> out(rig.ikChains.size());
  for (std::size_t c = 0; c < out.size(); ++c) out[c].blend = rig.ikChains[c].blend;
  return out;
}

Eigen::Vector3f ikTargetPosition(const Rig& rig, const IkChain& chain, const IkControls& controls,
                                 const std::vector<Eigen::Affine3f>& globals) {
  const Eigen::Vector3f local = chain.target + controls.targetOffset;
  const int parent = chain.targetParent.empty() ? -1 : rig.find(chain.targetParent);
  return parent >= 0 ? Eigen::Vector3f(globals[parent] * local) : local;
}

Eigen::Quaternionf ikTargetRotation(const Rig& rig, const IkChain& chain, const IkControls& controls,
                                    const std::vector<Eigen::Affine3f>& globals) {
  const int parent = chain.targetParent.empty() ? -1 : rig.find(chain.targetParent);
  return (Eigen::Quaternionf(rotationOf(globals, parent)) * controls.targetRotation.normalized()).normalized();
}

Eigen::Vector3f ikPolePosition(const Rig& rig, const IkChain& chain, const IkControls& controls,
                               const std::vector<Eigen::Affine3f>& globals) {
  if (!chain.poleHandle.empty()) {
    const int handle = rig.find(chain.poleHandle);
    if (handle >= 0) return pivotOf(rig, globals, handle);
  }
  const Eigen::Vector3f local = chain.pole + controls.poleOffset;
  const int parent = chain.poleParent.empty() ? -1 : rig.find(chain.poleParent);
  return parent >= 0 ? Eigen::Vector3f(globals[parent] * local) : local;
}

Eigen::Vector3f ikOffsetFor(int parent, const Eigen::Vector3f& rest, const std::vector<Eigen::Affine3f>& globals,
                            const Eigen::Vector3f& world) {
  const Eigen::Vector3f local = parent >= 0 ? Eigen::Vector3f(globals[parent].inverse(Eigen::Affine) * world) : world;
  return local - rest;
}

std::pair<Eigen::Vector3f, Eigen::Vector3f> solveTwoBone(const Eigen::Vector3f& root, float a, float b,
                                                         const Eigen::Vector3f& target, const Eigen::Vector3f& pole,
                                                         const Eigen::Vector3f& fallbackBend) {
  const Eigen::Vector3f toTarget = target - root;
  const float distance = toTarget.norm();
  const float scale = std::max(a + b, 1e-30f);
  Eigen::Vector3f axis = distance > 1e-7f * scale ? Eigen::Vector3f(toTarget / distance) : Eigen::Vector3f::UnitY();
  if (distance <= 1e-7f * scale && fallbackBend.squaredNorm() > 0.0f) axis = fallbackBend.unitOrthogonal();
  // The bend direction: the pole's component across the root-target axis; on the axis,
  // the fallback's, else any perpendicular (the solve stays defined, never NaN).
  Eigen::Vector3f bend = perpendicular(pole - root, axis);
  if (bend.norm() <= 1e-6f * scale) bend = perpendicular(fallbackBend, axis);
  if (bend.norm() <= 1e-6f * scale) bend = axis.unitOrthogonal();
  bend.normalize();
  // Reach: at most straight (a + b), at least folded (|a - b|).
  const float reach = std::clamp(distance, std::abs(a - b), a + b);
  float cosine = reach > 0.0f ? (a * a + reach * reach - b * b) / (2.0f * a * reach) : 1.0f;
  cosine = std::clamp(cosine, -1.0f, 1.0f);
  const float sine = std::sqrt(std::max(0.0f, 1.0f - cosine * cosine));
  const Eigen::Vector3f middle = root + a * (cosine * axis + sine * bend);
  return {middle, root + reach * axis};
}

void solveIk(const Rig& rig, const std::vector<IkControls>& controls, Pose& pose) {
  if (rig.ikChains.empty()) return;
  std::vector<Eigen::Affine3f> globals = globalTransforms(rig, pose);
  // Parents first: order the chains by where their upper bone comes in the hierarchy.
  std::vector<int> rank(rig.handles.size(), 0);
  const std::vector<int> order = parentFirstOrder(rig);
  for (std::size_t i = 0; i < order.size(); ++i) rank[order[i]] = static_cast<int>(i);
  struct Bones {
    std::size_t chain;
    int upper, lower, end;
  };
  std::vector<Bones> chains;
  for (std::size_t c = 0; c < rig.ikChains.size(); ++c) {
    const IkChain& chain = rig.ikChains[c];
    const Bones bones{c, rig.find(chain.upper), rig.find(chain.lower), rig.find(chain.end)};
    if (bones.upper >= 0 && bones.lower >= 0 && bones.end >= 0) chains.push_back(bones);
  }
  std::stable_sort(chains.begin(), chains.end(), [&](const Bones& x, const Bones& y) { return rank[x.upper] < rank[y.upper]; });

  const IkControls rest;
  for (const Bones& bones : chains) {
    const IkChain& chain = rig.ikChains[bones.chain];
    const IkControls& control = bones.chain < controls.size() ? controls[bones.chain] : rest;
    const float blend = std::clamp(std::isfinite(control.blend) ? control.blend : 1.0f, 0.0f, 1.0f);
    if (blend <= 0.0f) continue;
    const int chainBones[3] = {bones.upper, bones.lower, bones.end};
    Eigen::Quaternionf fk[3];
    for (int k = 0; k < 3; ++k) fk[k] = pose.locals[chainBones[k]].rotation.normalized();

    const Eigen::Vector3f root = pivotOf(rig, globals, bones.upper);
    const Eigen::Vector3f knee = pivotOf(rig, globals, bones.lower);
    const Eigen::Vector3f ankle = pivotOf(rig, globals, bones.end);
    const float a = (knee - root).norm();
    const float b = (ankle - knee).norm();
    if (!(a > 0.0f) || !(b > 0.0f)) continue;
    const Eigen::Vector3f target = ikTargetPosition(rig, chain, control, globals);
    const Eigen::Vector3f pole = ikPolePosition(rig, chain, control, globals);
    const Eigen::Quaternionf targetRotation = ikTargetRotation(rig, chain, control, globals);
    const auto [middle, endJoint] = solveTwoBone(root, a, b, target, pole, knee - root);

    // Swing the upper bone onto the new middle joint, then the lower onto the end joint
    // (each from where the previous step left it), then turn the end bone.
    turnInWorld(rig, globals, bones.upper, Eigen::Quaternionf::FromTwoVectors(knee - root, middle - root).toRotationMatrix(),
                pose);
    globals = globalTransforms(rig, pose);
    const Eigen::Vector3f kneeNow = pivotOf(rig, globals, bones.lower);
    const Eigen::Vector3f ankleNow = pivotOf(rig, globals, bones.end);
    turnInWorld(rig, globals, bones.lower,
                Eigen::Quaternionf::FromTwoVectors(ankleNow - kneeNow, endJoint - kneeNow).toRotationMatrix(), pose);
    globals = globalTransforms(rig, pose);
    // The end bone's world rotation: the target's, then its own keyed local rotation.
    const Eigen::Matrix3f parent = rotationOf(globals, bones.lower);
    pose.locals[bones.end].rotation =
        Eigen::Quaternionf(Eigen::Matrix3f(parent.transpose() * targetRotation.toRotationMatrix())).normalized() * fk[2];

    if (blend < 1.0f)
      for (int k = 0; k < 3; ++k) {
        LocalTransform& l = pose.locals[chainBones[k]];
        l.rotation = fk[k].slerp(blend, l.rotation.normalized()).normalized();
      }
    pose.locals[bones.end].rotation.normalize();
    globals = globalTransforms(rig, pose);
  }
}

}  // namespace posemls
