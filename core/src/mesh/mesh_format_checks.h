#pragma once
// Private to core: the checks every OBJ, PLY, OFF and STL file passes before OpenMesh
// reads it. OpenMesh's readers are lenient in ways that silently corrupt a mesh: the OBJ
// reader skips a vertex line it cannot parse ("v 1 nan 0", "v 1 2"), which shifts every
// later index; the ascii PLY and OFF readers keep reading after a failed number and then
// use uninitialised counts and indices; the binary PLY reader is off by one byte when a
// comment is the last header line; the PLY header parser never ends without an
// end_header; the STL reader puts NaN into a std::map. None of this reports an error. So
// each check follows the grammar exactly as OpenMesh reads it, throws MeshIoError naming
// the file, the line or element and what was expected, and returns what OpenMesh's result
// must then contain (readWithOpenMesh compares).

#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <optional>
#include <string>
#include <string_view>

namespace posemls::detail {

/// STL that is not binary (its size is not 84 + 50 x the declared count) must be ascii:
/// "solid" first and no NUL byte after the 80-byte header; `head` is the first bytes (at
/// least 84 when the file has them), `size` the file's. Throws MeshIoError otherwise.
void checkStlIsAscii(const std::filesystem::path& path, std::string_view head, std::uintmax_t size);

/// Bytes checkFirstBytes looks at.
inline constexpr std::size_t kFirstBytes = 4096;

/// Refuses, from the first bytes (`head`) and the size alone, a file that cannot be the
/// format `extension` names: a NUL byte in a text format, no 'ply' line, no GLB magic,
/// a .gltf that does not start like JSON. Runs before the file is read whole.
void checkFirstBytes(const std::filesystem::path& path, const std::string& extension, std::string_view head, std::uintmax_t size);

/// What a checked file must give: OpenMesh's result is compared with it.
struct Expected {
  std::optional<std::size_t> vertices;  ///< nullopt where OpenMesh merges vertices (STL)
  std::size_t polygons = 0;             ///< faces OpenMesh will pass to the importer
};

/// OBJ: "v x y z", "f i j k ..." (1-based, negative = relative, "i/t/n" forms), "vt u v".
/// `text` is the whole file. Faces left with fewer than 3 distinct indices are not counted.
Expected checkObj(const std::filesystem::path& path, std::string_view text);

/// PLY, ascii or binary: the header, then one line or record per element instance, up to
/// and including the face element (OpenMesh's reader stops there).
Expected checkPly(const std::filesystem::path& path, std::string_view bytes);

/// OFF (ascii): "[ST][C][N]OFF", then "nV nF nE", nV vertex lines, nF face lines.
Expected checkOff(const std::filesystem::path& path, std::string_view text);

/// STL: binary when the size is exactly 84 + 50 * (triangle count), as OpenMesh decides;
/// otherwise ascii. The vertex count is left unknown: OpenMesh merges equal corners.
Expected checkStl(const std::filesystem::path& path, std::string_view bytes);

}  // namespace posemls::detail
