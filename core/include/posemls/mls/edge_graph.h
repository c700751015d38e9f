#pragma once
// The graph topological distances run on: a mesh's edges, or k nearest neighbours
// for a mesh without faces.

#include <cstdint>
#include <utility>
#include <vector>

#include "posemls/base/progress.h"
#include "posemls/mesh/mesh.h"

namespace posemls {

/// An undirected weighted graph in compressed sparse row form.
struct EdgeGraph {
  std::vector<std::uint32_t> offsets;     ///< #V + 1; neighbours of v are [offsets[v], offsets[v+1])
  std::vector<std::uint32_t> neighbours;  ///< neighbour vertex indices
  std::vector<float> lengths;             ///< edge lengths, parallel to neighbours
  std::vector<std::uint32_t> component;   ///< connected component of each vertex
  std::size_t componentCount = 0;

  std::size_t vertexCount() const { return offsets.empty() ? 0 : offsets.size() - 1; }
};

/// Pieces (connected components of the triangles) closer than this fraction of the
/// bounding box's diagonal are joined for topology (docs/DEFORMATION.md "Pieces"): a
/// mesh split along seams, or clothing, eyes and armour modelled apart from the body,
/// weigh as the surface they touch instead of as an island of their own.
inline constexpr float kPieceJoinFraction = 0.015f;

/// A joint between two pieces: vertices a and b, in different pieces.
struct PieceBridge {
  std::uint32_t a, b;
};

/// Each vertex outside the mesh's largest piece joined to its nearest vertex of another
/// piece, where that lies within `maxDistance`; none for a mesh of one piece or without
/// triangles. Vertices no triangle uses take no part. O(n log n) in the vertices outside
/// the largest piece. Pieces are those of `mesh`'s own triangles: pass a welded topology
/// (weld.h) for a file split along seams.
std::vector<PieceBridge> pieceBridges(const Mesh& mesh, float maxDistance);

/// The edge graph of `mesh`'s welded triangles (weld.h; each welded-away vertex joined to
/// its representative by a zero-length edge) and its pieces' bridges (pieceBridges within
/// kPieceJoinFraction of the diagonal); if the mesh has no triangles, a symmetric graph
/// joining each vertex to its `knn` nearest neighbours (a k-d tree). Vertices no triangle
/// uses stay isolated. `progress` gets [0, 1]; Cancelled is thrown when it returns false.
EdgeGraph buildEdgeGraph(const Mesh& mesh, int knn = 8, const ProgressCallback& progress = {});

/// A start vertex for shortest paths and the distance it starts at.
struct Seed {
  std::uint32_t vertex;
  float distance;
};

/// Dijkstra from `seeds` (a negative start counts as 0) over `graph`, with a radix heap:
/// `distance` (#V) gets the shortest path length, +infinity where no seed reaches.
void shortestPaths(const EdgeGraph& graph, const std::vector<Seed>& seeds, std::vector<float>& distance);

}  // namespace posemls
