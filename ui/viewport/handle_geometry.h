#pragma once
// A handle's shape and axes as drawn and picked: the matrix taking the unit sphere onto
// its (posed) ellipsoid or sphere, and its posed frame. Pure Eigen.

#include <Eigen/Core>
#include <Eigen/Geometry>

#include "posemls/mls/handle.h"

namespace posemls::ui {

/// The affine map from the unit sphere to the drawn handle posed by `global`: for an
/// ellipsoid global * T(centre) * R(axis frame) * diag(semi-major, radius, radius), for a
/// point global * T(head) * radius.
Eigen::Affine3f handleShapeMatrix(const Handle& handle, const Eigen::Affine3f& global);

/// The handle's rest frame: columns along the bone (head to tail) and two perpendiculars
/// (right-handed); the identity for a point or a zero-length bone.
Eigen::Matrix3f handleRestAxes(const Handle& handle);

/// The bone's frame as Blender has it: Y along the bone (head to tail), X and Z across
/// (right-handed; X is the rest frame's first perpendicular turned to lie near world X
/// for a bone pointing up). The identity for a point or a zero-length bone. Local gizmos,
/// modal constraints and the angles in Properties are in this frame.
Eigen::Matrix3f handleBoneAxes(const Handle& handle);

/// A handle's posed frame: its pivot (the posed head) and unit axes, the rest frame turned
/// by the rotation of `global` (column 0 along the posed bone).
struct HandleFrame {
  Eigen::Vector3f pivot = Eigen::Vector3f::Zero();
  Eigen::Matrix3f axes = Eigen::Matrix3f::Identity();
};
HandleFrame posedHandleFrame(const Handle& handle, const Eigen::Affine3f& global);

}  // namespace posemls::ui
