// checkObj: OBJ as OpenMesh's reader reads it (mesh_format_checks.h says why).

#include <algorithm>
#include <limits>
#include <string>
#include <vector>

#include "mesh/mesh_format_checks.h"
#include "mesh/mesh_text.h"

namespace posemls::detail {

Expected checkObj(const std::filesystem::path& path, std::string_view text) {
  Expected expected;
  std::size_t vertices = 0;
  long long maxIndex = 0;
  std::size_t maxIndexLine = 0;
  std::vector<std::string_view> tokens;
  std::vector<long long> face;
  LineReader lines(text);
  while (auto line = lines.next()) {
    const std::string_view content = trim(*line);
    if (content.empty() || content[0] == '#') continue;
    splitTokens(content, tokens);
    const std::string_view keyword = tokens[0];
    const auto where = [&] {
      if (lines.lastLineCut()) fail(path, "truncated: the file ends inside line " + std::to_string(lines.number()));
      return lineRef(lines.number());
    };
    if (keyword == "v") {
      if (tokens.size() < 4) fail(path, where() + "vertex needs three coordinates, found " + std::to_string(tokens.size() - 1));
      for (int k = 1; k <= 3; ++k) parseCoordinate(path, where, tokens[k]);
      ++vertices;
    } else if (keyword == "vt") {
      // OpenMesh's reader gives up on the whole file at a texture coordinate it cannot read.
      double value = 0.0;
      if (tokens.size() < 3 || parseReal(tokens[1], value) != Number::Ok || parseReal(tokens[2], value) != Number::Ok)
        fail(path, where() + "texture coordinate needs two numbers");
    } else if (keyword == "f") {
      if (tokens.size() < 4)
        fail(path, where() + "face needs at least three vertices, found " + std::to_string(tokens.size() - 1));
      face.clear();
      for (std::size_t k = 1; k < tokens.size(); ++k) {
        const std::string_view vertex = tokens[k].substr(0, tokens[k].find('/'));
        long long index = 0;
        if (!parseInteger(vertex, index)) fail(path, where() + "malformed face vertex " + quoted(tokens[k]));
        if (index == 0) fail(path, where() + "vertex index 0 is invalid (OBJ indices start at 1)");
        if (index < 0) {
          const long long resolved = static_cast<long long>(vertices) + index + 1;
          if (resolved < 1)
            fail(path, where() + "relative vertex index " + std::to_string(index) + " points before the first vertex (" +
                           std::to_string(vertices) + " vertices so far)");
          index = resolved;
        }
        if (index > std::numeric_limits<int>::max())
          fail(path, where() + "vertex index " + std::string(vertex) + " is out of range");
        if (index > maxIndex) {
          maxIndex = index;
          maxIndexLine = lines.number();
        }
        face.push_back(index);
      }
      // OpenMesh drops repeated indices from a face, and the face if fewer than 3 remain.
      std::sort(face.begin(), face.end());
      const auto distinct = std::unique(face.begin(), face.end()) - face.begin();
      if (distinct >= 3) ++expected.polygons;
    }
  }
  if (maxIndex > static_cast<long long>(vertices))
    fail(path, lineRef(maxIndexLine) + "vertex index " + std::to_string(maxIndex) + " is out of range (the file has " +
                   std::to_string(vertices) + " vertices)");
  expected.vertices = vertices;
  return expected;
}

}  // namespace posemls::detail
