#pragma once
// The triangle mesh every part of PoseMLS works on: plain arrays in file order.

#include <Eigen/Core>
#include <array>
#include <cstdint>
#include <limits>
#include <span>
#include <vector>

namespace posemls {

using Triangle = std::array<std::uint32_t, 3>;

/// A triangle mesh in the vertex order of the file it came from. Vertices that no
/// triangle uses are kept so a deformed mesh can be written back with the same count.
struct Mesh {
  std::vector<Eigen::Vector3f> positions;  ///< #V positions, file order
  std::vector<Triangle> triangles;         ///< #F triangles, indices into positions

  std::size_t vertexCount() const { return positions.size(); }
  std::size_t faceCount() const { return triangles.size(); }
};

/// Axis-aligned bounding box of the positions; an empty mesh gives min > max.
struct BoundingBox {
  Eigen::Vector3f min{Eigen::Vector3f::Constant(std::numeric_limits<float>::max())};
  Eigen::Vector3f max{Eigen::Vector3f::Constant(std::numeric_limits<float>::lowest())};
  float diagonal() const { return min.x() <= max.x() ? (max - min).norm() : 0.0f; }
  Eigen::Vector3f center() const { return 0.5f * (min + max); }
};

/// Bounding box of all positions (unused vertices included).
BoundingBox boundingBox(const std::vector<Eigen::Vector3f>& positions);

/// Area-weighted vertex normals of `positions` over `triangles` (#V by 3, unit length;
/// a vertex no triangle touches, or whose faces have zero area, gets (0, 0, 1)).
/// `normals` is resized only when its size differs, so a per-frame call does not allocate.
void computeVertexNormals(const std::vector<Eigen::Vector3f>& positions, const std::vector<Triangle>& triangles,
                          std::vector<Eigen::Vector3f>& normals);
/// The same into a caller's array of #V normals (for baking many frames without copies).
void computeVertexNormals(std::span<const Eigen::Vector3f> positions, const std::vector<Triangle>& triangles,
                          std::span<Eigen::Vector3f> normals);

}  // namespace posemls
