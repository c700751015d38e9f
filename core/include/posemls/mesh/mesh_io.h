#pragma once
// Reading and writing meshes. OBJ, PLY (ascii and binary), OFF and STL go through
// OpenMesh; glTF and GLB through tinygltf. Vertex order and count are kept.

#include <filesystem>
#include <vector>

#include "posemls/mesh/mesh.h"

namespace posemls {

/// Loads a mesh, choosing the reader by the file's extension (case-insensitive):
/// .obj .ply .off .stl .gltf .glb. Polygons are triangulated (fan), vertices no face
/// uses are kept, file order is kept. For glTF, every triangle primitive of every mesh
/// reachable from the scene's nodes is merged into one mesh with node transforms applied.
/// Throws MeshIoError naming the file and the problem: missing file, unknown extension,
/// malformed or truncated data, an index out of range, a NaN or Inf coordinate, no vertices.
///
/// Every file is checked against the grammar OpenMesh's readers follow before they read
/// it (they skip or misread bad data silently), so some valid but unusual files are
/// refused with a message saying what is not supported: OFF with comments, counts on the
/// 'OFF' line, binary OFF or 4D/nD OFF; PLY list count types other than uchar, uint8,
/// uint16 and int, list properties other than face vertex_indices and texcoord, integer
/// coordinates; binary PLY with a comment or trailing spaces right before end_header.
/// Format notes: OBJ faces lose repeated indices and are dropped if fewer than three
/// remain (OpenMesh's reader does this); OBJ negative indices are relative. STL has no
/// vertex list: corners with identical coordinates are merged into one vertex, numbered
/// by first appearance, and triangles that collapse by the merge are dropped; a file is
/// binary STL exactly when its size is 84 + 50 * (triangle count), as for OpenMesh.
/// glTF: TRIANGLES, TRIANGLE_STRIP and TRIANGLE_FAN primitives, indexed or not (points
/// and lines are skipped; an error only if nothing triangular remains); the default
/// scene (else the first; else every root node); vertices in depth-first node order,
/// then primitive order, then accessor order; skins and morph targets are ignored.
/// OpenMesh's own messages on stderr are silenced during the read. Thread-safe (reads
/// through OpenMesh are serialised).
Mesh loadMesh(const std::filesystem::path& path);

/// Writes `mesh` as .obj or .ply (binary little-endian) by extension, vertex order kept
/// (OBJ coordinates with max_digits10 = 9 significant digits, so loadMesh reads back
/// the same floats bit for bit; PLY as float32 x y z [nx ny nz], faces as uchar + int32);
/// `normals`, if given (#V, as positions), are written too. The write is atomic: a
/// temporary file beside `path` is renamed over it only once complete.
/// Throws MeshIoError naming the file on an unknown extension or a failed write.
void saveMesh(const Mesh& mesh, const std::filesystem::path& path, const std::vector<Eigen::Vector3f>* normals = nullptr);

/// The extensions loadMesh accepts, lower case with the dot (".obj", ...).
const std::vector<std::string>& supportedMeshExtensions();

}  // namespace posemls
