#include "posemls/mls/deformation_metrics.h"

#include <algorithm>
#include <cmath>

#include "posemls/mesh/geometry.h"

namespace posemls {

std::vector<std::pair<std::uint32_t, std::uint32_t>> uniqueEdges(const std::vector<Triangle>& triangles) {
  std::vector<std::pair<std::uint32_t, std::uint32_t>> edges;
  edges.reserve(triangles.size() * 3);
  for (const Triangle& t : triangles)
    for (int k = 0; k < 3; ++k)
      if (t[k] != t[(k + 1) % 3]) edges.emplace_back(std::min(t[k], t[(k + 1) % 3]), std::max(t[k], t[(k + 1) % 3]));
  std::sort(edges.begin(), edges.end());
  edges.erase(std::unique(edges.begin(), edges.end()), edges.end());
  return edges;
}

namespace {

template <class Visit>
void forEachEdge(const std::vector<Triangle>& triangles, Visit visit) {
  for (const auto& [a, b] : uniqueEdges(triangles)) visit(a, b);
}

}  // namespace

EdgeStretch edgeStretch(const std::vector<Eigen::Vector3f>& rest, const std::vector<Eigen::Vector3f>& deformed,
                        const std::vector<Triangle>& triangles) {
  EdgeStretch s;
  std::size_t count = 0;
  forEachEdge(triangles, [&](std::uint32_t a, std::uint32_t b) {
    const double l = (rest[a] - rest[b]).norm();
    if (l <= 0.0) return;
    const double change = std::fabs((deformed[a] - deformed[b]).norm() - l) / l;
    s.mean += change;
    s.max = std::max(s.max, change);
    ++count;
  });
  if (count) s.mean /= double(count);
  return s;
}

namespace {

// Per vertex: sum e' e^T over its incident edges (e rest, e' deformed).
std::vector<Eigen::Matrix3f> oneRingCovariances(const std::vector<Eigen::Vector3f>& rest,
                                                const std::vector<Eigen::Vector3f>& deformed,
                                                const std::vector<Triangle>& triangles) {
  std::vector<Eigen::Matrix3f> covariance(rest.size(), Eigen::Matrix3f::Zero());
  forEachEdge(triangles, [&](std::uint32_t a, std::uint32_t b) {
    const Eigen::Matrix3f c = (deformed[b] - deformed[a]) * (rest[b] - rest[a]).transpose();
    covariance[a] += c;
    covariance[b] += c;  // the reversed edge gives the same outer product
  });
  return covariance;
}

}  // namespace

TriangleDamage triangleDamage(const std::vector<Eigen::Vector3f>& rest, const std::vector<Eigen::Vector3f>& deformed,
                              const std::vector<Triangle>& triangles) {
  const std::vector<Eigen::Matrix3f> covariance = oneRingCovariances(rest, deformed, triangles);
  TriangleDamage damage;
  for (const Triangle& t : triangles) {
    const Eigen::Vector3f n0 = (rest[t[1]] - rest[t[0]]).cross(rest[t[2]] - rest[t[0]]);
    const Eigen::Vector3f n1 = (deformed[t[1]] - deformed[t[0]]).cross(deformed[t[2]] - deformed[t[0]]);
    if (!(n0.norm() > 0.0f)) continue;
    if (n1.norm() < 0.2f * n0.norm()) ++damage.collapsed;
    const Eigen::Matrix3f turn = nearestRotation(covariance[t[0]] + covariance[t[1]] + covariance[t[2]]);
    if (n1.dot(turn * n0) < 0.0f) ++damage.folded;
  }
  return damage;
}

std::vector<Eigen::Quaternionf> localRotations(const std::vector<Eigen::Vector3f>& rest,
                                               const std::vector<Eigen::Vector3f>& deformed,
                                               const std::vector<Triangle>& triangles) {
  const std::vector<Eigen::Matrix3f> covariance = oneRingCovariances(rest, deformed, triangles);
  std::vector<Eigen::Quaternionf> out(rest.size());
  for (std::size_t v = 0; v < rest.size(); ++v) out[v] = Eigen::Quaternionf(nearestRotation(covariance[v]));
  return out;
}

double meanRotationDifferenceDegrees(const std::vector<Eigen::Quaternionf>& a, const std::vector<Eigen::Quaternionf>& b) {
  double total = 0.0;
  for (std::size_t v = 0; v < a.size(); ++v) total += a[v].angularDistance(b[v]);
  return a.empty() ? 0.0 : total / double(a.size()) * 180.0 / M_PI;
}

}  // namespace posemls
