#pragma once
// Reading and writing meshes. OBJ, PLY (ascii and binary), OFF and STL go through
// OpenMesh; glTF and GLB through tinygltf. Vertex order and count are kept.

#include <filesystem>
#include <vector>

#include "posemls/mesh.h"

namespace posemls {

/// Loads a mesh, choosing the reader by the file's extension (case-insensitive):
/// .obj .ply .off .stl .gltf .glb. Polygons are triangulated (fan), vertices no face
/// uses are kept, file order is kept. For glTF, every triangle primitive of every mesh
/// reachable from the scene's nodes is merged into one mesh with node transforms applied.
/// Throws MeshIoError naming the file and the problem: missing file, unknown extension,
/// malformed or truncated data, an index out of range, a NaN or Inf coordinate, no vertices.
Mesh loadMesh(const std::filesystem::path& path);

/// Writes `mesh` as .obj or .ply (binary little-endian) by extension, vertex order kept;
/// `normals`, if given (#V, as positions), are written too. The write is atomic: a
/// temporary file beside `path` is renamed over it only once complete.
/// Throws MeshIoError naming the file on an unknown extension or a failed write.
void saveMesh(const Mesh& mesh, const std::filesystem::path& path,
              const std::vector<Eigen::Vector3f>* normals = nullptr);

/// The extensions loadMesh accepts, lower case with the dot (".obj", ...).
const std::vector<std::string>& supportedMeshExtensions();

}  // namespace posemls
