#pragma once
// Poses: local handle transforms relative to the rest pose, and forward kinematics.

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <vector>

#include "posemls/mesh/geometry.h"  // nearestRotation
#include "posemls/mls/posed_handle.h"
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

/// The matrix S of a local transform: diag(along, across, across) in the bone's frame for
/// an ellipsoid (uniform across for a zero-length one), scale.x() * I for a point.
Eigen::Matrix3f localScaleMatrix(const Handle& handle, const Eigen::Vector2f& scale);

/// The local transform whose matrix is `local` (the inverse of L's composition above):
/// the rotation nearest its linear part, the translation that carries the pivot where
/// `local` does, the scale along and across the bone of what is left (1 within 1e-4:
/// files' float noise). Exact for a rigid `local`; a shear is dropped.
LocalTransform localTransformOf(const Handle& handle, const Eigen::Affine3f& local);

/// Global transforms X_i = X_parent * L_i of every handle (#handles, rig order).
/// Throws SolveError if the pose's size does not match the rig.
std::vector<Eigen::Affine3f> globalTransforms(const Rig& rig, const Pose& pose);

/// Posed handles from global transforms: head' = X head, tail' = X tail, rotation = polar(X).
void posedHandles(const Rig& rig, const std::vector<Eigen::Affine3f>& globals, std::vector<PosedHandle>& out);

/// Forward kinematics in one call: globalTransforms then posedHandles.
std::vector<PosedHandle> poseRig(const Rig& rig, const Pose& pose);

}  // namespace posemls
