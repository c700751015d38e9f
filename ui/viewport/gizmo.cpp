#include "viewport/gizmo.h"

#include "posemls/mesh/geometry.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>

#include "viewport/view_ray.h"

namespace posemls::ui {

namespace {

constexpr int kRingSegments = 64;

std::vector<Eigen::Vector3f> circle(const Eigen::Vector3f& centre, const Eigen::Vector3f& a, const Eigen::Vector3f& b,
                                    float radius) {
  std::vector<Eigen::Vector3f> points;
  for (int i = 0; i < kRingSegments; ++i) {
    const float angle = 2.0f * std::numbers::pi_v<float> * float(i) / float(kRingSegments);
    points.push_back(centre + radius * (std::cos(angle) * a + std::sin(angle) * b));
  }
  return points;
}

GizmoPart nth(GizmoPart first, int i) { return GizmoPart(int(first) + i); }

// Even-odd test of a point against a closed screen polygon.
bool insidePolygon(const Eigen::Vector2f& p, const std::vector<Eigen::Vector2f>& polygon) {
  bool inside = false;
  for (std::size_t i = 0, j = polygon.size() - 1; i < polygon.size(); j = i++) {
    const auto& a = polygon[i];
    const auto& b = polygon[j];
    if ((a.y() > p.y()) != (b.y() > p.y()) && p.x() < (b.x() - a.x()) * (p.y() - a.y()) / (b.y() - a.y()) + a.x()) {
      inside = !inside;
    }
  }
  return inside;
}

}  // namespace

GizmoFrame makeGizmoFrame(const Eigen::Vector3f& pivot, const Eigen::Matrix3f& axes, const OrbitCamera& camera,
                          float viewportHeight) {
  return {pivot, axes, kGizmoPixels * worldPerPixel(camera, pivot, viewportHeight)};
}

std::vector<GizmoStroke> gizmoStrokes(GizmoKind kind, const GizmoFrame& frame, const OrbitCamera& camera) {
  std::vector<GizmoStroke> strokes;
  const Eigen::Vector3f& c = frame.pivot;
  const float s = frame.size;
  const auto axis = [&](int i) { return Eigen::Vector3f(frame.axes.col(i)); };
  switch (kind) {
    case GizmoKind::Translate:
      for (int i = 0; i < 3; ++i) {
        const Eigen::Vector3f a = axis(i), b = axis((i + 1) % 3), d = axis((i + 2) % 3);
        // The shaft, then an arrowhead of two short strokes.
        strokes.push_back({nth(GizmoPart::AxisX, i), {c + 0.15f * s * a, c + s * a}, false});
        strokes.push_back(
            {nth(GizmoPart::AxisX, i), {c + 0.85f * s * a + 0.06f * s * b, c + s * a, c + 0.85f * s * a - 0.06f * s * b}, false});
        strokes.push_back(
            {nth(GizmoPart::AxisX, i), {c + 0.85f * s * a + 0.06f * s * d, c + s * a, c + 0.85f * s * a - 0.06f * s * d}, false});
      }
      for (int i = 0; i < 3; ++i) {
        const Eigen::Vector3f b = axis((i + 1) % 3), d = axis((i + 2) % 3);
        strokes.push_back(
            {nth(GizmoPart::PlaneX, i),
             {c + 0.3f * s * (b + d), c + 0.3f * s * b + 0.5f * s * d, c + 0.5f * s * (b + d), c + 0.5f * s * b + 0.3f * s * d},
             true});
      }
      break;
    case GizmoKind::Rotate:
      for (int i = 0; i < 3; ++i) {
        strokes.push_back({nth(GizmoPart::RingX, i), circle(c, axis((i + 1) % 3), axis((i + 2) % 3), s), true});
      }
      strokes.push_back({GizmoPart::RingView, circle(c, camera.right(), camera.up(), 1.2f * s), true});
      break;
    case GizmoKind::Scale:
      // Along the bone is axis Y (as in Blender), across are X and Z.
      strokes.push_back({GizmoPart::ScaleAxial, {c + 0.15f * s * axis(1), c + s * axis(1)}, false});
      strokes.push_back({GizmoPart::ScaleAxial, circle(c + s * axis(1), axis(2), axis(0), 0.07f * s), true});
      for (int i : {0, 2}) {
        strokes.push_back({GizmoPart::ScaleRadial, {c + 0.15f * s * axis(i), c + s * axis(i)}, false});
        strokes.push_back({GizmoPart::ScaleRadial, circle(c + s * axis(i), axis(1), axis(2 - i), 0.07f * s), true});
      }
      strokes.push_back({GizmoPart::ScaleUniform, circle(c, camera.right(), camera.up(), 1.2f * s), true});
      break;
  }
  return strokes;
}

GizmoPart hitGizmo(GizmoKind kind, const GizmoFrame& frame, const OrbitCamera& camera, const Eigen::Vector2f& pixel,
                   const Eigen::Vector2f& viewport, float tolerancePixels) {
  GizmoPart best = GizmoPart::None;
  float bestDistance = tolerancePixels;
  for (const GizmoStroke& stroke : gizmoStrokes(kind, frame, camera)) {
    std::vector<Eigen::Vector2f> screen;
    for (const auto& p : stroke.points) {
      if (const auto at = projectToPixel(camera, p, viewport)) screen.push_back(*at);
    }
    if (screen.size() != stroke.points.size() || screen.empty()) continue;
    float distance = std::numeric_limits<float>::max();
    const std::size_t segments = stroke.closed ? screen.size() : screen.size() - 1;
    for (std::size_t i = 0; i < segments; ++i) {
      distance = std::min(distance, distanceToSegment(pixel, screen[i], screen[(i + 1) % screen.size()]));
    }
    if (screen.size() == 1) distance = (pixel - screen[0]).norm();
    const bool plane = stroke.part >= GizmoPart::PlaneX && stroke.part <= GizmoPart::PlaneZ;
    if (plane && insidePolygon(pixel, screen)) distance = 0.0f;
    // Planes and the inner rings win ties over what they overlap.
    if (distance < bestDistance || (distance == bestDistance && plane)) {
      bestDistance = distance;
      best = stroke.part;
    }
  }
  return best;
}

int gizmoAxis(GizmoPart part) {
  switch (part) {
    case GizmoPart::AxisX:
    case GizmoPart::PlaneX:
    case GizmoPart::RingX:
    case GizmoPart::ScaleRadial: return 0;
    case GizmoPart::AxisY:
    case GizmoPart::PlaneY:
    case GizmoPart::RingY:
    case GizmoPart::ScaleAxial: return 1;
    case GizmoPart::AxisZ:
    case GizmoPart::PlaneZ:
    case GizmoPart::RingZ: return 2;
    default: return -1;
  }
}

Eigen::Vector3f gizmoColor(GizmoPart part) {
  if (part == GizmoPart::ScaleRadial) return {0.95f, 0.45f, 0.40f};
  switch (gizmoAxis(part)) {
    case 0: return {0.95f, 0.30f, 0.30f};
    case 1: return {0.40f, 0.90f, 0.35f};
    case 2: return {0.35f, 0.55f, 1.00f};
    default: return {0.92f, 0.92f, 0.92f};
  }
}

}  // namespace posemls::ui
