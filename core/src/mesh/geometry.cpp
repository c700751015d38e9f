#include "posemls/mesh/geometry.h"

#include <Eigen/Cholesky>
#include <Eigen/Geometry>
#include <Eigen/SVD>
#include <cmath>
#include <limits>
#include <numbers>
#include <vector>

namespace posemls {

Eigen::Matrix3f nearestRotation(const Eigen::Matrix3f& m) {
  Eigen::JacobiSVD<Eigen::Matrix3f> svd(m, Eigen::ComputeFullU | Eigen::ComputeFullV);
  if (!(svd.singularValues()(0) > 0.0f)) return Eigen::Matrix3f::Identity();
  Eigen::Matrix3f d = Eigen::Matrix3f::Identity();
  d(2, 2) = (svd.matrixU() * svd.matrixV().transpose()).determinant() < 0.0f ? -1.0f : 1.0f;
  return svd.matrixU() * d * svd.matrixV().transpose();
}

void perpendicularBasis(const Eigen::Vector3f& axis, Eigen::Vector3f& u, Eigen::Vector3f& v) {
  const Eigen::Vector3f helper = std::abs(axis.x()) < 0.8f ? Eigen::Vector3f::UnitX() : Eigen::Vector3f::UnitY();
  u = axis.cross(helper).normalized();
  v = axis.cross(u).normalized();
}

CrossSection probeCrossSection(const TriangleGrid& grid, const Eigen::Vector3f& p, const Eigen::Vector3f& axis, float reach,
                               int pairCount) {
  Eigen::Vector3f u, v;
  perpendicularBasis(axis, u, v);
  const int half = std::max(2, pairCount);
  struct Pair {
    Eigen::Vector2f d;
    float a, b;
  };
  std::vector<Pair> pairs;
  float shortest = std::numeric_limits<float>::infinity();
  CrossSection s;
  for (int k = 0; k < half; ++k) {
    const float angle = float(std::numbers::pi) * float(k) / float(half);
    const Eigen::Vector2f d2(std::cos(angle), std::sin(angle));
    const Eigen::Vector3f d = d2.x() * u + d2.y() * v;
    const auto a = grid.firstHit(p, d, reach), b = grid.firstHit(p, -d, reach);
    if (!a || !b) {
      ++s.openPairs;
      continue;
    }
    pairs.push_back({d2, a->t, b->t});
    shortest = std::min(shortest, a->t + b->t);
  }
  if (pairs.empty()) return s;
  Eigen::Matrix2f normal = Eigen::Matrix2f::Zero();
  Eigen::Vector2f rhs = Eigen::Vector2f::Zero();
  float chordSum = 0.0f;
  for (const Pair& pair : pairs) {
    chordSum += 0.5f * (pair.a + pair.b);
    if (pair.a + pair.b > 2.0f * shortest) continue;
    ++s.closedPairs;
    normal += pair.d * pair.d.transpose();
    rhs += 0.5f * (pair.a - pair.b) * pair.d;
  }
  s.meanHalfChord = chordSum / float(pairs.size());
  // A little regularisation: with chords in one direction only, move along it alone.
  normal += 1e-3f * float(s.closedPairs) * Eigen::Matrix2f::Identity();
  const Eigen::Vector2f x = normal.ldlt().solve(rhs);
  s.shift = x.x() * u + x.y() * v;
  return s;
}

float sectionRadius(const TriangleGrid& grid, const Eigen::Vector3f& p, const Eigen::Vector3f& axis, float reach,
                    float fallback) {
  if (!(axis.norm() > 0.0f) || !grid.contains(p)) return fallback;
  const CrossSection s = probeCrossSection(grid, p, axis.normalized(), reach, 4);
  return s.closedPairs > 0 ? s.meanHalfChord : fallback;
}

std::optional<MeshPassage> firstPassage(const TriangleGrid& grid, const Eigen::Vector3f& origin, const Eigen::Vector3f& dir) {
  const BoundingBox& box = grid.bounds();
  const float reach = (origin - box.center()).norm() + box.diagonal() + 1.0f;
  // Hits at (about) the same t are one crossing through a shared edge.
  const auto hits = grid.hits(origin, dir, reach);
  const float merge = 1e-6f * (box.diagonal() + 1e-30f);
  std::vector<float> crossings;
  for (const RayHit& hit : hits)
    if (crossings.empty() || hit.t > crossings.back() + merge) crossings.push_back(hit.t);
  if (crossings.empty()) return std::nullopt;
  if (grid.contains(origin)) return MeshPassage{origin, origin + crossings.front() * dir};
  if (crossings.size() < 2) return std::nullopt;  // grazes an open surface
  return MeshPassage{origin + crossings[0] * dir, origin + crossings[1] * dir};
}

}  // namespace posemls
