#include "posemls/mesh/mesh_queries.h"

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>
#include <stdexcept>
#include <string>

namespace posemls {

namespace {

using Vec3d = Eigen::Vector3d;

/// Möller-Trumbore in double precision: t of the crossing, or a negative number.
double intersectTriangle(const Vec3d& origin, const Vec3d& dir, const Vec3d& a, const Vec3d& b, const Vec3d& c, bool& leaving) {
  const Vec3d e1 = b - a, e2 = c - a;
  const Vec3d pvec = dir.cross(e2);
  const double det = e1.dot(pvec);
  if (std::abs(det) < 1e-300) return -1.0;
  const double inv = 1.0 / det;
  const Vec3d tvec = origin - a;
  const double u = tvec.dot(pvec) * inv;
  if (u < 0.0 || u > 1.0) return -1.0;
  const Vec3d qvec = tvec.cross(e1);
  const double v = dir.dot(qvec) * inv;
  if (v < 0.0 || u + v > 1.0) return -1.0;
  leaving = det < 0.0;  // the ray runs along the face normal e1 x e2: from back to front
  return e2.dot(qvec) * inv;
}

// intersectTriangle on face `t` of `positions`, in double precision.
double intersectFace(const std::vector<Eigen::Vector3f>& positions, const Triangle& t, const Vec3d& origin, const Vec3d& dir,
                     bool& leaving) {
  return intersectTriangle(origin, dir, positions[t[0]].cast<double>(), positions[t[1]].cast<double>(),
                           positions[t[2]].cast<double>(), leaving);
}

}  // namespace

double windingNumber(const Mesh& mesh, const Vec3d& p) {
  double sum = 0.0;
  for (const Triangle& t : mesh.triangles) {
    const Vec3d a = mesh.positions[t[0]].cast<double>() - p;
    const Vec3d b = mesh.positions[t[1]].cast<double>() - p;
    const Vec3d c = mesh.positions[t[2]].cast<double>() - p;
    const double la = a.norm(), lb = b.norm(), lc = c.norm();
    const double numerator = a.dot(b.cross(c));
    const double denominator = la * lb * lc + a.dot(b) * lc + b.dot(c) * la + c.dot(a) * lb;
    sum += 2.0 * std::atan2(numerator, denominator);
  }
  return sum / (4.0 * std::numbers::pi);
}

Vec3d closestPointOnTriangle(const Vec3d& p, const Vec3d& a, const Vec3d& b, const Vec3d& c) {
  const Vec3d ab = b - a, ac = c - a, ap = p - a;
  const double d1 = ab.dot(ap), d2 = ac.dot(ap);
  if (d1 <= 0.0 && d2 <= 0.0) return a;
  const Vec3d bp = p - b;
  const double d3 = ab.dot(bp), d4 = ac.dot(bp);
  if (d3 >= 0.0 && d4 <= d3) return b;
  const double vc = d1 * d4 - d3 * d2;
  if (vc <= 0.0 && d1 >= 0.0 && d3 <= 0.0) return a + ab * (d1 / (d1 - d3));
  const Vec3d cp = p - c;
  const double d5 = ab.dot(cp), d6 = ac.dot(cp);
  if (d6 >= 0.0 && d5 <= d6) return c;
  const double vb = d5 * d2 - d1 * d6;
  if (vb <= 0.0 && d2 >= 0.0 && d6 <= 0.0) return a + ac * (d2 / (d2 - d6));
  const double va = d3 * d6 - d5 * d4;
  if (va <= 0.0 && (d4 - d3) >= 0.0 && (d5 - d6) >= 0.0) return b + (c - b) * ((d4 - d3) / ((d4 - d3) + (d5 - d6)));
  const double sum = va + vb + vc;
  if (!(std::abs(sum) > 0.0)) return a;  // degenerate: every edge test above was borderline
  const double denom = 1.0 / sum;
  return a + ab * (vb * denom) + ac * (vc * denom);
}

double distanceToMesh(const Mesh& mesh, const Vec3d& p) {
  double best = std::numeric_limits<double>::infinity();
  for (const Triangle& t : mesh.triangles) {
    const Vec3d q = closestPointOnTriangle(p, mesh.positions[t[0]].cast<double>(), mesh.positions[t[1]].cast<double>(),
                                           mesh.positions[t[2]].cast<double>());
    best = std::min(best, (p - q).squaredNorm());
  }
  return std::sqrt(best);
}

TriangleGrid::TriangleGrid(const Mesh& mesh, float trianglesPerCell) : positions_(mesh.positions), triangles_(mesh.triangles) {
  for (const Triangle& t : triangles_)
    for (std::uint32_t v : t)
      if (v >= positions_.size())
        throw std::invalid_argument("TriangleGrid: a triangle uses vertex " + std::to_string(v) + " of " +
                                    std::to_string(positions_.size()));
  for (const Triangle& t : triangles_)
    for (std::uint32_t v : t) {
      box_.min = box_.min.cwiseMin(positions_[v]);
      box_.max = box_.max.cwiseMax(positions_[v]);
    }
  if (triangles_.empty()) return;
  const Eigen::Vector3f extent = (box_.max - box_.min).cwiseMax(1e-6f * std::max(1.0f, (box_.max - box_.min).maxCoeff()));
  // About F * trianglesPerCell^-1 cells over the box, cubic cells, 1..256 per axis.
  const double cellsWanted = std::max(1.0, double(triangles_.size()) / std::max(0.1, double(trianglesPerCell)));
  cellSize_ = float(std::cbrt(double(extent.x()) * extent.y() * extent.z() / cellsWanted));
  cellSize_ = std::max(cellSize_, extent.maxCoeff() / 256.0f);
  for (int a = 0; a < 3; ++a) cells_[a] = std::clamp(int(std::ceil(extent[a] / cellSize_)), 1, 256);
  // Centre the grid on the box and pad it by a small fraction of a cell, so no vertex sits on its outer faces.
  const Eigen::Vector3f span = cellSize_ * cells_.cast<float>();
  cellSize_ *= 1.001f;
  origin_ = 0.5f * (box_.min + box_.max) - 0.5f * 1.001f * span;

  const std::size_t cellCount = std::size_t(cells_.x()) * cells_.y() * cells_.z();
  std::vector<std::uint32_t> counts(cellCount + 1, 0);
  const auto forCells = [&](const Triangle& t, auto&& f) {
    Eigen::Vector3f lo = positions_[t[0]], hi = lo;
    for (int c = 1; c < 3; ++c) {
      lo = lo.cwiseMin(positions_[t[c]]);
      hi = hi.cwiseMax(positions_[t[c]]);
    }
    const Eigen::Vector3i a = cellOf(lo), b = cellOf(hi);
    for (int k = a.z(); k <= b.z(); ++k)
      for (int j = a.y(); j <= b.y(); ++j)
        for (int i = a.x(); i <= b.x(); ++i) f(cellIndex(i, j, k));
  };
  for (const Triangle& t : triangles_) forCells(t, [&](std::size_t c) { ++counts[c + 1]; });
  for (std::size_t c = 0; c < cellCount; ++c) counts[c + 1] += counts[c];
  cellStart_ = counts;
  cellTriangles_.resize(cellStart_.back());
  for (std::uint32_t f = 0; f < triangles_.size(); ++f)
    forCells(triangles_[f], [&](std::size_t c) { cellTriangles_[counts[c]++] = f; });
}

Eigen::Vector3i TriangleGrid::cellOf(const Eigen::Vector3f& p) const {
  Eigen::Vector3i c;
  for (int a = 0; a < 3; ++a) c[a] = std::clamp(int(std::floor((p[a] - origin_[a]) / cellSize_)), 0, cells_[a] - 1);
  return c;
}

template <class Visit>
void TriangleGrid::walk(const Eigen::Vector3f& origin, const Eigen::Vector3f& dir, float tMax, Visit&& visit) const {
  if (triangles_.empty()) return;
  // Clip the ray to the grid (slabs), then step cell by cell (Amanatides & Woo).
  const Eigen::Vector3f lo = origin_, hi = origin_ + cellSize_ * cells_.cast<float>();
  float t0 = 0.0f, t1 = tMax;
  for (int a = 0; a < 3; ++a) {
    if (std::abs(dir[a]) < 1e-20f) {
      if (origin[a] < lo[a] || origin[a] > hi[a]) return;
      continue;
    }
    float ta = (lo[a] - origin[a]) / dir[a], tb = (hi[a] - origin[a]) / dir[a];
    if (ta > tb) std::swap(ta, tb);
    t0 = std::max(t0, ta);
    t1 = std::min(t1, tb);
  }
  if (t0 > t1) return;
  Eigen::Vector3i cell = cellOf(origin + t0 * dir);
  Eigen::Vector3i step;
  Eigen::Vector3f next, delta;
  for (int a = 0; a < 3; ++a) {
    if (dir[a] > 0.0f) {
      step[a] = 1;
      next[a] = (origin_[a] + float(cell[a] + 1) * cellSize_ - origin[a]) / dir[a];
      delta[a] = cellSize_ / dir[a];
    } else if (dir[a] < 0.0f) {
      step[a] = -1;
      next[a] = (origin_[a] + float(cell[a]) * cellSize_ - origin[a]) / dir[a];
      delta[a] = -cellSize_ / dir[a];
    } else {
      step[a] = 0;
      next[a] = std::numeric_limits<float>::infinity();
      delta[a] = std::numeric_limits<float>::infinity();
    }
  }
  float enter = t0;
  for (;;) {
    int axis = 0;
    if (next[1] < next[axis]) axis = 1;
    if (next[2] < next[axis]) axis = 2;
    const float leave = std::min(next[axis], t1);
    if (!visit(cellIndex(cell.x(), cell.y(), cell.z()), enter, leave)) return;
    if (next[axis] > t1) return;
    enter = leave;
    cell[axis] += step[axis];
    if (cell[axis] < 0 || cell[axis] >= cells_[axis]) return;
    next[axis] += delta[axis];
  }
}

std::vector<RayHit> TriangleGrid::hits(const Eigen::Vector3f& origin, const Eigen::Vector3f& direction, float tMax) const {
  std::vector<RayHit> out;
  const float length = direction.norm();
  if (!(length > 0.0f)) return out;
  const Eigen::Vector3f dir = direction / length;
  const Vec3d o = origin.cast<double>(), d = dir.cast<double>();
  bool first = true;
  const double slack = 1e-4 * cellSize_;  // rounding in the cell walk; duplicates are removed below
  walk(origin, dir, tMax, [&](std::size_t c, float enter, float leave) {
    // A triangle spanning several cells is counted only in the cell its hit lies in (the
    // first cell also takes hits just before it, the last those just after).
    for (std::uint32_t i = cellStart_[c]; i < cellStart_[c + 1]; ++i) {
      const std::uint32_t f = cellTriangles_[i];
      bool leaving = false;
      const double hit = intersectFace(positions_, triangles_[f], o, d, leaving);
      if (!(hit > 0.0 && hit <= tMax)) continue;
      if ((!first && hit < double(enter) - slack) || (hit >= double(leave) + slack && leave < tMax)) continue;
      out.push_back({float(hit), f, leaving});
    }
    first = false;
    return true;
  });
  std::sort(out.begin(), out.end(),
            [](const RayHit& a, const RayHit& b) { return a.t < b.t || (a.t == b.t && a.triangle < b.triangle); });
  // A hit exactly on a cell boundary can still be seen from both cells.
  out.erase(std::unique(out.begin(), out.end(), [](const RayHit& a, const RayHit& b) { return a.triangle == b.triangle; }),
            out.end());
  return out;
}

std::optional<RayHit> TriangleGrid::firstHit(const Eigen::Vector3f& origin, const Eigen::Vector3f& direction, float tMax) const {
  std::optional<RayHit> best;
  const float length = direction.norm();
  if (!(length > 0.0f)) return best;
  const Eigen::Vector3f dir = direction / length;
  const Vec3d o = origin.cast<double>(), d = dir.cast<double>();
  walk(origin, dir, tMax, [&](std::size_t c, float, float leave) {
    for (std::uint32_t i = cellStart_[c]; i < cellStart_[c + 1]; ++i) {
      const std::uint32_t f = cellTriangles_[i];
      bool leaving = false;
      const double hit = intersectFace(positions_, triangles_[f], o, d, leaving);
      if (hit > 0.0 && hit <= tMax && (!best || hit < best->t)) best = RayHit{float(hit), f, leaving};
    }
    // A hit in a later cell cannot be nearer than one that lies within this cell.
    return !(best && best->t <= leave);
  });
  return best;
}

bool TriangleGrid::contains(const Eigen::Vector3f& p) const {
  if (triangles_.empty()) return false;
  // Directions with no simple ratios between their components, so they rarely graze an
  // edge or run along an axis-aligned face.
  static const Eigen::Vector3f kDirections[3] = {Eigen::Vector3f(0.5377f, 0.8083f, 0.2396f).normalized(),
                                                 Eigen::Vector3f(-0.6947f, 0.1893f, 0.6939f).normalized(),
                                                 Eigen::Vector3f(0.2113f, -0.7391f, -0.6397f).normalized()};
  if ((p.array() < box_.min.array()).any() || (p.array() > box_.max.array()).any()) return false;
  const float far = 2.0f * box_.diagonal() + 1.0f;
  int votes = 0;
  for (int r = 0; r < 3; ++r) {
    // Either way along the line gives the parity; take the shorter way out of the box.
    const Eigen::Vector3f d = kDirections[r];
    const Eigen::Vector3f toward = (d.array() > 0.0f).select(box_.max - p, p - box_.min);
    const Eigen::Vector3f away = (d.array() > 0.0f).select(p - box_.min, box_.max - p);
    const float outForward = (toward.array() / d.array().abs()).minCoeff();
    const float outBackward = (away.array() / d.array().abs()).minCoeff();
    if (hits(p, outForward <= outBackward ? d : Eigen::Vector3f(-d), far).size() % 2 == 1) ++votes;
    if (votes == 2 || (r == 1 && votes == 0)) break;
  }
  return votes >= 2;
}

Eigen::Vector3f TriangleGrid::closestPoint(const Eigen::Vector3f& p, float* distance) const {
  if (triangles_.empty()) {
    if (distance) *distance = std::numeric_limits<float>::infinity();
    return p;
  }
  const Eigen::Vector3i c = cellOf(p);
  const Vec3d pd = p.cast<double>();
  double best = std::numeric_limits<double>::infinity();
  Vec3d bestPoint = pd;
  const int maxRing = cells_.maxCoeff();
  for (int r = 0; r <= maxRing; ++r) {
    for (int k = c.z() - r; k <= c.z() + r; ++k) {
      if (k < 0 || k >= cells_.z()) continue;
      for (int j = c.y() - r; j <= c.y() + r; ++j) {
        if (j < 0 || j >= cells_.y()) continue;
        const bool shellJK = std::abs(k - c.z()) == r || std::abs(j - c.y()) == r;
        for (int i = c.x() - r; i <= c.x() + r; i += (shellJK || r == 0) ? 1 : 2 * r) {
          if (i < 0 || i >= cells_.x()) continue;
          // Skip a cell whose box is already farther than the best so far.
          const Eigen::Vector3f cellLo = origin_ + cellSize_ * Eigen::Vector3f(float(i), float(j), float(k));
          const Eigen::Vector3f gap = (cellLo - p).cwiseMax(p - cellLo - Eigen::Vector3f::Constant(cellSize_)).cwiseMax(0.0f);
          if (double(gap.squaredNorm()) >= best) continue;
          const std::size_t cell = cellIndex(i, j, k);
          for (std::uint32_t n = cellStart_[cell]; n < cellStart_[cell + 1]; ++n) {
            const Triangle& t = triangles_[cellTriangles_[n]];
            const Vec3d q = closestPointOnTriangle(pd, positions_[t[0]].cast<double>(), positions_[t[1]].cast<double>(),
                                                   positions_[t[2]].cast<double>());
            const double d2 = (q - pd).squaredNorm();
            if (d2 < best) best = d2, bestPoint = q;
          }
        }
      }
    }
    // Every cell beyond ring r is at least r cells from p's cell, so at least r * cellSize
    // from p (for p outside the grid too: its projection onto the grid lies in that cell).
    const double bound = double(r) * cellSize_;
    if (bound * bound >= best) break;
  }
  if (distance) *distance = float(std::sqrt(best));
  return bestPoint.cast<float>();
}

}  // namespace posemls
