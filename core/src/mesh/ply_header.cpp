// parsePlyHeader: the PLY header grammar, narrowed to what OpenMesh's reader handles.

#include "mesh/ply_header.h"

#include <cmath>
#include <cstdint>
#include <limits>

#include "mesh/mesh_text.h"

namespace posemls::detail {
namespace {

std::optional<PlyType> plyType(std::string_view name) {
  if (name == "char" || name == "int8") return PlyType::Int8;
  if (name == "uchar" || name == "uint8") return PlyType::UInt8;
  if (name == "short" || name == "int16") return PlyType::Int16;
  if (name == "ushort" || name == "uint16") return PlyType::UInt16;
  if (name == "int" || name == "int32") return PlyType::Int32;
  if (name == "uint" || name == "uint32") return PlyType::UInt32;
  if (name == "float" || name == "float32") return PlyType::Float32;
  if (name == "double" || name == "float64") return PlyType::Float64;
  return std::nullopt;
}

}  // namespace

std::size_t plySize(PlyType type) {
  switch (type) {
    case PlyType::Int8:
    case PlyType::UInt8: return 1;
    case PlyType::Int16:
    case PlyType::UInt16: return 2;
    case PlyType::Int32:
    case PlyType::UInt32:
    case PlyType::Float32: return 4;
    case PlyType::Float64: return 8;
  }
  return 0;
}

bool isFloat(PlyType type) { return type == PlyType::Float32 || type == PlyType::Float64; }

PlyHeader parsePlyHeader(const std::filesystem::path& path, std::string_view bytes) {
  PlyHeader header;
  struct HeaderLine {
    std::string_view text;
    std::size_t start = 0;  ///< offset of the line's first byte
    std::size_t end = 0;    ///< offset one past the line's last byte, before "\r\n" or "\n"
  };
  std::vector<HeaderLine> lines;
  std::size_t position = 0;
  bool ended = false;
  while (position < bytes.size() && !ended) {
    const std::size_t newline = bytes.find('\n', position);
    if (newline == std::string_view::npos) break;  // end_header must end with a newline
    HeaderLine line{bytes.substr(position, newline - position), position, newline};
    if (!line.text.empty() && line.text.back() == '\r') {
      line.text.remove_suffix(1);
      --line.end;
    }
    lines.push_back(line);
    position = newline + 1;
    if (trim(line.text) == "end_header") ended = true;
    if (lines.size() > 100000) break;
  }
  if (lines.empty() || trim(lines[0].text) != "ply") fail(path, "not a PLY file (the first line must be 'ply')");
  if (!ended) fail(path, "PLY header has no end_header line (truncated or not a PLY file)");
  header.dataStart = position;
  header.headerLines = lines.size();

  std::vector<std::string_view> tokens;
  bool seenFormat = false;
  for (std::size_t i = 1; i + 1 < lines.size(); ++i) {
    const auto where = [&] { return "header " + lineRef(i + 1); };
    splitTokens(lines[i].text, tokens);
    if (tokens.empty()) continue;
    const std::string_view keyword = tokens[0];
    if (keyword == "comment") continue;
    if (keyword == "obj_info") {
      // OpenMesh reads the rest of this line as header keywords.
      for (std::size_t k = 1; k < tokens.size(); ++k)
        if (tokens[k] == "element" || tokens[k] == "property" || tokens[k] == "comment" || tokens[k] == "end_header")
          fail(path, where() + "obj_info line contains the keyword '" + std::string(tokens[k]) + "'");
      continue;
    }
    if (keyword == "format") {
      // OpenMesh reads the three words after "ply" as the format, wherever they are, and
      // loops forever in the header when the version is not a number its float can hold.
      double version = 0.0;
      if (i != 1) fail(path, where() + "the format line must come right after 'ply'");
      if (tokens.size() != 3 || parseReal(tokens[2], version) != Number::Ok)
        fail(path, where() + "malformed format line (expected 'format ascii 1.0' or a binary format)");
      if (!(std::abs(version) < std::numeric_limits<float>::max()))
        fail(path, where() + "PLY version " + quoted(tokens[2]) + " is out of range (expected 1.0)");
      if (tokens[1] == "ascii") header.format = PlyFormat::Ascii;
      else if (tokens[1] == "binary_little_endian") header.format = PlyFormat::BinaryLittleEndian;
      else if (tokens[1] == "binary_big_endian") header.format = PlyFormat::BinaryBigEndian;
      else fail(path, where() + "unknown PLY format " + quoted(tokens[1]));
      seenFormat = true;
      continue;
    }
    if (keyword == "element") {
      long long count = 0;
      if (tokens.size() != 3 || !parseInteger(tokens[2], count) || count < 0)
        fail(path, where() + "malformed element line (expected 'element NAME COUNT')");
      if (count > std::numeric_limits<std::uint32_t>::max())
        fail(path, where() + "element '" + std::string(tokens[1]) + "' count " + std::string(tokens[2]) +
                       " is too large (at most 4294967295)");
      PlyElement element{std::string(tokens[1]), static_cast<std::size_t>(count), {}};
      const int index = static_cast<int>(header.elements.size());
      if (element.name == "vertex") {
        if (header.vertexElement >= 0) fail(path, where() + "a second vertex element");
        header.vertexElement = index;
      } else if (element.name == "face") {
        if (header.faceElement >= 0) fail(path, where() + "a second face element");
        if (header.vertexElement < 0) fail(path, where() + "the face element comes before the vertex element");
        header.faceElement = index;
      }
      header.elements.push_back(std::move(element));
      continue;
    }
    if (keyword == "property") {
      if (header.elements.empty()) fail(path, where() + "property before any element");
      PlyElement& element = header.elements.back();
      PlyProperty property;
      if (tokens.size() == 5 && tokens[1] == "list") {
        const auto countType = plyType(tokens[2]);
        const auto valueType = plyType(tokens[3]);
        if (!countType || !valueType) fail(path, where() + "unknown list type in " + quoted(trim(lines[i].text)));
        property.isList = true;
        property.countType = *countType;
        property.type = *valueType;
        property.name = std::string(tokens[4]);
        property.typeName = std::string(tokens[3]);
        // OpenMesh reads these four list count types only.
        if (!(tokens[2] == "uchar" || tokens[2] == "uint8" || tokens[2] == "uint16" || tokens[2] == "int"))
          fail(path, where() + "list count type " + quoted(tokens[2]) + " is not supported (use uchar, uint8, uint16 or int)");
      } else if (tokens.size() == 3) {
        const auto type = plyType(tokens[1]);
        if (!type) fail(path, where() + "unknown property type " + quoted(tokens[1]));
        property.type = *type;
        property.name = std::string(tokens[2]);
        property.typeName = std::string(tokens[1]);
      } else {
        fail(path, where() + "malformed property line (expected 'property TYPE NAME' or 'property list COUNT TYPE NAME')");
      }
      element.properties.push_back(std::move(property));
      continue;
    }
    fail(path, where() + "unknown header keyword " + quoted(keyword));
  }
  if (!seenFormat) fail(path, "PLY header has no format line after 'ply'");
  if (header.vertexElement < 0) fail(path, "PLY header has no vertex element");

  // What OpenMesh reads correctly, element by element (its reader stops after the faces).
  for (std::size_t e = 0; e <= header.lastRead(); ++e) {
    const PlyElement& element = header.elements[e];
    const bool isVertex = static_cast<int>(e) == header.vertexElement;
    const bool isFace = static_cast<int>(e) == header.faceElement;
    for (std::size_t p = 0; p < element.properties.size(); ++p) {
      const PlyProperty& property = element.properties[p];
      const std::string what = element.name + " property '" + property.name + "'";
      // OpenMesh reads colours as integers or float, never double (vertex and face alike).
      const auto colourType = [&] {
        if (property.type == PlyType::Float64) fail(path, what + " has type 'double'; colours must be integers or float");
      };
      if (isVertex) {
        if (property.isList) fail(path, what + ": list properties on vertices are not supported");
        const std::string& n = property.name;
        if (n == "x" || n == "y" || n == "z") {
          int& slot = header.xyz[static_cast<std::size_t>(n[0] - 'x')];
          if (slot >= 0) fail(path, what + " appears twice");
          slot = static_cast<int>(p);
          if (!isFloat(property.type)) fail(path, what + " has type '" + property.typeName + "'; coordinates must be float or double");
        } else if (n == "nx" || n == "ny" || n == "nz" || n == "u" || n == "v" || n == "s" || n == "t") {
          if (!isFloat(property.type)) fail(path, what + " has type '" + property.typeName + "'; it must be float or double");
        } else if (n == "red" || n == "green" || n == "blue" || n == "alpha" || n == "diffuse_red" ||
                   n == "diffuse_green" || n == "diffuse_blue") {
          colourType();
        }
      } else if (isFace) {
        if (p == 0) {
          if (!property.isList || (property.name != "vertex_indices" && property.name != "vertex_index"))
            fail(path, "the face element's first property must be the list 'vertex_indices'");
          if (isFloat(property.type)) fail(path, "face vertex indices have type '" + property.typeName + "'; they must be integers");
        } else if (property.isList) {
          if (property.name != "texcoord") fail(path, what + ": only the face lists vertex_indices and texcoord are supported");
        } else if (property.name == "texnumber") {
          if (isFloat(property.type)) fail(path, what + " must be an integer");
        } else if (property.name == "red" || property.name == "green" || property.name == "blue" || property.name == "alpha") {
          colourType();
        }
      } else if (property.isList) {
        fail(path, what + ": list properties are only supported on faces");
      }
    }
  }
  if (header.xyz[0] < 0 || header.xyz[1] < 0 || header.xyz[2] < 0)
    fail(path, "the vertex element needs the properties x, y and z");

  if (header.format != PlyFormat::Ascii) {
    // OpenMesh finds the binary data 12 (or, after "\r\n", 14) bytes past the end of the
    // last token before end_header, or past the start of the end_header line when that
    // token was a comment (which it reads with getline). Anything else, such as trailing
    // spaces or a comment as the last header line, makes it read shifted data.
    std::size_t last = lines.size() - 2;
    while (last > 0 && trim(lines[last].text).empty()) --last;
    std::size_t streamPosition = 0;
    splitTokens(lines[last].text, tokens);
    if (!tokens.empty() && tokens[0] == "comment") {
      streamPosition = (last + 1 < lines.size()) ? lines[last + 1].start : lines[last].end;
    } else {
      std::size_t end = lines[last].end;
      while (end > lines[last].start && isSpace(bytes[end - 1])) --end;
      streamPosition = end;
    }
    const bool crlf = streamPosition + 1 < bytes.size() && bytes[streamPosition] == '\r' && bytes[streamPosition + 1] == '\n';
    if (streamPosition + (crlf ? 14 : 12) != header.dataStart)
      fail(path, "binary PLY header layout that OpenMesh's reader misreads (a comment, blank line or trailing spaces "
                 "just before end_header); move or remove it");
  }
  return header;
}

}  // namespace posemls::detail
