#pragma once
// The transform gizmos' geometry, shared by drawing and hit testing so they agree:
// translate (three axes and three planes), rotate (three rings and a view ring; in local
// space ring X, about the bone, twists it) and scale (axial, radial and uniform). Each
// part is a polyline in world space; hits are tested on screen. Pure Eigen.

#include <Eigen/Core>
#include <vector>

#include "viewport/camera.h"

namespace posemls::ui {

enum class GizmoKind { Translate, Rotate, Scale };

/// The part of a gizmo under the cursor. Axis i is column i of the gizmo's axes.
enum class GizmoPart {
  None,
  AxisX,
  AxisY,
  AxisZ,  ///< translate along an axis
  PlaneX,
  PlaneY,
  PlaneZ,  ///< translate in the plane normal to an axis
  RingX,
  RingY,
  RingZ,         ///< rotate about an axis
  RingView,      ///< rotate about the view direction
  ScaleAxial,    ///< scale along the bone (axis Y)
  ScaleRadial,   ///< scale across the bone (axes X and Z)
  ScaleUniform,  ///< scale both
};

/// Where a gizmo sits: its pivot, its unit axes (columns) and its world size (axis length).
struct GizmoFrame {
  Eigen::Vector3f pivot = Eigen::Vector3f::Zero();
  Eigen::Matrix3f axes = Eigen::Matrix3f::Identity();
  float size = 1.0f;
};

/// A drawable part: a polyline (closed when `closed`) with the part it belongs to.
struct GizmoStroke {
  GizmoPart part = GizmoPart::None;
  std::vector<Eigen::Vector3f> points;
  bool closed = false;
};

/// The gizmo's size in pixels: its axes are this long on screen.
inline constexpr float kGizmoPixels = 90.0f;

/// The frame of a gizmo at `pivot` with `axes`, sized to kGizmoPixels in this view.
GizmoFrame makeGizmoFrame(const Eigen::Vector3f& pivot, const Eigen::Matrix3f& axes, const OrbitCamera& camera,
                          float viewportHeight);

/// The strokes of a gizmo of `kind` (the view ring faces `camera`).
std::vector<GizmoStroke> gizmoStrokes(GizmoKind kind, const GizmoFrame& frame, const OrbitCamera& camera);

/// The part drawn nearest `pixel` within `tolerancePixels` (a point inside a translate
/// plane's square hits it), or None.
GizmoPart hitGizmo(GizmoKind kind, const GizmoFrame& frame, const OrbitCamera& camera, const Eigen::Vector2f& pixel,
                   const Eigen::Vector2f& viewport, float tolerancePixels = 8.0f);

/// The axis index (0, 1, 2) a part is about or along; -1 for the view ring and uniform scale.
int gizmoAxis(GizmoPart part);

/// Display colour (RGB in [0, 1]) of a part: X red, Y green, Z blue, view white.
Eigen::Vector3f gizmoColor(GizmoPart part);

}  // namespace posemls::ui
