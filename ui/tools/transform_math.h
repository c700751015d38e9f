#pragma once
// The maths of dragging: how far the cursor moved along an axis, in a plane, round a
// centre on screen; and how a world-space move, turn or scale of a posed handle changes
// its local transform (pose.h: L = T(t) T(p) R S T(-p), X = X_parent L). Pure Eigen.

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <vector>

#include "posemls/rig/pose.h"
#include "viewport/view_ray.h"

namespace posemls::ui {

/// The move along the line `pivot + s axis` (axis unit) between where the two rays pass
/// closest to it: (s_now - s_start) axis. Zero when a ray runs along the line.
Eigen::Vector3f axisDragDelta(const Ray& start, const Ray& now, const Eigen::Vector3f& pivot, const Eigen::Vector3f& axis);

/// The move between the two rays' hits on the plane through `pivot` with unit `normal`.
/// Zero when a ray runs (nearly) parallel to the plane.
Eigen::Vector3f planeDragDelta(const Ray& start, const Ray& now, const Eigen::Vector3f& pivot, const Eigen::Vector3f& normal);

/// The signed angle (radians, in (-pi, pi]) from `from` to `to` round `centre`, widget
/// pixels (y down); counter-clockwise as seen on screen is positive.
float screenAngle(const Eigen::Vector2f& centre, const Eigen::Vector2f& from, const Eigen::Vector2f& to);

/// The world rotation angle about `axis` for a counter-clockwise screen turn `angle`:
/// `angle` when the axis points towards the eye (`forward` is the view direction), else -angle.
float worldAngle(float angle, const Eigen::Vector3f& axis, const Eigen::Vector3f& forward);

/// |to - centre| / |from - centre| (at least 0.01; 1 when `from` is on the centre).
float screenScale(const Eigen::Vector2f& centre, const Eigen::Vector2f& from, const Eigen::Vector2f& to);

/// The space a gizmo's axes are in.
enum class TransformSpace {
  Local,   ///< the handle's own posed frame: Y along the bone, as in Blender (handleBoneAxes)
  Parent,  ///< the parent's posed frame (the world's for a root)
};

/// The axis (column of the Local axes) along the bone.
constexpr int kBoneAxis = 1;

/// The gizmo axes of handle `index` in `space` (globals: the pose's global transforms).
Eigen::Matrix3f transformAxes(const Rig& rig, const std::vector<Eigen::Affine3f>& globals, int index, TransformSpace space);

/// `local` (of handle `index`) moved by `worldDelta` in world space.
LocalTransform translatedInWorld(const Rig& rig, const std::vector<Eigen::Affine3f>& globals, int index,
                                 const LocalTransform& local, const Eigen::Vector3f& worldDelta);

/// `local` turned by `angle` radians about the world direction `worldAxis` round the
/// handle's posed pivot (the rotation is expressed in the parent's rest axes).
LocalTransform rotatedInWorld(const Rig& rig, const std::vector<Eigen::Affine3f>& globals, int index, const LocalTransform& local,
                              const Eigen::Vector3f& worldAxis, float angle);

/// `local` with its scale multiplied by (along, across) factors (clamped to >= 0.01).
LocalTransform scaledBy(const LocalTransform& local, const Eigen::Vector2f& factors);

/// The handles of `selection` none of whose ancestors is selected: what a transform moves
/// (their descendants follow).
std::vector<int> topmostHandles(const Rig& rig, const std::vector<int>& selection);

}  // namespace posemls::ui
