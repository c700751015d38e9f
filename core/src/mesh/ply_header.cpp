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

namespace {

/// One line of the header, without its line ending.
struct HeaderLine {
  std::string_view text;
  std::size_t start = 0;  ///< offset of the line's first byte
  std::size_t end = 0;    ///< offset one past the line's last byte, before "\r\n" or "\n"
};

/// The line scan: every line up to and including end_header (which must end with a
/// newline); `dataStart` gets the offset just past it.
std::vector<HeaderLine> scanHeaderLines(const std::filesystem::path& path, std::string_view bytes, std::size_t& dataStart) {
  std::vector<HeaderLine> lines;
  std::size_t position = 0;
  bool ended = false;
  while (position < bytes.size() && !ended) {
    const std::size_t newline = bytes.find('\n', position);
    if (newline == std::string_view::npos) break;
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
  dataStart = position;
  return lines;
}

/// Reads the keyword lines into a PlyHeader: one handler per keyword, each failing with
/// the file and the header line.
class HeaderReader {
 public:
  HeaderReader(const std::filesystem::path& path, PlyHeader& header) : path_(path), header_(header) {}

  void read(const std::vector<HeaderLine>& lines) {
    for (std::size_t i = 1; i + 1 < lines.size(); ++i) {
      line_ = i;
      splitTokens(lines[i].text, tokens_);
      if (tokens_.empty()) continue;
      const std::string_view keyword = tokens_[0];
      if (keyword == "comment") continue;
      if (keyword == "obj_info") readObjInfo();
      else if (keyword == "format")
        readFormat();
      else if (keyword == "element")
        readElement();
      else if (keyword == "property")
        readProperty(trim(lines[i].text));
      else
        failHere("unknown header keyword " + quoted(keyword));
    }
    if (!seenFormat_) fail(path_, "PLY header has no format line after 'ply'");
    if (header_.vertexElement < 0) fail(path_, "PLY header has no vertex element");
  }

 private:
  [[noreturn]] void failHere(const std::string& message) const { fail(path_, "header " + lineRef(line_ + 1) + message); }

  void readObjInfo() const {
    // OpenMesh reads the rest of this line as header keywords.
    for (std::size_t k = 1; k < tokens_.size(); ++k)
      if (tokens_[k] == "element" || tokens_[k] == "property" || tokens_[k] == "comment" || tokens_[k] == "end_header")
        failHere("obj_info line contains the keyword '" + std::string(tokens_[k]) + "'");
  }

  void readFormat() {
    // OpenMesh reads the three words after "ply" as the format, wherever they are, and
    // loops forever in the header when the version is not a number its float can hold.
    double version = 0.0;
    if (line_ != 1) failHere("the format line must come right after 'ply'");
    if (tokens_.size() != 3 || parseReal(tokens_[2], version) != Number::Ok)
      failHere("malformed format line (expected 'format ascii 1.0' or a binary format)");
    if (!(std::abs(version) < std::numeric_limits<float>::max()))
      failHere("PLY version " + quoted(tokens_[2]) + " is out of range (expected 1.0)");
    if (tokens_[1] == "ascii") header_.format = PlyFormat::Ascii;
    else if (tokens_[1] == "binary_little_endian")
      header_.format = PlyFormat::BinaryLittleEndian;
    else if (tokens_[1] == "binary_big_endian")
      header_.format = PlyFormat::BinaryBigEndian;
    else
      failHere("unknown PLY format " + quoted(tokens_[1]));
    seenFormat_ = true;
  }

  void readElement() {
    long long count = 0;
    if (tokens_.size() != 3 || !parseInteger(tokens_[2], count) || count < 0)
      failHere("malformed element line (expected 'element NAME COUNT')");
    if (count > std::numeric_limits<std::uint32_t>::max())
      failHere("element '" + std::string(tokens_[1]) + "' count " + std::string(tokens_[2]) +
               " is too large (at most 4294967295)");
    PlyElement element{std::string(tokens_[1]), static_cast<std::size_t>(count), {}};
    const int index = static_cast<int>(header_.elements.size());
    if (element.name == "vertex") {
      if (header_.vertexElement >= 0) failHere("a second vertex element");
      header_.vertexElement = index;
    } else if (element.name == "face") {
      if (header_.faceElement >= 0) failHere("a second face element");
      if (header_.vertexElement < 0) failHere("the face element comes before the vertex element");
      header_.faceElement = index;
    }
    header_.elements.push_back(std::move(element));
  }

  void readProperty(std::string_view text) {
    if (header_.elements.empty()) failHere("property before any element");
    PlyProperty property;
    if (tokens_.size() == 5 && tokens_[1] == "list") {
      const auto countType = plyType(tokens_[2]);
      const auto valueType = plyType(tokens_[3]);
      if (!countType || !valueType) failHere("unknown list type in " + quoted(text));
      property.isList = true;
      property.countType = *countType;
      property.type = *valueType;
      property.name = std::string(tokens_[4]);
      property.typeName = std::string(tokens_[3]);
      // OpenMesh reads these four list count types only.
      if (!(tokens_[2] == "uchar" || tokens_[2] == "uint8" || tokens_[2] == "uint16" || tokens_[2] == "int"))
        failHere("list count type " + quoted(tokens_[2]) + " is not supported (use uchar, uint8, uint16 or int)");
    } else if (tokens_.size() == 3) {
      const auto type = plyType(tokens_[1]);
      if (!type) failHere("unknown property type " + quoted(tokens_[1]));
      property.type = *type;
      property.name = std::string(tokens_[2]);
      property.typeName = std::string(tokens_[1]);
    } else {
      failHere("malformed property line (expected 'property TYPE NAME' or 'property list COUNT TYPE NAME')");
    }
    header_.elements.back().properties.push_back(std::move(property));
  }

  const std::filesystem::path& path_;
  PlyHeader& header_;
  std::vector<std::string_view> tokens_;
  std::size_t line_ = 0;
  bool seenFormat_ = false;
};

/// A vertex property OpenMesh reads correctly: x, y, z (recorded in header.xyz) and the
/// normals and texture coordinates as floats, colours as integers or float.
void checkVertexProperty(const std::filesystem::path& path, PlyHeader& header, const PlyProperty& property, std::size_t p,
                         const std::string& what) {
  if (property.isList) fail(path, what + ": list properties on vertices are not supported");
  const std::string& n = property.name;
  if (n == "x" || n == "y" || n == "z") {
    int& slot = header.xyz[static_cast<std::size_t>(n[0] - 'x')];
    if (slot >= 0) fail(path, what + " appears twice");
    slot = static_cast<int>(p);
    if (!isFloat(property.type)) fail(path, what + " has type '" + property.typeName + "'; coordinates must be float or double");
  } else if (n == "nx" || n == "ny" || n == "nz" || n == "u" || n == "v" || n == "s" || n == "t") {
    if (!isFloat(property.type)) fail(path, what + " has type '" + property.typeName + "'; it must be float or double");
  } else if ((n == "red" || n == "green" || n == "blue" || n == "alpha" || n == "diffuse_red" || n == "diffuse_green" ||
              n == "diffuse_blue") &&
             property.type == PlyType::Float64) {
    fail(path, what + " has type 'double'; colours must be integers or float");
  }
}

/// A face property OpenMesh reads correctly: the index list first, texture coordinates,
/// an integer texnumber, colours as integers or float.
void checkFaceProperty(const std::filesystem::path& path, const PlyProperty& property, std::size_t p, const std::string& what) {
  if (p == 0) {
    if (!property.isList || (property.name != "vertex_indices" && property.name != "vertex_index"))
      fail(path, "the face element's first property must be the list 'vertex_indices'");
    if (isFloat(property.type)) fail(path, "face vertex indices have type '" + property.typeName + "'; they must be integers");
  } else if (property.isList) {
    if (property.name != "texcoord") fail(path, what + ": only the face lists vertex_indices and texcoord are supported");
  } else if (property.name == "texnumber") {
    if (isFloat(property.type)) fail(path, what + " must be an integer");
  } else if ((property.name == "red" || property.name == "green" || property.name == "blue" || property.name == "alpha") &&
             property.type == PlyType::Float64) {
    fail(path, what + " has type 'double'; colours must be integers or float");
  }
}

/// What OpenMesh reads correctly, element by element (its reader stops after the faces).
void checkProperties(const std::filesystem::path& path, PlyHeader& header) {
  for (std::size_t e = 0; e <= header.lastRead(); ++e) {
    const PlyElement& element = header.elements[e];
    for (std::size_t p = 0; p < element.properties.size(); ++p) {
      const PlyProperty& property = element.properties[p];
      const std::string what = element.name + " property '" + property.name + "'";
      if (static_cast<int>(e) == header.vertexElement) checkVertexProperty(path, header, property, p, what);
      else if (static_cast<int>(e) == header.faceElement)
        checkFaceProperty(path, property, p, what);
      else if (property.isList)
        fail(path, what + ": list properties are only supported on faces");
    }
  }
  if (header.xyz[0] < 0 || header.xyz[1] < 0 || header.xyz[2] < 0)
    fail(path, "the vertex element needs the properties x, y and z");
}

/// OpenMesh finds binary data 12 (or, after "\r\n", 14) bytes past the end of the last
/// token before end_header, or past the start of the end_header line when that token was
/// a comment (which it reads with getline). Anything else, such as trailing spaces or a
/// comment as the last header line, makes it read shifted data.
void checkBinaryLayout(const std::filesystem::path& path, const std::vector<HeaderLine>& lines, std::string_view bytes,
                       std::size_t dataStart) {
  std::size_t last = lines.size() - 2;
  while (last > 0 && trim(lines[last].text).empty()) --last;
  std::vector<std::string_view> tokens;
  splitTokens(lines[last].text, tokens);
  std::size_t streamPosition = 0;
  if (!tokens.empty() && tokens[0] == "comment") {
    streamPosition = (last + 1 < lines.size()) ? lines[last + 1].start : lines[last].end;
  } else {
    std::size_t end = lines[last].end;
    while (end > lines[last].start && isSpace(bytes[end - 1])) --end;
    streamPosition = end;
  }
  const bool crlf = streamPosition + 1 < bytes.size() && bytes[streamPosition] == '\r' && bytes[streamPosition + 1] == '\n';
  if (streamPosition + (crlf ? 14 : 12) != dataStart)
    fail(path,
         "binary PLY header layout that OpenMesh's reader misreads (a comment, blank line or trailing spaces "
         "just before end_header); move or remove it");
}

}  // namespace

PlyHeader parsePlyHeader(const std::filesystem::path& path, std::string_view bytes) {
  PlyHeader header;
  const std::vector<HeaderLine> lines = scanHeaderLines(path, bytes, header.dataStart);
  header.headerLines = lines.size();
  HeaderReader(path, header).read(lines);
  checkProperties(path, header);
  if (header.format != PlyFormat::Ascii) checkBinaryLayout(path, lines, bytes, header.dataStart);
  return header;
}

}  // namespace posemls::detail
