#pragma once
// Per-frame vertex normals on all cores. computeVertexNormals() scatters every triangle's
// normal into its three corners, which cannot run in parallel without races; this keeps a
// vertex-to-triangle index (built once per topology) so each vertex gathers its own faces.
// Each vertex sums its triangles in increasing order, as the serial loop does, so the
// result equals computeVertexNormals()'s (to rounding).

#include <cstdint>
#include <span>
#include <vector>

#include "posemls/mesh/mesh.h"

namespace posemls {

class VertexNormals {
 public:
  VertexNormals() = default;
  /// Indexes `triangles` over `vertexCount` vertices (O(#F), once per topology). Throws
  /// posemls::Error if a triangle names a vertex >= vertexCount.
  VertexNormals(const std::vector<Triangle>& triangles, std::size_t vertexCount);

  std::size_t vertexCount() const { return offsets_.empty() ? 0 : offsets_.size() - 1; }
  /// Area-weighted unit normals of `positions` (#V, as computeVertexNormals) over the
  /// `triangles` this index was built from, into `normals` (resized only when its size
  /// differs). Runs on all cores. Throws posemls::Error if a count differs.
  void compute(std::span<const Eigen::Vector3f> positions, const std::vector<Triangle>& triangles,
               std::vector<Eigen::Vector3f>& normals) const;

 private:
  std::vector<std::uint32_t> offsets_;      ///< vertex v's triangles are faces_[offsets_[v] .. offsets_[v+1])
  std::vector<std::uint32_t> faces_;        ///< triangle indices, increasing per vertex
  mutable std::vector<Eigen::Vector3f> faceNormals_;  ///< scratch, #F
};

}  // namespace posemls
