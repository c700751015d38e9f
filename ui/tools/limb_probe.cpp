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

std::optional<LimbCrossing> firstCrossing(const TriangleGrid& grid, const Ray& ray) {
  // By parity, not by which side of a face the ray meets: an inside-out or mixed mesh
  // gives the same crossing. Hits at (about) the same t are one crossing through a shared edge.
  const auto hits = grid.hits(ray.origin, ray.direction, reach(grid, ray));
  const float merge = 1e-6f * (grid.bounds().diagonal() + 1e-30f);
  std::vector<float> crossings;
  for (const RayHit& hit : hits)
    if (crossings.empty() || hit.t > crossings.back() + merge) crossings.push_back(hit.t);
  if (crossings.empty()) return std::nullopt;
  if (grid.contains(ray.origin)) return LimbCrossing{ray.origin, ray.at(crossings.front())};
  if (crossings.size() < 2) return std::nullopt;  // grazes an open surface
  return LimbCrossing{ray.at(crossings[0]), ray.at(crossings[1])};
}

float sectionRadius(const TriangleGrid& grid, const Eigen::Vector3f& p, const Eigen::Vector3f& axis, float reach,
                    float fallback) {
  if (!(axis.norm() > 0.0f) || !grid.contains(p)) return fallback;
  const Eigen::Vector3f a = axis.normalized();
  Eigen::Vector3f u = a.unitOrthogonal(), v = a.cross(u);
  float sum = 0.0f;
  int pairs = 0;
  for (int k = 0; k < 4; ++k) {
    const float angle = float(k) * float(M_PI) / 4.0f;
    const Eigen::Vector3f d = std::cos(angle) * u + std::sin(angle) * v;
    const auto plus = grid.firstHit(p, d, reach), minus = grid.firstHit(p, -d, reach);
    if (!plus || !minus) continue;
    sum += 0.5f * (plus->t + minus->t);
    ++pairs;
  }
  return pairs > 0 ? sum / float(pairs) : fallback;
}

int nearestHandle(const Rig& rig, const Eigen::Vector3f& p) {
  int best = -1;
  float bestDistance = std::numeric_limits<float>::infinity();
  bool bestIsBone = false;
  for (std::size_t i = 0; i < rig.handles.size(); ++i) {
    const Handle& h = rig.handles[i];
    const bool bone = h.type == HandleType::Ellipsoid;
    const Eigen::Vector3f ab = h.tail - h.head;
    const float t = ab.squaredNorm() > 0.0f ? std::clamp((p - h.head).dot(ab) / ab.squaredNorm(), 0.0f, 1.0f) : 0.0f;
    const float distance = (p - (h.head + t * ab)).norm();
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
