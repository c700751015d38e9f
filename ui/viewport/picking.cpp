#include "viewport/picking.h"

#include <cmath>
#include <limits>

#include "viewport/handle_geometry.h"

namespace posemls::ui {

std::optional<float> intersectShape(const Ray& ray, const Eigen::Affine3f& shape) {
  const Eigen::Affine3f inverse = shape.inverse();
  const Eigen::Vector3f o = inverse * ray.origin;
  const Eigen::Vector3f d = inverse.linear() * ray.direction;  // t is kept: the map is affine
  const float a = d.squaredNorm(), b = o.dot(d), c = o.squaredNorm() - 1.0f;
  const float discriminant = b * b - a * c;
  if (a <= 0.0f || discriminant < 0.0f) return std::nullopt;
  const float root = std::sqrt(discriminant);
  const float t0 = (-b - root) / a, t1 = (-b + root) / a;
  if (t0 > 0.0f) return t0;
  if (t1 > 0.0f) return 0.0f;  // the eye is inside the handle
  return std::nullopt;
}

std::optional<HandlePick> pickHandle(const Rig& rig, const std::vector<Eigen::Affine3f>& globals, const Ray& ray) {
  std::optional<HandlePick> best;
  float bestScore = std::numeric_limits<float>::max();
  for (std::size_t i = 0; i < rig.handles.size() && i < globals.size(); ++i) {
    const Eigen::Affine3f shape = handleShapeMatrix(rig.handles[i], globals[i]);
    const auto t = intersectShape(ray, shape);
    if (!t) continue;
    // Score: how far off-centre the ray passes, relative to the handle's size.
    const Eigen::Affine3f inverse = shape.inverse();
    const Eigen::Vector3f o = inverse * ray.origin, d = (inverse.linear() * ray.direction).normalized();
    const float offCentre = (o - o.dot(d) * d).norm();  // 0 through the centre, 1 at the rim
    if (offCentre < bestScore) {
      bestScore = offCentre;
      best = HandlePick{int(i), *t};
    }
  }
  return best;
}

std::optional<JointRef> pickJoint(const Rig& rig, const std::vector<Eigen::Affine3f>& globals, const OrbitCamera& camera,
                                  const Eigen::Vector2f& pixel, const Eigen::Vector2f& viewport, float tolerancePixels) {
  std::optional<JointRef> best;
  float bestDistance = tolerancePixels;
  for (std::size_t i = 0; i < rig.handles.size() && i < globals.size(); ++i) {
    const RigHandle& h = rig.handles[i];
    for (const bool tail : {false, true}) {
      if (tail && h.type == HandleType::Point) continue;
      const auto at = projectToPixel(camera, globals[i] * (tail ? h.tail : h.head), viewport);
      if (!at) continue;
      const float distance = (*at - pixel).norm();
      if (distance <= bestDistance) {
        bestDistance = distance;
        best = JointRef{int(i), tail};
      }
    }
  }
  return best;
}

std::vector<JointRef> connectedJoints(const Rig& rig, const JointRef& joint, float scale) {
  std::vector<JointRef> joints{joint};
  if (joint.handle < 0 || joint.handle >= int(rig.handles.size())) return joints;
  const auto position = [&](const JointRef& j) {
    const RigHandle& h = rig.handles[std::size_t(j.handle)];
    return j.tail ? h.tail : h.head;
  };
  const Eigen::Vector3f p = position(joint);
  const float tolerance = 1e-5f * std::max(scale, 1e-6f);
  for (std::size_t i = 0; i < rig.handles.size(); ++i) {
    for (const bool tail : {false, true}) {
      const JointRef other{int(i), tail};
      if (other == joint || (tail && rig.handles[i].type == HandleType::Point)) continue;
      if ((position(other) - p).norm() <= tolerance) joints.push_back(other);
    }
  }
  return joints;
}

}  // namespace posemls::ui
