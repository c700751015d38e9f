#pragma once
// Private to core: the glTF / GLB reader behind loadMesh.

#include <filesystem>
#include <string>

#include "posemls/mesh/mesh.h"

namespace posemls::detail {

/// Reads a .gltf (`binary` false) or .glb (`binary` true) file with tinygltf: every
/// triangle primitive (TRIANGLES, TRIANGLE_STRIP, TRIANGLE_FAN; indexed or not) of every
/// mesh reachable from the default scene's nodes (the first scene if none is marked
/// default; every root node if the file has no scene), with each node's world transform
/// (matrix or TRS, composed down the hierarchy) applied to the positions, merged into one
/// mesh. Vertices follow the depth-first node order, then primitive order, then accessor
/// order; every vertex of a POSITION accessor is kept even if no index uses it. Points
/// and lines are skipped. Skins and morph targets are ignored (the rest pose is read).
/// Throws MeshIoError naming the file: tinygltf's parse errors, an accessor that is not
/// float VEC3 (positions) or an unsigned integer SCALAR (indices), an accessor reaching
/// past its buffer, an index out of range, nodes that do not form a tree (walkScene), a
/// GLB of another version than 2, a bad byteStride, no triangle primitive, no vertex.
/// Does not check coordinates for NaN or Inf: loadMesh does that for every format.
Mesh loadGltf(const std::filesystem::path& path, const std::string& bytes, bool binary);

}  // namespace posemls::detail
