#pragma once
// Per-frame vertex normals on all cores. computeVertexNormals() scatters every triangle's
// normal into its three corners, which cannot run in parallel without races; this keeps a
// vertex-to-triangle index (built once per topology) so each vertex gathers its own faces.
// Each vertex sums its triangles in increasing order, as the serial loop does, so the
// result equals computeVertexNormals()'s (to rounding).
//
// The gather is bound by memory latency, not arithmetic: a subdivided or scanned mesh
// numbers neighbours far apart. So the index visits vertices in a spatial (Morton) order
// of the rest positions and numbers triangles in the order that visit first meets them:
// neighbouring work then reads neighbouring memory (1.5-2x faster at 700k vertices).

#include <cstdint>
#include <span>
#include <vector>

#include "posemls/mesh/mesh.h"

namespace posemls {

class VertexNormals {
 public:
  VertexNormals() = default;
  /// Indexes `triangles` over the vertices of `restPositions` (O(#F + #V log #V), once per
  /// topology; the positions only choose the visiting order). With `weldSeams`, vertices
  /// at the same rest position (a mesh split into pieces or along UV seams) each gather the
  /// triangles of all of them, so they get one normal and the seam shades smoothly, not as
  /// a dark line; without, the result equals computeVertexNormals()'s. Throws
  /// posemls::Error if a triangle names a vertex past the end.
  VertexNormals(const std::vector<Triangle>& triangles, std::span<const Eigen::Vector3f> restPositions,
                bool weldSeams = false);

  std::size_t vertexCount() const { return order_.size(); }
  /// Area-weighted unit normals of `positions` (#V, as computeVertexNormals) over the
  /// triangles this index was built from, into `normals` (resized only when its size
  /// differs). Runs on all cores; safe to call from several threads at once. Throws
  /// posemls::Error if the count differs.
  void compute(std::span<const Eigen::Vector3f> positions, std::vector<Eigen::Vector3f>& normals) const;

 private:
  std::vector<std::uint32_t> order_;    ///< the k-th vertex visited
  std::vector<std::uint32_t> offsets_;  ///< the k-th visited vertex's triangles: faces_[offsets_[k] .. offsets_[k+1])
  std::vector<std::uint32_t> faces_;    ///< renumbered triangle indices, in increasing original order per vertex
  std::vector<Triangle> triangles_;     ///< the triangles, renumbered
};

}  // namespace posemls
