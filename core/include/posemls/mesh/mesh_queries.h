#pragma once
// Geometric queries on a triangle mesh: inside or outside (generalised winding number,
// ray parity), distance to the surface and ray casts, brute force or through a uniform
// grid over the triangles.

#include <Eigen/Core>
#include <cstdint>
#include <optional>
#include <vector>

#include "posemls/mesh/mesh.h"

namespace posemls {

/// Generalised winding number of the triangles of `mesh` at `p`: the sum of their signed
/// solid angles seen from p (Van Oosterom & Strackee) over 4 pi. About 1 inside a closed
/// surface oriented counter-clockwise from outside, about 0 outside (-1 inside one
/// oriented the other way), and still a usable vote near small cracks or holes. O(#F).
double windingNumber(const Mesh& mesh, const Eigen::Vector3d& p);

/// The point of triangle `a b c` closest to `p` (Ericson, Real-Time Collision
/// Detection 5.1.5). A degenerate triangle gives a point on its edges.
Eigen::Vector3d closestPointOnTriangle(const Eigen::Vector3d& p, const Eigen::Vector3d& a, const Eigen::Vector3d& b,
                                       const Eigen::Vector3d& c);

/// Exact distance from `p` to the nearest triangle of `mesh`, O(#F); +infinity for a
/// mesh without triangles.
double distanceToMesh(const Mesh& mesh, const Eigen::Vector3d& p);

/// Where a ray meets a triangle.
struct RayHit {
  float t = 0.0f;              ///< distance along the (unit) ray direction
  std::uint32_t triangle = 0;  ///< index into Mesh::triangles
  bool leaving = false;        ///< the ray crosses from the triangle's back to its front
};

/// A uniform grid of cells over a mesh's bounding box, each listing the triangles whose
/// bounding boxes overlap it, for ray casts, point-in-mesh tests and nearest-point
/// queries in about O(cells crossed) instead of O(#F). Keeps its own copy of the mesh's
/// positions and triangles. All queries are const and safe to call from several threads.
class TriangleGrid {
 public:
  /// Builds the grid with about `trianglesPerCell` triangles per cell on average (at most
  /// 256 cells per axis). An empty mesh gives a grid every query misses. Throws
  /// std::invalid_argument if a triangle indexes past the positions.
  explicit TriangleGrid(const Mesh& mesh, float trianglesPerCell = 2.0f);

  /// Every crossing of the ray `origin + t dir`, 0 < t <= tMax (`dir` need not be unit; t
  /// is measured in units of |dir| normalised to 1), nearest first. A ray through a
  /// shared edge may report both triangles.
  std::vector<RayHit> hits(const Eigen::Vector3f& origin, const Eigen::Vector3f& dir, float tMax) const;

  /// The nearest crossing with 0 < t <= tMax, or nullopt.
  std::optional<RayHit> firstHit(const Eigen::Vector3f& origin, const Eigen::Vector3f& dir, float tMax) const;

  /// True if `p` is inside the surface by ray parity: three rays in fixed, unrelated
  /// directions, each counting its crossings, and the majority decides. Exact for a
  /// closed surface away from it; not meaningful for an open one (use windingNumber()).
  bool contains(const Eigen::Vector3f& p) const;

  /// The point of the surface closest to `p` (p itself for an empty mesh), and in
  /// `distance`, if given, its distance.
  Eigen::Vector3f closestPoint(const Eigen::Vector3f& p, float* distance = nullptr) const;

  /// Bounding box of the mesh's triangles.
  const BoundingBox& bounds() const { return box_; }
  /// Cells along x, y and z.
  const Eigen::Vector3i& resolution() const { return cells_; }

 private:
  Eigen::Vector3i cellOf(const Eigen::Vector3f& p) const;
  std::size_t cellIndex(int i, int j, int k) const {
    return std::size_t(i) + std::size_t(cells_.x()) * (std::size_t(j) + std::size_t(cells_.y()) * std::size_t(k));
  }
  template <class Visit>
  void walk(const Eigen::Vector3f& origin, const Eigen::Vector3f& dir, float tMax, Visit&& visit) const;

  std::vector<Eigen::Vector3f> positions_;
  std::vector<Triangle> triangles_;
  BoundingBox box_;
  Eigen::Vector3f origin_ = Eigen::Vector3f::Zero();  ///< corner of cell (0, 0, 0)
  float cellSize_ = 1.0f;
  Eigen::Vector3i cells_{0, 0, 0};
  std::vector<std::uint32_t> cellStart_;  ///< CSR offsets, #cells + 1
  std::vector<std::uint32_t> cellTriangles_;
};

}  // namespace posemls
