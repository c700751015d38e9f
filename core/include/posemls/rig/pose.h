#pragma once
// Poses: local handle transforms relative to the rest pose, and forward kinematics.

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <vector>

#include "posemls/rig/rig.h"

namespace posemls {

/// A handle's local transform relative to its rest pose, in the rig's rest axes:
/// L = T(translation) * T(pivot) * R(rotation) * S(scale) * T(-pivot).
/// For an ellipsoid, scale is (along, across) its head-to-tail axis; for a point,
/// scale.x() is a uniform scale of its children's offsets (scale.y() is ignored).
struct LocalTransform {
  Eigen::Vector3f translation = Eigen::Vector3f::Zero();
  Eigen::Quaternionf rotation = Eigen::Quaternionf::Identity();
  Eigen::Vector2f scale = Eigen::Vector2f::Ones();

  bool isIdentity() const;
};

/// One LocalTransform per handle of a rig, in the rig's handle order.
struct Pose {
  std::vector<LocalTransform> locals;

  /// The rest pose of a rig with `handleCount` handles.
  static Pose rest(std::size_t handleCount) { return Pose{std::vector<LocalTransform>(handleCount)}; }
};

/// A handle after posing: what the deformer needs each frame.
struct PosedHandle {
  Eigen::Vector3f head = Eigen::Vector3f::Zero();  ///< posed head (a point's posed position)
  Eigen::Vector3f tail = Eigen::Vector3f::Zero();  ///< posed tail (equal to head for a point)
  Eigen::Matrix3f linear = Eigen::Matrix3f::Identity();    ///< linear part of the global transform
  Eigen::Matrix3f rotation = Eigen::Matrix3f::Identity();  ///< its rotation (polar decomposition)
};

/// The matrix S of a local transform: diag(along, across, across) in the bone's frame for
/// an ellipsoid (uniform across for a zero-length one), scale.x() * I for a point.
Eigen::Matrix3f localScaleMatrix(const Handle& handle, const Eigen::Vector2f& scale);

/// Global transforms X_i = X_parent * L_i of every handle (#handles, rig order).
/// Throws SolveError if the pose's size does not match the rig.
std::vector<Eigen::Affine3f> globalTransforms(const Rig& rig, const Pose& pose);

/// Posed handles from global transforms: head' = X head, tail' = X tail, rotation = polar(X).
void posedHandles(const Rig& rig, const std::vector<Eigen::Affine3f>& globals, std::vector<PosedHandle>& out);

/// Forward kinematics in one call: globalTransforms then posedHandles.
std::vector<PosedHandle> poseRig(const Rig& rig, const Pose& pose);

/// The rotation of the polar decomposition of `m` (nearest rotation; identity if `m` is zero).
Eigen::Matrix3f nearestRotation(const Eigen::Matrix3f& m);

}  // namespace posemls
