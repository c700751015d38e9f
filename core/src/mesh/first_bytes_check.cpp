// checkFirstBytes: refuse a file that cannot be the format its extension names from its
// first bytes and its size, before it is read whole (a 2 GB file of zeros named .obj
// used to be read into memory, all of it, before the checks said no).

#include <cstdint>
#include <cstring>
#include <string>

#include "mesh/mesh_format_checks.h"
#include "mesh/mesh_text.h"
#include "posemls/base/input_file.h"

namespace posemls::detail {
namespace {

/// Text formats never hold a NUL byte; binary data (zeros, a renamed archive) does at once.
void checkText(const std::filesystem::path& path, std::string_view head, const char* format) {
  if (const std::size_t nul = head.find('\0'); nul != std::string_view::npos)
    fail(path, std::string("binary data in a text ") + format + " file (a NUL byte at offset " + std::to_string(nul) + ")");
}

}  // namespace

void checkFirstBytes(const std::filesystem::path& path, const std::string& extension, std::string_view head,
                     std::uintmax_t size) {
  if (extension == ".obj") {
    checkText(path, head, "OBJ");
  } else if (extension == ".off") {
    checkText(path, head, "OFF");
  } else if (extension == ".ply") {
    const std::size_t start = head.find_first_not_of(" \t");
    if (start == std::string_view::npos || head.compare(start, 3, "ply") != 0)
      fail(path, "not a PLY file (the first line must be 'ply')");
  } else if (extension == ".stl") {
    // Binary exactly when the size matches the declared triangle count (as OpenMesh decides).
    std::uint32_t triangles = 0;
    if (head.size() >= 84) std::memcpy(&triangles, head.data() + 80, 4);
    const bool binary = head.size() >= 84 && size == 84 + std::uintmax_t{50} * triangles;
    if (!binary) checkStlIsAscii(path, head, size);
  } else if (extension == ".glb") {
    if (head.compare(0, 4, "glTF") != 0) fail(path, "not a GLB file (it does not start with 'glTF')");
  } else if (extension == ".gltf") {
    if (const auto byte = nonJsonFirstByte(head))
      fail(path, "not a glTF file (it starts with byte " + byteText(*byte) + ", not JSON)");
  }
}

}  // namespace posemls::detail
