#pragma once
// What is drawn over the mesh, as plain draw lists: translucent handle shapes (unit
// spheres under a matrix), lines (bone axes, parent links, gizmos) and round points
// (joints). Built from the rig and the interaction state each frame; drawn by
// HandleRenderer. Colours are display (sRGB) RGBA in [0, 1]. Pure Eigen.

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <vector>

#include "posemls/rig/rig.h"
#include "viewport/camera.h"
#include "viewport/gizmo.h"

namespace posemls::ui {

struct OverlaySolid {
  Eigen::Matrix4f model = Eigen::Matrix4f::Identity();  ///< unit sphere to world
  float color[4] = {1, 1, 1, 1};
};

struct OverlayVertex {  ///< packed for the vertex buffer: 7 floats
  float position[3];
  float color[4];
};

struct OverlayScene {
  std::vector<OverlaySolid> solids;
  std::vector<OverlayVertex> lines;   ///< pairs: GL_LINES
  std::vector<OverlayVertex> points;  ///< GL_POINTS
  float pointSize = 7.0f;             ///< pixels

  void addLine(const Eigen::Vector3f& a, const Eigen::Vector3f& b, const Eigen::Vector4f& color);
  void addPoint(const Eigen::Vector3f& p, const Eigen::Vector4f& color);
  bool empty() const { return solids.empty() && lines.empty() && points.empty(); }
};

/// How handles are highlighted.
struct HandleHighlight {
  std::vector<int> selection;  ///< the active handle last
  int hovered = -1;
  bool joints = false;  ///< draw heads and tails as points (rig editing)
};

/// Adds every handle of `rig` posed by `globals`: its shape, its axis (head to tail) and a
/// link from its parent, coloured by side (handleColor) and brighter when selected or hovered.
void addHandles(OverlayScene& scene, const Rig& rig, const std::vector<Eigen::Affine3f>& globals,
                const HandleHighlight& highlight);

/// Adds a gizmo's strokes, `highlighted` drawn yellow.
void addGizmo(OverlayScene& scene, GizmoKind kind, const GizmoFrame& frame, const OrbitCamera& camera, GizmoPart highlighted);

}  // namespace posemls::ui
