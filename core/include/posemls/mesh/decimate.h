#pragma once
// A lighter stand-in of a mesh for drawing while the user interacts (the display proxy):
// OpenMesh's Decimater with quadric error metrics collapses half-edges, so every vertex
// that survives keeps its rest position, and the proxy is a subset of the rest vertices
// (whose weights the deformer already has) with new triangles over them.

#include <cstdint>
#include <vector>

#include "posemls/base/progress.h"
#include "posemls/mesh/mesh.h"

namespace posemls {

struct DecimatedMesh {
  Mesh mesh;                                ///< the proxy: positions are rest positions of `sourceVertex`
  std::vector<std::uint32_t> sourceVertex;  ///< proxy vertex i is rest vertex sourceVertex[i] (increasing)
};

/// Meshes above this many vertices are simplified a piece at a time (see decimateMesh).
inline constexpr std::size_t kDecimatePieceVertices = 500000;

/// Simplifies `rest` to about `targetVertices` vertices (never more than it has; vertices
/// no triangle uses are dropped). A mesh of more than `pieceVertices` used vertices is
/// simplified in pieces of about that size (runs of nearby triangles, their shared
/// vertices kept until a last pass over the union), which bounds the memory OpenMesh
/// needs to one piece's. Throws posemls::Error for an empty mesh, a triangle naming a
/// vertex past the end or a target below 4, Cancelled if `progress` returns false.
DecimatedMesh decimateMesh(const Mesh& rest, std::size_t targetVertices, const ProgressCallback& progress = {},
                           std::size_t pieceVertices = kDecimatePieceVertices);

}  // namespace posemls
