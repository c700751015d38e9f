#include "viewport/overlay_scene.h"

#include <algorithm>
#include <cmath>

#include "viewport/handle_geometry.h"

namespace posemls::ui {

namespace {

OverlayVertex vertex(const Eigen::Vector3f& p, const Eigen::Vector4f& c) {
  return {{p.x(), p.y(), p.z()}, {c.x(), c.y(), c.z(), c.w()}};
}

Eigen::Vector3f toDisplay(const Eigen::Vector3f& linear) {
  return linear.unaryExpr([](float v) { return std::pow(std::clamp(v, 0.0f, 1.0f), 1.0f / 2.2f); });
}

}  // namespace

void OverlayScene::addLine(const Eigen::Vector3f& a, const Eigen::Vector3f& b, const Eigen::Vector4f& color) {
  lines.push_back(vertex(a, color));
  lines.push_back(vertex(b, color));
}

void OverlayScene::addPoint(const Eigen::Vector3f& p, const Eigen::Vector4f& color) { points.push_back(vertex(p, color)); }

void addHandles(OverlayScene& scene, const Rig& rig, const std::vector<Eigen::Affine3f>& globals,
                const HandleHighlight& highlight) {
  const int active = highlight.selection.empty() ? -1 : highlight.selection.back();
  const Eigen::Vector3f activeTint(1.0f, 0.62f, 0.18f), selectedTint(1.0f, 0.85f, 0.55f);
  for (std::size_t i = 0; i < rig.handles.size() && i < globals.size(); ++i) {
    const RigHandle& h = rig.handles[i];
    const Eigen::Affine3f& X = globals[i];
    const bool selected = std::find(highlight.selection.begin(), highlight.selection.end(), int(i)) != highlight.selection.end();
    const bool hovered = int(i) == highlight.hovered;
    Eigen::Vector3f rgb = toDisplay(handleColor(rig, int(i)));
    float alpha = 0.45f;
    if (selected) {
      rgb = 0.35f * rgb + 0.65f * (int(i) == active ? activeTint : selectedTint);
      alpha = 0.8f;
    }
    if (hovered) {
      rgb = 0.7f * rgb + 0.3f * Eigen::Vector3f::Ones();
      alpha = std::max(alpha, 0.48f);
    }
    OverlaySolid solid;
    solid.model = handleShapeMatrix(h, X).matrix();
    std::copy_n(Eigen::Vector4f(rgb.x(), rgb.y(), rgb.z(), alpha).data(), 4, solid.color);
    scene.solids.push_back(solid);

    const Eigen::Vector4f axisColor(rgb.x(), rgb.y(), rgb.z(), 0.95f);
    const Eigen::Vector3f head = X * h.head, tail = X * h.tail;
    if (h.type == HandleType::Ellipsoid) scene.addLine(head, tail, axisColor);
    if (h.parent >= 0 && std::size_t(h.parent) < rig.handles.size()) {
      const RigHandle& parent = rig.handles[std::size_t(h.parent)];
      const Eigen::Vector3f from =
          globals[std::size_t(h.parent)] * (parent.type == HandleType::Point ? parent.head : parent.tail);
      if ((from - head).norm() > 1e-6f) scene.addLine(from, head, Eigen::Vector4f(0.85f, 0.85f, 0.85f, 0.45f));
    }
    if (highlight.joints) {
      const Eigen::Vector4f jointColor =
          selected ? Eigen::Vector4f(1.0f, 0.75f, 0.3f, 1.0f) : Eigen::Vector4f(0.95f, 0.95f, 0.95f, 0.9f);
      scene.addPoint(head, jointColor);
      if (h.type == HandleType::Ellipsoid) scene.addPoint(tail, jointColor);
    }
  }
}

void addGizmo(OverlayScene& scene, GizmoKind kind, const GizmoFrame& frame, const OrbitCamera& camera, GizmoPart highlighted) {
  for (const GizmoStroke& stroke : gizmoStrokes(kind, frame, camera)) {
    const Eigen::Vector3f rgb = stroke.part == highlighted ? Eigen::Vector3f(1.0f, 0.9f, 0.2f) : gizmoColor(stroke.part);
    const Eigen::Vector4f color(rgb.x(), rgb.y(), rgb.z(), 1.0f);
    const std::size_t n = stroke.points.size();
    const std::size_t segments = stroke.closed ? n : n - 1;
    for (std::size_t i = 0; i < segments && n > 1; ++i) scene.addLine(stroke.points[i], stroke.points[(i + 1) % n], color);
  }
  scene.addPoint(frame.pivot, Eigen::Vector4f(1.0f, 1.0f, 1.0f, 1.0f));
}

}  // namespace posemls::ui
