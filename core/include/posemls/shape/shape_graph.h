#pragma once
// The mesh's surface as a graph for shape analysis: its vertices clustered on a uniform
// grid (about ShapeGraphOptions::nodes cells), a node per occupied cell at the mean of
// its vertices, an edge where a triangle edge joins two cells. Clustering welds what is
// split by position (glTF seams, triangle soups), reads quads and either winding alike,
// and makes the analysis cost independent of the mesh's size. Pieces that nearly touch
// are bridged (cells adjacent on the grid), specks (pieces of a tiny share of the
// vertices) are left out.

#include <Eigen/Core>
#include <cstdint>
#include <limits>
#include <span>
#include <vector>

#include "posemls/mesh/mesh.h"

namespace posemls {

struct ShapeGraphOptions {
  std::size_t nodes = 12000;  ///< about how many grid cells the surface should occupy
  /// A piece with fewer than this share of the mesh's vertices is a speck (a button, a
  /// stray triangle) and gets no node.
  float speckShare = 0.002f;
};

struct ShapeGraph {
  std::vector<Eigen::Vector3f> positions;  ///< per node: the mean of its vertices
  std::vector<std::uint32_t> weight;       ///< per node: how many mesh vertices it holds
  /// CSR adjacency: node n's neighbours are neighbours[offsets[n] .. offsets[n + 1]),
  /// with the Euclidean lengths in lengths[] (the same slots).
  std::vector<std::uint32_t> offsets, neighbours;
  std::vector<float> lengths;
  /// Per mesh vertex: its node, or kNoNode (a speck's vertex, or one no triangle uses).
  std::vector<std::uint32_t> nodeOfVertex;
  float cellSize = 0.0f;   ///< the grid's cell edge, mesh units
  std::size_t pieces = 0;  ///< pieces of the clustered surface before bridging (specks included)
  std::size_t specks = 0;  ///< pieces left out as specks
  std::size_t bridges = 0; ///< edges added between pieces that nearly touch

  static constexpr std::uint32_t kNoNode = 0xffffffffu;
  std::size_t nodeCount() const { return positions.size(); }
  std::span<const std::uint32_t> neighboursOf(std::uint32_t n) const {
    return {neighbours.data() + offsets[n], offsets[n + 1] - offsets[n]};
  }
  std::span<const float> lengthsOf(std::uint32_t n) const { return {lengths.data() + offsets[n], offsets[n + 1] - offsets[n]}; }
};

/// The graph of `mesh` (see the header comment). A mesh without triangles is clustered
/// by position and its nodes joined to the grid neighbours (a point cloud). O(#V + #F).
ShapeGraph buildShapeGraph(const Mesh& mesh, const ShapeGraphOptions& options = {});

/// Shortest-path distances over the graph from `sources` (each at distance 0), Dijkstra;
/// +infinity where no path reaches, and beyond `limit` (nodes farther are not visited).
/// `parent`, when given, gets each node's predecessor on its shortest path (kNoNode for a
/// source or an unreached node).
std::vector<float> graphDistances(const ShapeGraph& graph, std::span<const std::uint32_t> sources,
                                  std::vector<std::uint32_t>* parent = nullptr,
                                  float limit = std::numeric_limits<float>::infinity());

}  // namespace posemls
