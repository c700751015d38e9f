#pragma once
// Private to core: reading a checked OBJ, PLY, OFF or STL file through OpenMesh's readers.

#include <filesystem>
#include <string>

#include "mesh/mesh_format_checks.h"
#include "posemls/mesh/mesh.h"

namespace posemls::detail {

/// Reads `path` with OpenMesh's reader for its extension, through an importer that appends
/// to plain arrays in file order (no half-edge structure, so no vertex is ever duplicated
/// or dropped; polygons are fan-triangulated). `expected` is what the format check found;
/// the vertex and face counts OpenMesh returns must match it where it knows them.
/// Serialised across threads; OpenMesh's own messages are silenced during the read.
/// Throws MeshIoError naming the file on a failed read or a count that does not match.
/// An OBJ is read from `bytes` (what the input gate read, not the path again), with its
/// `mtllib` lines blanked: OpenMesh would open the material files they name (a FIFO there
/// hung the loader), and PoseMLS uses no materials.
Mesh readWithOpenMesh(const std::filesystem::path& path, const Expected& expected, const std::string& bytes);

}  // namespace posemls::detail
