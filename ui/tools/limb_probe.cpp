#include "tools/limb_probe.h"

#include <limits>

namespace posemls::ui {

namespace {

float reach(const TriangleGrid& grid, const Ray& ray) {
  const BoundingBox& box = grid.bounds();
  return (ray.origin - box.center()).norm() + box.diagonal() + 1.0f;
}

}  // namespace

std::optional<LimbCrossing> firstCrossing(const TriangleGrid& grid, const Ray& ray) {
  const auto hits = grid.hits(ray.origin, ray.direction, reach(grid, ray));
  std::optional<float> entry;
  for (const RayHit& hit : hits) {
    if (!entry) {
      entry = hit.leaving ? 0.0f : hit.t;  // a first hit leaving: the ray starts inside
      if (!hit.leaving) continue;
    }
    if (hit.leaving && hit.t > *entry + 1e-6f) return LimbCrossing{ray.at(*entry), ray.at(hit.t)};
  }
  return std::nullopt;
}

std::optional<Eigen::Vector3f> surfacePoint(const TriangleGrid& grid, const Ray& ray) {
  if (const auto hit = grid.firstHit(ray.origin, ray.direction, reach(grid, ray))) return ray.at(hit->t);
  return std::nullopt;
}

}  // namespace posemls::ui
