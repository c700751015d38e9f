#pragma once
// Coincident vertices as one for topology. Files split vertices where an attribute
// changes (glTF along UV seams, a three.js export into a triangle soup, STL always): the
// surface is one piece, the file's vertex list says hundreds. Everything that reads the
// surface's connectivity (pieces, boundary edges, orientation, geodesics, bone heat, the
// shape's skeleton) reads the welded topology; positions, sampling and every export keep
// the file's own vertices in their order and count, so a re-export stays index-compatible.

#include <cstdint>
#include <vector>

#include "posemls/mesh/mesh.h"

namespace posemls {

/// Vertices closer than this fraction of the bounding box's diagonal are one vertex.
inline constexpr float kWeldFraction = 1e-6f;

struct Weld {
  /// Per vertex, the smallest index of the vertices at its position (itself when alone).
  std::vector<std::uint32_t> representative;
  /// Vertices whose representative is another vertex.
  std::size_t welded = 0;
};

/// How many distinct positions within reach each one is joined to at most (a crowd of
/// near-coincident ones still joins through chains of them).
inline constexpr std::size_t kWeldNeighbours = 64;

/// The coincident vertices of `mesh` (within `fraction` of its diagonal; transitively),
/// by a k-d tree in O(n log n) on all cores, however many share one place.
Weld findCoincidentVertices(const Mesh& mesh, float fraction = kWeldFraction);

/// The topology to read: `mesh` itself when no vertex is welded (or a triangle indexes
/// past the positions: the caller reports that), else `storage` holding the same positions
/// with every triangle over representatives (the welded-away vertices left unused) except
/// those welding collapses (two corners at one place: no area, no edge; a UV sphere's pole
/// row). `fileFaces`, when given, gets the file's index of each of storage's triangles
/// (left empty when `mesh` itself is returned: the identity).
const Mesh& weldedTopology(const Mesh& mesh, const Weld& weld, Mesh& storage, std::vector<std::uint32_t>* fileFaces = nullptr);

}  // namespace posemls
