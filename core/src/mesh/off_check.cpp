// checkOff: ascii OFF as OpenMesh's reader reads it (mesh_format_checks.h says why).

#include <cmath>
#include <cstdint>
#include <limits>
#include <string>
#include <vector>

#include "mesh/mesh_format_checks.h"
#include "mesh/mesh_text.h"

namespace posemls::detail {

Expected checkOff(const std::filesystem::path& path, std::string_view text) {
  LineReader lines(text);
  std::vector<std::string_view> tokens;
  const auto first = lines.nextNonBlank();
  if (!first) fail(path, "empty file");
  if (lines.number() != 1) fail(path, "line 1: the file must start with 'OFF'");
  splitTokens(*first, tokens);
  std::string_view magic = tokens[0];
  bool normals = false;
  bool colours = false;
  if (magic.substr(0, 2) == "ST") magic.remove_prefix(2);
  if (!magic.empty() && magic[0] == 'C') {
    colours = true;
    magic.remove_prefix(1);
  }
  if (!magic.empty() && magic[0] == 'N') {
    normals = true;
    magic.remove_prefix(1);
  }
  if (magic == "4OFF" || magic == "nOFF" || magic == "4nOFF") fail(path, "line 1: 4D and nD OFF files are not supported");
  if (magic != "OFF") fail(path, "line 1: not an OFF file (the first line must be 'OFF')");
  if (tokens.size() > 1) {
    if (tokens[1] == "BINARY") fail(path, "line 1: binary OFF files are not supported");
    fail(path, "line 1: the vertex, face and edge counts must be on the line after 'OFF'");
  }

  auto nextLine = [&]() -> std::optional<std::string_view> {
    const auto line = lines.nextNonBlank();
    if (line && trim(*line)[0] == '#')
      fail(path, lineRef(lines.number()) + "comments are not supported in OFF files (OpenMesh's reader misreads them)");
    return line;
  };
  const auto countsLine = nextLine();
  if (!countsLine) fail(path, "truncated: no vertex, face and edge counts after 'OFF'");
  splitTokens(*countsLine, tokens);
  long long counts[3] = {0, 0, 0};
  if (tokens.size() != 3 || !parseInteger(tokens[0], counts[0]) || !parseInteger(tokens[1], counts[1]) ||
      !parseInteger(tokens[2], counts[2]) || counts[0] < 0 || counts[1] < 0 || counts[2] < 0)
    fail(path, lineRef(lines.number()) + "expected three counts: vertices, faces, edges");
  static const char* const kCountNames[3] = {"vertex", "face", "edge"};
  for (int k = 0; k < 3; ++k)
    if (counts[k] > std::numeric_limits<std::int32_t>::max())
      fail(path, lineRef(lines.number()) + kCountNames[k] + " count " + std::string(tokens[static_cast<std::size_t>(k)]) +
                     " is too large (at most 2147483647)");
  const auto vertexCount = static_cast<std::size_t>(counts[0]);
  const auto faceCount = static_cast<std::size_t>(counts[1]);

  // Vertex and face lines are framed alike: the `index`th of `count` `kind` lines must be
  // there (read into `tokens`), and a message about it names its line, or says the file is
  // cut when that line is the last and has no newline.
  const auto readElement = [&](const std::string& kind, std::size_t count, std::size_t index) {
    const auto line = nextLine();
    if (!line) fail(path, "truncated: the header declares " + plural(count, kind) + ", the file has " + std::to_string(index));
    splitTokens(*line, tokens);
    return [&path, &lines, kind, index] {
      if (lines.lastLineCut()) fail(path, "truncated: the file ends inside " + kind + " " + std::to_string(index));
      return lineRef(lines.number()) + kind + " " + std::to_string(index) + ": ";
    };
  };

  const std::size_t perVertex = normals ? 6 : 3;
  for (std::size_t v = 0; v < vertexCount; ++v) {
    const auto where = readElement("vertex", vertexCount, v);
    if (tokens.size() < perVertex)
      fail(path, where() + "expected " + std::to_string(perVertex) + " numbers, found " + std::to_string(tokens.size()));
    for (std::size_t k = 0; k < 3; ++k) parseCoordinate(path, where, tokens[k]);
    for (std::size_t k = 3; k < perVertex; ++k) {
      double value = 0.0;
      if (parseReal(tokens[k], value) != Number::Ok || !std::isfinite(static_cast<float>(value)))
        fail(path, where() + "malformed normal " + quoted(tokens[k]));
    }
  }
  for (std::size_t f = 0; f < faceCount; ++f) {
    const auto where = readElement("face", faceCount, f);
    long long size = 0;
    if (!parseInteger(tokens[0], size) || size < 0) fail(path, where() + "malformed vertex count " + quoted(tokens[0]));
    if (size < 3) fail(path, where() + "face has " + std::to_string(size) + " vertices; at least 3 are needed");
    if (tokens.size() < static_cast<std::size_t>(size) + 1)
      fail(path, where() + "declares " + std::to_string(size) + " vertices but lists " + std::to_string(tokens.size() - 1));
    if (!colours && tokens.size() > static_cast<std::size_t>(size) + 1)
      fail(path, where() + "values after its " + std::to_string(size) + " vertex indices (face colours need a COFF header)");
    for (long long k = 1; k <= size; ++k) {
      long long index = 0;
      if (!parseInteger(tokens[static_cast<std::size_t>(k)], index))
        fail(path, where() + "malformed vertex index " + quoted(tokens[static_cast<std::size_t>(k)]));
      if (index < 0 || index >= static_cast<long long>(vertexCount))
        fail(path, where() + "vertex index " + std::to_string(index) + " is out of range (the file has " +
                       std::to_string(vertexCount) + " vertices)");
    }
  }
  if (nextLine()) fail(path, lineRef(lines.number()) + "data after the last face (does the header's face count match?)");
  Expected expected;
  expected.vertices = vertexCount;
  expected.polygons = faceCount;
  return expected;
}

}  // namespace posemls::detail
