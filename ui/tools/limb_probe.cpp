#include "tools/limb_probe.h"

#include <Eigen/Geometry>

#include <algorithm>
#include <cmath>
#include <limits>
#include <vector>

namespace posemls::ui {

namespace {

float reach(const TriangleGrid& grid, const Ray& ray) {
  const BoundingBox& box = grid.bounds();
  return (ray.origin - box.center()).norm() + box.diagonal() + 1.0f;
}

}  // namespace

int nearestHandle(const Rig& rig, const Eigen::Vector3f& p) {
  int best = -1;
  float bestDistance = std::numeric_limits<float>::infinity();
  bool bestIsBone = false;
  for (std::size_t i = 0; i < rig.handles.size(); ++i) {
    const RigHandle& h = rig.handles[i];
    const bool bone = h.type == HandleType::Ellipsoid;
    const float distance = distanceToSegment(p, h.head, h.tail);
    if ((bone && !bestIsBone) || (bone == bestIsBone && distance < bestDistance)) {
      best = int(i);
      bestDistance = distance;
      bestIsBone = bone;
    }
  }
  return best;
}

std::optional<Eigen::Vector3f> surfacePoint(const TriangleGrid& grid, const Ray& ray) {
  if (const auto hit = grid.firstHit(ray.origin, ray.direction, reach(grid, ray))) return ray.at(hit->t);
  return std::nullopt;
}

}  // namespace posemls::ui
