#pragma once
// One interactive transform of the selected handles, from a gizmo drag or a modal
// G / R / S: it remembers the pose it started from and turns each cursor position (or a
// typed number) into a new pose. Constraints follow Blender: none (translate in the view
// plane, rotate about the view axis, scale uniformly), an axis, or a plane (translate).
// Pure Eigen: the Qt tool feeds it pixels and rays.

#include <Eigen/Core>
#include <optional>
#include <string>
#include <vector>

#include "posemls/rig/pose.h"
#include "tools/transform_math.h"
#include "viewport/camera.h"
#include "viewport/gizmo.h"

namespace posemls::ui {

enum class Constraint {
  None,   ///< view plane / view axis / uniform
  Axis,   ///< along or about one of the frame's axes
  Plane,  ///< in the plane normal to one of the frame's axes (translate only)
};

class TransformSession {
 public:
  /// Starts transforming `handles` (topmost of the selection) of `rig` from `start`, with
  /// the cursor at `startPixel`. `axes` are the constraint axes (columns), `pivot` the
  /// centre for rotation and scale on screen (the active handle's).
  TransformSession(GizmoKind kind, const Rig& rig, const Pose& start, std::vector<int> handles, const Eigen::Vector3f& pivot,
                   const Eigen::Matrix3f& axes, const OrbitCamera& camera, const Eigen::Vector2f& viewport,
                   const Eigen::Vector2f& startPixel);

  GizmoKind kind() const { return kind_; }
  Constraint constraint() const { return constraint_; }
  int axis() const { return axis_; }
  /// Constrains to `axis` (0, 1, 2); the same constraint again removes it (Blender's X X).
  void toggleConstraint(Constraint constraint, int axis);
  /// Blender's axis keys: the key of `axis` once constrains to that axis of `first` (the
  /// parent's frame, like Blender's global), the same key again to that axis of `second`
  /// (the handle's own, Y along the bone: R Y Y twists), a third time frees it.
  void cycleConstraint(Constraint constraint, int axis, const Eigen::Matrix3f& first, const Eigen::Matrix3f& second);
  /// Sets a constraint from a gizmo part (AxisY -> Axis 1, PlaneZ -> Plane 2, RingView -> None, ...).
  void setConstraintFromPart(GizmoPart part);

  /// A typed value replaces the cursor: a distance (scene units, along the axis or the
  /// frame's X), degrees, or a scale factor. nullopt returns to the cursor.
  void setTypedValue(std::optional<float> value) { typed_ = value; }
  std::optional<float> typedValue() const { return typed_; }

  /// The pose for the cursor at `pixel` (or the typed value).
  Pose update(const Eigen::Vector2f& pixel);
  /// The pose the session started from.
  const Pose& startPose() const { return start_; }
  /// What the last update did, for the status bar: "Rotate Z 35.0°", "Move 0.120 along X".
  std::string describe() const;

 private:
  Pose apply(const Eigen::Vector3f& worldDelta, float angle, const Eigen::Vector2f& factors) const;

  GizmoKind kind_;
  int keyPresses_ = 0;         // cycleConstraint's step: 1 the first frame, 2 the second
  const char* axesName_ = "";  // which frame a key constraint is in, for describe()
  Rig rig_;
  Pose start_;
  std::vector<Eigen::Affine3f> globals_;  ///< of the start pose
  std::vector<int> handles_;
  Eigen::Vector3f pivot_;
  Eigen::Matrix3f axes_;
  OrbitCamera camera_;
  Eigen::Vector2f viewport_;
  Eigen::Vector2f startPixel_;
  Eigen::Vector2f lastPixel_;
  Constraint constraint_ = Constraint::None;
  int axis_ = 0;
  std::optional<float> typed_;
  float angle_ = 0.0f;  ///< accumulated screen angle (continuous past +-180 degrees)
  float lastValue_ = 0.0f;
};

}  // namespace posemls::ui
