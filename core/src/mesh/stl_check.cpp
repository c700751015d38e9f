// checkStl: binary or ascii STL as OpenMesh's reader reads it (mesh_format_checks.h says
// why: its reader would put a NaN corner into the std::map that merges vertices).

#include <bit>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <string>
#include <vector>

#include "mesh/mesh_format_checks.h"
#include "mesh/mesh_text.h"

namespace posemls::detail {
namespace {

/// Reads a little-endian uint32 (binary STL's byte order).
std::uint32_t readUInt32LE(const char* data) {
  std::uint32_t value = 0;
  std::memcpy(&value, data, 4);
  if constexpr (std::endian::native == std::endian::big) value = __builtin_bswap32(value);
  return value;
}

}  // namespace

void checkStlIsAscii(const std::filesystem::path& path, std::string_view head, std::uintmax_t size) {
  const std::string_view start = trim(head.substr(0, 512));
  // Ascii STL never holds a NUL byte; binary STL almost always does (in its counts and
  // attribute bytes), even when its 80-byte header starts with "solid", as many do.
  const bool looksBinary = head.size() >= 84 && head.find('\0', 80) != std::string_view::npos;
  if (lowerCase(std::string(start.substr(0, 5))) != "solid" || looksBinary) {
    if (size < 84) fail(path, "truncated: too short for a binary STL (" + std::to_string(size) + " bytes)");
    const std::uint32_t triangles = readUInt32LE(head.data() + 80);
    fail(path, "truncated or malformed binary STL: the header declares " + std::to_string(triangles) + " triangles (" +
                   std::to_string(84 + 50 * static_cast<std::uint64_t>(triangles)) + " bytes), the file has " +
                   std::to_string(size) + " bytes");
  }
}

Expected checkStl(const std::filesystem::path& path, std::string_view bytes) {
  Expected expected;  // vertices unknown: OpenMesh merges corners with equal coordinates
  if (bytes.size() >= 84) {
    const std::uint32_t triangles = readUInt32LE(bytes.data() + 80);
    if (84 + 50 * static_cast<std::uint64_t>(triangles) == bytes.size()) {
      for (std::size_t t = 0; t < triangles; ++t) {
        for (std::size_t k = 0; k < 9; ++k) {
          const float value = std::bit_cast<float>(readUInt32LE(bytes.data() + 84 + 50 * t + 12 + 4 * k));
          if (!std::isfinite(value)) fail(path, "triangle " + std::to_string(t) + " has a non-finite vertex coordinate");
        }
      }
      expected.polygons = triangles;
      return expected;
    }
  }
  checkStlIsAscii(path, bytes.substr(0, 4096), bytes.size());
  // Ascii: OpenMesh reads the three lines after any line containing "outer" as vertices.
  LineReader lines(bytes);
  std::vector<std::string_view> tokens;
  std::string lastLine;
  while (auto line = lines.next()) {
    const std::string_view content = trim(*line);
    if (content.empty()) continue;
    lastLine = lowerCase(std::string(content.substr(0, 8)));
    if (content.find("outer") == std::string_view::npos && content.find("OUTER") == std::string_view::npos) continue;
    const std::string facet = "facet " + std::to_string(expected.polygons);
    const auto truncated = [&] { fail(path, "truncated: the file ends inside " + facet); };
    for (int k = 0; k < 3; ++k) {
      const auto vertexLine = lines.next();
      if (!vertexLine) truncated();
      const auto where = [&] {
        if (lines.lastLineCut()) truncated();
        return lineRef(lines.number()) + facet + ": ";
      };
      splitTokens(*vertexLine, tokens);
      if (tokens.empty() || lowerCase(std::string(tokens[0])) != "vertex" || tokens.size() != 4)
        fail(path, where() + "expected 'vertex X Y Z'");
      for (int c = 1; c <= 3; ++c) parseCoordinate(path, where, tokens[static_cast<std::size_t>(c)]);
    }
    const auto end = lines.next();
    if (!end) truncated();
    const std::string endText = lowerCase(std::string(trim(*end)));
    if (endText.rfind("endloop", 0) != 0) {
      if (lines.lastLineCut()) truncated();
      if (endText.rfind("vertex", 0) == 0) fail(path, lineRef(lines.number()) + facet + ": more than three vertices");
      fail(path, lineRef(lines.number()) + facet + ": expected 'endloop'");
    }
    ++expected.polygons;
  }
  if (lastLine.rfind("endsolid", 0) != 0) fail(path, "truncated: the ascii STL does not end with 'endsolid'");
  return expected;
}

}  // namespace posemls::detail
