#include "tools/ik_controls.h"

#include "viewport/view_ray.h"

namespace posemls::ui {

std::vector<IkMarker> ikMarkers(const Document& document) {
  std::vector<IkMarker> markers;
  const Rig& rig = document.rig();
  const auto& globals = document.globals();
  if (document.editingRig() || rig.ikChains.empty() || globals.size() != rig.handles.size()) return markers;
  const std::vector<IkControls> controls = document.ikControls();
  for (std::size_t c = 0; c < rig.ikChains.size() && c < controls.size(); ++c) {
    const IkChain& chain = rig.ikChains[c];
    markers.push_back({{int(c), false}, ikTargetPosition(rig, chain, controls[c], globals)});
    if (chain.poleHandle.empty()) markers.push_back({{int(c), true}, ikPolePosition(rig, chain, controls[c], globals)});
  }
  return markers;
}

std::optional<IkMarker> pickIkMarker(const std::vector<IkMarker>& markers, const OrbitCamera& camera,
                                     const Eigen::Vector2f& pixel, const Eigen::Vector2f& viewSize, float radius) {
  std::optional<IkMarker> best;
  float bestDistance = radius;
  for (const IkMarker& marker : markers) {
    const auto at = projectToPixel(camera, marker.position, viewSize);
    if (!at) continue;
    const float distance = (*at - pixel).norm();
    if (distance <= bestDistance) {
      bestDistance = distance;
      best = marker;
    }
  }
  return best;
}

void addIkMarkers(OverlayScene& scene, const Document& document, const std::vector<IkMarker>& markers, const OrbitCamera& camera,
                  float viewHeight, std::optional<IkControlRef> highlighted) {
  const Rig& rig = document.rig();
  const auto& globals = document.globals();
  const Eigen::Vector3f right = camera.right(), up = camera.up();
  for (const IkMarker& marker : markers) {
    const bool lit = highlighted && *highlighted == marker.ref;
    const Eigen::Vector4f color =
        marker.ref.pole ? Eigen::Vector4f(0.3f, 0.95f, 0.9f, 1.0f) : Eigen::Vector4f(1.0f, 0.35f, 0.85f, 1.0f);
    const Eigen::Vector4f shown = lit ? Eigen::Vector4f(1.0f, 1.0f, 0.4f, 1.0f) : color;
    const float s = 7.0f * worldPerPixel(camera, marker.position, viewHeight);
    const Eigen::Vector3f p = marker.position;
    if (!marker.ref.pole) {  // a square with a cross, facing the camera
      const Eigen::Vector3f a = p + s * (right + up), b = p + s * (right - up), c = p - s * (right + up),
                            d = p - s * (right - up);
      scene.addLine(a, b, shown);
      scene.addLine(b, c, shown);
      scene.addLine(c, d, shown);
      scene.addLine(d, a, shown);
      scene.addLine(a, c, shown);
      scene.addLine(b, d, shown);
    } else {
      const IkChain& chain = rig.ikChains[std::size_t(marker.ref.chain)];
      const int middle = rig.find(chain.lower);
      if (middle >= 0)
        scene.addLine(globals[std::size_t(middle)] * rig.handles[std::size_t(middle)].pivot(), p,
                      Eigen::Vector4f(color.x(), color.y(), color.z(), 0.5f));
    }
    scene.addPoint(p, shown);
  }
}

}  // namespace posemls::ui
