// loadMesh, saveMesh and supportedMeshExtensions: dispatch by extension, and the checks
// every format shares. The work is elsewhere, one job per file:
//   mesh_format_checks.h  obj_check.cpp, ply_header.cpp, ply_check.cpp, off_check.cpp,
//                         stl_check.cpp: each file is checked against the grammar exactly
//                         as OpenMesh reads it first, because OpenMesh's readers are
//                         silent on bad data (mesh_format_checks.h lists how);
//   openmesh_import.cpp   then OpenMesh reads it, into plain arrays in file order;
//   mesh_io_gltf.cpp      glTF and GLB, through tinygltf;
//   mesh_writers.cpp      the OBJ and binary PLY bytes saveMesh writes.

#include "posemls/mesh/mesh_io.h"

#include <algorithm>
#include <cerrno>
#include <cstdint>
#include <cstring>
#include <fstream>
#include <limits>
#include <optional>
#include <string>
#include <system_error>
#include <utility>

#include "mesh/mesh_format_checks.h"
#include "mesh/mesh_io_gltf.h"
#include "mesh/mesh_text.h"
#include "mesh/mesh_writers.h"
#include "mesh/openmesh_import.h"
#include "posemls/base/atomic_file.h"
#include "posemls/base/errors.h"
#include "posemls/base/input_file.h"

namespace posemls {
namespace {

using detail::fail;

std::string extensionOf(const std::filesystem::path& path) { return detail::lowerCase(path.extension().string()); }

std::string extensionList(const std::vector<std::string>& extensions) {
  std::string list;
  for (const auto& e : extensions) list += (list.empty() ? "" : " ") + e;
  return list;
}

/// The first (triangle, vertex index) naming no vertex of `mesh`, if any: loading and
/// saving both refuse such a mesh, each with its own message.
std::optional<std::pair<std::size_t, std::uint32_t>> firstIndexOutOfRange(const Mesh& mesh) {
  for (std::size_t t = 0; t < mesh.triangles.size(); ++t)
    for (const std::uint32_t v : mesh.triangles[t])
      if (v >= mesh.positions.size()) return std::pair{t, v};
  return std::nullopt;
}

}  // namespace

const std::vector<std::string>& supportedMeshExtensions() {
  static const std::vector<std::string> extensions = {".obj", ".ply", ".off", ".stl", ".gltf", ".glb"};
  return extensions;
}

Mesh loadMesh(const std::filesystem::path& path) {
  if (std::error_code error; !std::filesystem::exists(path, error)) fail(path, "file not found");
  // The gate: a regular file (not a FIFO or /dev/zero), opened without blocking.
  const InputFile file = withErrorType<MeshIoError>(
      [&] { return InputFile(path, "mesh '" + path.string() + "'", std::numeric_limits<std::uintmax_t>::max()); });
  const std::string extension = extensionOf(path);
  const auto& supported = supportedMeshExtensions();
  if (std::find(supported.begin(), supported.end(), extension) == supported.end())
    fail(path, "unknown extension '" + path.extension().string() + "' (supported: " + extensionList(supported) + ")");

  // Decided from the first bytes and the size before the file is read whole.
  withErrorType<MeshIoError>([&] { detail::checkFirstBytes(path, extension, file.head(detail::kFirstBytes), file.size()); });
  const std::string bytes = withErrorType<MeshIoError>([&] { return file.readAll(); });
  Mesh mesh;
  if (extension == ".gltf" || extension == ".glb") {
    mesh = detail::loadGltf(path, bytes, extension == ".glb");
  } else {
    detail::Expected expected;
    if (extension == ".obj") expected = detail::checkObj(path, bytes);
    else if (extension == ".ply")
      expected = detail::checkPly(path, bytes);
    else if (extension == ".off")
      expected = detail::checkOff(path, bytes);
    else
      expected = detail::checkStl(path, bytes);
    if (expected.vertices == std::size_t{0}) fail(path, "no vertices (empty mesh)");
    mesh = detail::readWithOpenMesh(path, expected, bytes);
  }

  // Checks every format shares (after node transforms, for glTF).
  if (mesh.positions.empty()) fail(path, "no vertices (empty mesh)");
  if (mesh.positions.size() > std::numeric_limits<std::uint32_t>::max()) fail(path, "too many vertices");
  for (std::size_t v = 0; v < mesh.positions.size(); ++v)
    if (!mesh.positions[v].allFinite()) fail(path, "vertex " + std::to_string(v) + " has a non-finite coordinate");
  if (const auto bad = firstIndexOutOfRange(mesh))
    fail(path, "triangle " + std::to_string(bad->first) + ": vertex index " + std::to_string(bad->second) + " is out of range (" +
                   std::to_string(mesh.positions.size()) + " vertices)");
  return mesh;
}

void saveMesh(const Mesh& mesh, const std::filesystem::path& path, const std::vector<Eigen::Vector3f>* normals) {
  const std::string extension = extensionOf(path);
  if (extension != ".obj" && extension != ".ply")
    fail(path, "cannot save with extension '" + path.extension().string() + "' (supported: .obj .ply)");
  if (normals && normals->size() != mesh.positions.size())
    fail(path, "cannot save: " + std::to_string(normals->size()) + " normals for " + std::to_string(mesh.positions.size()) +
                   " vertices");
  if (mesh.positions.size() > static_cast<std::size_t>(std::numeric_limits<std::int32_t>::max()))
    fail(path, "cannot save: too many vertices");
  if (const auto bad = firstIndexOutOfRange(mesh))
    fail(path, "cannot save: triangle " + std::to_string(bad->first) + " uses vertex " + std::to_string(bad->second) +
                   ", the mesh has " + std::to_string(mesh.positions.size()));
  try {
    writeFileAtomically(path, extension == ".obj" ? detail::objText(mesh, normals) : detail::plyBytes(mesh, normals));
  } catch (const MeshIoError&) {
    throw;
  } catch (const Error& e) {
    // writeFileAtomically throws the base Error; saveMesh promises MeshIoError (mesh_io.h).
    throw MeshIoError(e.what());
  }
}

}  // namespace posemls
