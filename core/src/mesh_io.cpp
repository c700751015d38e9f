// Mesh reading (OBJ, PLY, OFF, STL through OpenMesh's readers; glTF in mesh_io_gltf.cpp)
// and writing (OBJ, binary PLY, written directly).
//
// OpenMesh's readers are lenient in ways that silently corrupt a mesh: the OBJ reader
// skips a vertex line it cannot parse ("v 1 nan 0", "v 1 2"), which shifts every later
// index; the ascii PLY and OFF readers keep reading after a failed number and then use
// uninitialised counts and indices; the binary PLY reader is off by one byte when a
// comment is the last header line; the PLY header parser never ends without an
// end_header; the STL reader puts NaN into a std::map. None of this reports an error.
// So every file is first checked here, against the grammar exactly as OpenMesh reads it,
// and only a file that passes is handed to OpenMesh, through an importer that appends to
// plain arrays (no half-edge structure, so no vertex is ever duplicated or dropped).

#include "posemls/mesh_io.h"

#include <OpenMesh/Core/IO/IOManager.hh>
#include <OpenMesh/Core/IO/importer/BaseImporter.hh>
#include <OpenMesh/Core/System/omstream.hh>

#include <algorithm>
#include <array>
#include <bit>
#include <charconv>
#include <cmath>
#include <cstring>
#include <fstream>
#include <limits>
#include <mutex>
#include <optional>
#include <string>
#include <string_view>
#include <system_error>

#include "mesh_io_gltf.h"
#include "posemls/atomic_file.h"
#include "posemls/errors.h"

namespace posemls {
namespace {

// ---------------------------------------------------------------------------------------
// Errors and small text helpers

/// Throws MeshIoError "mesh '<path>': <problem>".
[[noreturn]] void fail(const std::filesystem::path& path, const std::string& problem) {
  throw MeshIoError("mesh '" + path.string() + "': " + problem);
}

std::string lineRef(std::size_t line) { return "line " + std::to_string(line) + ": "; }

std::string lowerCase(std::string text) {
  std::transform(text.begin(), text.end(), text.begin(),
                 [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  return text;
}

bool isSpace(char c) { return c == ' ' || c == '\t' || c == '\r' || c == '\n' || c == '\v' || c == '\f'; }
bool isDigit(char c) { return c >= '0' && c <= '9'; }

std::string_view trim(std::string_view text) {
  while (!text.empty() && isSpace(text.front())) text.remove_prefix(1);
  while (!text.empty() && isSpace(text.back())) text.remove_suffix(1);
  return text;
}

/// Splits `line` at whitespace into `tokens` (cleared first; reused to avoid allocating).
void splitTokens(std::string_view line, std::vector<std::string_view>& tokens) {
  tokens.clear();
  std::size_t i = 0;
  while (i < line.size()) {
    while (i < line.size() && isSpace(line[i])) ++i;
    const std::size_t start = i;
    while (i < line.size() && !isSpace(line[i])) ++i;
    if (i > start) tokens.push_back(line.substr(start, i - start));
  }
}

/// Reads a text file line by line with 1-based line numbers; '\r' before '\n' is dropped.
class LineReader {
 public:
  explicit LineReader(std::string_view text) : text_(text) {}
  /// The next line, or nullopt at the end of the text.
  std::optional<std::string_view> next() {
    if (position_ >= text_.size()) return std::nullopt;
    const std::size_t end = std::min(text_.find('\n', position_), text_.size());
    std::string_view line = text_.substr(position_, end - position_);
    if (!line.empty() && line.back() == '\r') line.remove_suffix(1);
    position_ = end + 1;
    ++number_;
    return line;
  }
  /// The next line that is not blank (only whitespace), or nullopt.
  std::optional<std::string_view> nextNonBlank() {
    while (auto line = next())
      if (!trim(*line).empty()) return line;
    return std::nullopt;
  }
  std::size_t number() const { return number_; }
  /// True when the line just read is the last and has no newline: the file may be cut.
  bool lastLineCut() const { return position_ >= text_.size() && !text_.empty() && text_.back() != '\n'; }

 private:
  std::string_view text_;
  std::size_t position_ = 0;
  std::size_t number_ = 0;
};

std::string quoted(std::string_view token) {
  constexpr std::size_t kMax = 40;
  std::string text(1, '\'');
  text.append(token.substr(0, kMax));
  text.append(token.size() > kMax ? "...'" : "'");
  return text;
}

enum class Number { Ok, Malformed, NotFinite };

/// Parses a whole token as a decimal number ([+-]digits[.digits][e[+-]digits]), the subset
/// that both this check and std::istream >> double (which OpenMesh uses) read completely
/// and identically, independent of the C locale. "nan", "inf" and overflow are NotFinite;
/// an underflow reads as zero, as it does through the stream.
Number parseReal(std::string_view token, double& value) {
  std::size_t i = 0;
  const bool negative = !token.empty() && token[0] == '-';
  if (!token.empty() && (token[0] == '+' || token[0] == '-')) ++i;
  if (i < token.size() && (token[i] == 'n' || token[i] == 'N' || token[i] == 'i' || token[i] == 'I')) {
    const std::string rest = lowerCase(std::string(token.substr(i, 16)));
    if (rest == "nan" || rest == "inf" || rest == "infinity" || rest.rfind("nan(", 0) == 0) return Number::NotFinite;
    return Number::Malformed;
  }
  // The decimal exponent of the leading digit, to tell overflow from underflow.
  long leading = 0;
  bool seenNonZero = false;
  std::size_t digits = 0;
  for (; i < token.size() && isDigit(token[i]); ++i, ++digits) {
    if (token[i] != '0') seenNonZero = true;
    if (seenNonZero) ++leading;
  }
  if (i < token.size() && token[i] == '.') {
    for (++i; i < token.size() && isDigit(token[i]); ++i, ++digits) {
      if (!seenNonZero && token[i] == '0') --leading;
      if (token[i] != '0') seenNonZero = true;
    }
  }
  if (digits == 0) return Number::Malformed;
  long exponent = 0;
  if (i < token.size() && (token[i] == 'e' || token[i] == 'E')) {
    ++i;
    const bool negativeExponent = i < token.size() && token[i] == '-';
    if (i < token.size() && (token[i] == '+' || token[i] == '-')) ++i;
    std::size_t exponentDigits = 0;
    for (; i < token.size() && isDigit(token[i]); ++i, ++exponentDigits)
      exponent = std::min(exponent * 10 + (token[i] - '0'), 100000L);
    if (exponentDigits == 0) return Number::Malformed;
    if (negativeExponent) exponent = -exponent;
  }
  if (i != token.size()) return Number::Malformed;
  std::string_view number = token;
  if (number[0] == '+') number.remove_prefix(1);
  const auto [end, error] = std::from_chars(number.data(), number.data() + number.size(), value);
  if (error == std::errc::result_out_of_range) {
    if (leading + exponent > 0) return Number::NotFinite;
    value = negative ? -0.0 : 0.0;
    return Number::Ok;
  }
  if (error != std::errc() || end != number.data() + number.size()) return Number::Malformed;
  return Number::Ok;
}

/// Parses a whole token as a decimal integer with an optional sign.
bool parseInteger(std::string_view token, long long& value) {
  if (!token.empty() && token[0] == '+') token.remove_prefix(1);
  if (token.empty() || token[0] == '+') return false;
  const auto [end, error] = std::from_chars(token.data(), token.data() + token.size(), value);
  return error == std::errc() && end == token.data() + token.size();
}

/// Parses a coordinate token into a float (read as double, then rounded, like OpenMesh);
/// throws, prefixed by `where()`, if it is malformed or not finite as a float.
template <typename Where>
float parseCoordinate(const std::filesystem::path& path, const Where& where, std::string_view token) {
  double value = 0.0;
  const Number status = parseReal(token, value);
  if (status == Number::Malformed) fail(path, where() + "malformed coordinate " + quoted(token));
  const float single = static_cast<float>(value);
  if (status == Number::NotFinite || !std::isfinite(single))
    fail(path, where() + "coordinate " + quoted(token) + " is not finite (NaN, Inf or beyond float range)");
  return single;
}

std::uint32_t byteSwap(std::uint32_t value) { return __builtin_bswap32(value); }

/// Reads a little-endian uint32.
std::uint32_t readUInt32LE(const char* data) {
  std::uint32_t value = 0;
  std::memcpy(&value, data, 4);
  if constexpr (std::endian::native == std::endian::big) value = byteSwap(value);
  return value;
}

std::string readWholeFile(const std::filesystem::path& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) fail(path, std::string("cannot open: ") + std::strerror(errno));
  std::string bytes;
  in.seekg(0, std::ios::end);
  const std::streamoff size = in.tellg();
  if (size > 0) {
    bytes.resize(static_cast<std::size_t>(size));
    in.seekg(0, std::ios::beg);
    in.read(bytes.data(), size);
  }
  if (in.bad() || (size > 0 && in.gcount() != size)) fail(path, "cannot read the file");
  return bytes;
}

/// What a checked file must give: OpenMesh's result is compared with it.
struct Expected {
  std::optional<std::size_t> vertices;  ///< nullopt where OpenMesh merges vertices (STL)
  std::size_t polygons = 0;             ///< faces OpenMesh will pass to the importer
};

// ---------------------------------------------------------------------------------------
// OBJ: "v x y z", "f i j k ..." (1-based, negative = relative, "i/t/n" forms), "vt u v".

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
      if (tokens.size() < 4) fail(path, where() + "face needs at least three vertices, found " + std::to_string(tokens.size() - 1));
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

// ---------------------------------------------------------------------------------------
// PLY: header, then ascii lines or binary records.

enum class PlyType { Int8, UInt8, Int16, UInt16, Int32, UInt32, Float32, Float64 };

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

/// True if `value` fits the integer type (the PLY spec's ranges; OpenMesh's ascii reader
/// stops reading correctly at the first value its int or unsigned cannot hold).
bool fitsPlyInteger(long long value, PlyType type) {
  switch (type) {
    case PlyType::Int8: return value >= -128 && value <= 127;
    case PlyType::UInt8: return value >= 0 && value <= 255;
    case PlyType::Int16: return value >= -32768 && value <= 32767;
    case PlyType::UInt16: return value >= 0 && value <= 65535;
    case PlyType::Int32: return value >= std::numeric_limits<std::int32_t>::min() && value <= std::numeric_limits<std::int32_t>::max();
    case PlyType::UInt32: return value >= 0 && value <= std::numeric_limits<std::uint32_t>::max();
    default: return false;
  }
}

/// Properties OpenMesh's ascii reader reads into a float (so a value beyond float range
/// breaks its stream): normals, texture coordinates, float colours.
bool readIntoFloat(const std::string& name, PlyType type) {
  if (type == PlyType::Float32) return true;
  return name == "nx" || name == "ny" || name == "nz" || name == "u" || name == "v" || name == "s" || name == "t";
}

struct PlyProperty {
  std::string name;
  PlyType type = PlyType::Float32;  ///< the value type (of the entries, for a list)
  bool isList = false;
  PlyType countType = PlyType::UInt8;
  std::string typeName;
};

struct PlyElement {
  std::string name;
  std::size_t count = 0;
  std::vector<PlyProperty> properties;
};

enum class PlyFormat { Ascii, BinaryLittleEndian, BinaryBigEndian };

struct PlyHeader {
  PlyFormat format = PlyFormat::Ascii;
  std::vector<PlyElement> elements;
  std::size_t dataStart = 0;      ///< byte offset of the first data byte
  std::size_t headerLines = 0;    ///< number of header lines (for ascii line numbers)
  int vertexElement = -1;
  int faceElement = -1;
  std::array<int, 3> xyz{-1, -1, -1};  ///< property indices of x, y, z in the vertex element
};

std::string plural(std::size_t count, const std::string& element) {
  if (element == "vertex") return std::to_string(count) + (count == 1 ? " vertex" : " vertices");
  if (element == "face") return std::to_string(count) + (count == 1 ? " face" : " faces");
  return std::to_string(count) + " '" + element + "' element" + (count == 1 ? "" : "s");
}

/// Parses and checks a PLY header for what OpenMesh's PLY reader can read correctly.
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
      // loops forever in the header when the version is not a number.
      double version = 0.0;
      if (i != 1) fail(path, where() + "the format line must come right after 'ply'");
      if (tokens.size() != 3 || parseReal(tokens[2], version) != Number::Ok)
        fail(path, where() + "malformed format line (expected 'format ascii 1.0' or a binary format)");
      if (tokens[1] == "ascii") header.format = PlyFormat::Ascii;
      else if (tokens[1] == "binary_little_endian") header.format = PlyFormat::BinaryLittleEndian;
      else if (tokens[1] == "binary_big_endian") header.format = PlyFormat::BinaryBigEndian;
      else fail(path, where() + "unknown PLY format " + quoted(tokens[1]));
      seenFormat = true;
      continue;
    }
    if (keyword == "element") {
      long long count = 0;
      if (tokens.size() != 3 || !parseInteger(tokens[2], count) || count < 0 ||
          count > std::numeric_limits<std::uint32_t>::max())
        fail(path, where() + "malformed element line (expected 'element NAME COUNT')");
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
  const std::size_t lastRead = header.faceElement >= 0 ? static_cast<std::size_t>(header.faceElement)
                                                       : header.elements.size() - 1;
  for (std::size_t e = 0; e <= lastRead; ++e) {
    const PlyElement& element = header.elements[e];
    const bool isVertex = static_cast<int>(e) == header.vertexElement;
    const bool isFace = static_cast<int>(e) == header.faceElement;
    for (std::size_t p = 0; p < element.properties.size(); ++p) {
      const PlyProperty& property = element.properties[p];
      const std::string what = element.name + " property '" + property.name + "'";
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
          if (property.type == PlyType::Float64) fail(path, what + " has type 'double'; colours must be integers or float");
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
          if (property.type == PlyType::Float64) fail(path, what + " has type 'double'; colours must be integers or float");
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

std::string elementRef(const PlyElement& element, std::size_t instance) {
  return element.name + " " + std::to_string(instance);
}

/// Checks ascii PLY data: one element per line, every number readable, indices in range.
Expected checkPlyAscii(const std::filesystem::path& path, std::string_view bytes, const PlyHeader& header) {
  LineReader lines(bytes.substr(header.dataStart));
  const std::size_t offset = header.headerLines;
  const std::size_t vertexCount = header.elements[static_cast<std::size_t>(header.vertexElement)].count;
  std::vector<std::string_view> tokens;
  const std::size_t lastRead = header.faceElement >= 0 ? static_cast<std::size_t>(header.faceElement) : header.elements.size() - 1;
  for (std::size_t e = 0; e <= lastRead; ++e) {
    const PlyElement& element = header.elements[e];
    const bool isVertex = static_cast<int>(e) == header.vertexElement;
    const bool isFace = static_cast<int>(e) == header.faceElement;
    for (std::size_t instance = 0; instance < element.count; ++instance) {
      const auto line = lines.nextNonBlank();
      if (!line)
        fail(path, "truncated: the header declares " + plural(element.count, element.name) + ", the data ends after " +
                       std::to_string(instance));
      const auto where = [&] {
        if (lines.lastLineCut()) fail(path, "truncated: the data ends inside " + elementRef(element, instance));
        return lineRef(lines.number() + offset) + elementRef(element, instance) + ": ";
      };
      splitTokens(*line, tokens);
      std::size_t t = 0;
      auto take = [&]() {
        if (t >= tokens.size())
          fail(path, where() + "too few values (expected " + std::to_string(element.properties.size()) +
                         " properties; does the header's " + element.name + " count match the data?)");
        return tokens[t++];
      };
      for (std::size_t p = 0; p < element.properties.size(); ++p) {
        const PlyProperty& property = element.properties[p];
        if (property.isList) {
          long long count = 0;
          const std::string_view countToken = take();
          if (!parseInteger(countToken, count) || count < 0 || !fitsPlyInteger(count, property.countType))
            fail(path, where() + "malformed list length " + quoted(countToken) + " for '" + property.name + "'");
          if (isFace && p == 0 && count < 3)
            fail(path, where() + "face has " + std::to_string(count) + " vertices; at least 3 are needed");
          for (long long k = 0; k < count; ++k) {
            const std::string_view value = take();
            if (isFloat(property.type)) {
              double number = 0.0;
              if (parseReal(value, number) != Number::Ok) fail(path, where() + "malformed number " + quoted(value));
              continue;
            }
            long long index = 0;
            if (!parseInteger(value, index)) fail(path, where() + "malformed integer " + quoted(value));
            if (isFace && p == 0 && (index < 0 || index >= static_cast<long long>(vertexCount)))
              fail(path, where() + "vertex index " + std::string(value) + " is out of range (the file has " +
                             std::to_string(vertexCount) + " vertices)");
            if (!fitsPlyInteger(index, property.type))
              fail(path, where() + "value " + quoted(value) + " does not fit type '" + property.typeName + "'");
          }
          continue;
        }
        const std::string_view value = take();
        if (isVertex && (static_cast<int>(p) == header.xyz[0] || static_cast<int>(p) == header.xyz[1] ||
                         static_cast<int>(p) == header.xyz[2])) {
          parseCoordinate(path, where, value);
        } else if (isFloat(property.type)) {
          double number = 0.0;
          if (parseReal(value, number) != Number::Ok)
            fail(path, where() + "malformed number " + quoted(value) + " for '" + property.name + "'");
          if ((isVertex || isFace) && readIntoFloat(property.name, property.type) &&
              !std::isfinite(static_cast<float>(number)))
            fail(path, where() + "value " + quoted(value) + " for '" + property.name + "' is beyond float range");
        } else {
          long long number = 0;
          if (!parseInteger(value, number))
            fail(path, where() + "malformed integer " + quoted(value) + " for '" + property.name + "'");
          if (!fitsPlyInteger(number, property.type))
            fail(path, where() + "value " + quoted(value) + " for '" + property.name + "' does not fit type '" +
                           property.typeName + "'");
        }
      }
      if (t != tokens.size())
        fail(path, where() + "extra values after its " + std::to_string(element.properties.size()) +
                       " properties (does the header's " + element.name + " count match the data?)");
    }
  }
  if (lastRead + 1 == header.elements.size()) {
    if (lines.nextNonBlank())
      fail(path, lineRef(lines.number() + offset) + "data after the last declared element (does the header's " +
                     header.elements.back().name + " count match the data?)");
  }
  Expected expected;
  expected.vertices = vertexCount;
  expected.polygons = header.faceElement >= 0 ? header.elements[static_cast<std::size_t>(header.faceElement)].count : 0;
  return expected;
}

/// Reads a T stored in `data`, swapping the bytes when the file's byte order is not ours.
template <typename T>
T loadScalar(const char* data, bool swap) {
  unsigned char raw[sizeof(T)];
  std::memcpy(raw, data, sizeof(T));
  if (swap)
    for (std::size_t i = 0; i < sizeof(T) / 2; ++i) std::swap(raw[i], raw[sizeof(T) - 1 - i]);
  T value;
  std::memcpy(&value, raw, sizeof(T));
  return value;
}

/// Reads one binary PLY scalar as a double (integers exactly up to 2^53).
double readPlyScalar(const char* data, PlyType type, bool bigEndian) {
  const bool swap = bigEndian != (std::endian::native == std::endian::big);
  switch (type) {
    case PlyType::Int8: return loadScalar<std::int8_t>(data, swap);
    case PlyType::UInt8: return loadScalar<std::uint8_t>(data, swap);
    case PlyType::Int16: return loadScalar<std::int16_t>(data, swap);
    case PlyType::UInt16: return loadScalar<std::uint16_t>(data, swap);
    case PlyType::Int32: return loadScalar<std::int32_t>(data, swap);
    case PlyType::UInt32: return loadScalar<std::uint32_t>(data, swap);
    case PlyType::Float32: return loadScalar<float>(data, swap);
    case PlyType::Float64: return loadScalar<double>(data, swap);
  }
  return 0.0;
}

/// Checks binary PLY data: complete records, finite coordinates, indices in range.
Expected checkPlyBinary(const std::filesystem::path& path, std::string_view bytes, const PlyHeader& header) {
  const bool bigEndian = header.format == PlyFormat::BinaryBigEndian;
  const std::size_t vertexCount = header.elements[static_cast<std::size_t>(header.vertexElement)].count;
  std::size_t position = header.dataStart;
  const std::size_t lastRead = header.faceElement >= 0 ? static_cast<std::size_t>(header.faceElement) : header.elements.size() - 1;
  for (std::size_t e = 0; e <= lastRead; ++e) {
    const PlyElement& element = header.elements[e];
    const bool isVertex = static_cast<int>(e) == header.vertexElement;
    const bool isFace = static_cast<int>(e) == header.faceElement;
    // Every instance takes at least this much (lists at their shortest: 3 face indices).
    std::size_t minimum = 0;
    for (std::size_t p = 0; p < element.properties.size(); ++p) {
      const PlyProperty& property = element.properties[p];
      minimum += property.isList ? plySize(property.countType) + (isFace && p == 0 ? 3 * plySize(property.type) : 0)
                                 : plySize(property.type);
    }
    const std::size_t remaining = bytes.size() - position;
    if (minimum > 0 && element.count > remaining / minimum)
      fail(path, "truncated: the header declares " + plural(element.count, element.name) + " (at least " +
                     std::to_string(static_cast<std::uint64_t>(element.count) * minimum) + " bytes), " +
                     std::to_string(remaining) + " bytes remain");
    for (std::size_t instance = 0; instance < element.count; ++instance) {
      auto need = [&](std::size_t size) {
        if (size > bytes.size() - position)
          fail(path, "truncated: the data ends in " + elementRef(element, instance) + " of the " +
                         plural(element.count, element.name) + " the header declares");
      };
      for (std::size_t p = 0; p < element.properties.size(); ++p) {
        const PlyProperty& property = element.properties[p];
        if (!property.isList) {
          need(plySize(property.type));
          if (isVertex && (static_cast<int>(p) == header.xyz[0] || static_cast<int>(p) == header.xyz[1] ||
                           static_cast<int>(p) == header.xyz[2])) {
            const float value = static_cast<float>(readPlyScalar(bytes.data() + position, property.type, bigEndian));
            if (!std::isfinite(value))
              fail(path, elementRef(element, instance) + ": coordinate '" + property.name +
                             "' is not finite (NaN, Inf or beyond float range)");
          }
          position += plySize(property.type);
          continue;
        }
        need(plySize(property.countType));
        const double length = readPlyScalar(bytes.data() + position, property.countType, bigEndian);
        position += plySize(property.countType);
        if (length < 0) fail(path, elementRef(element, instance) + ": negative list length for '" + property.name + "'");
        const auto count = static_cast<std::size_t>(length);
        if (isFace && p == 0 && count < 3)
          fail(path, elementRef(element, instance) + ": face has " + std::to_string(count) + " vertices; at least 3 are needed");
        const std::size_t size = plySize(property.type);
        if (count > (bytes.size() - position) / size) need(std::numeric_limits<std::size_t>::max());
        if (isFace && p == 0) {
          for (std::size_t k = 0; k < count; ++k) {
            const double index = readPlyScalar(bytes.data() + position + k * size, property.type, bigEndian);
            if (index < 0 || index >= static_cast<double>(vertexCount))
              fail(path, elementRef(element, instance) + ": vertex index " + std::to_string(static_cast<long long>(index)) +
                             " is out of range (the file has " + std::to_string(vertexCount) + " vertices)");
          }
        }
        position += count * size;
      }
    }
  }
  Expected expected;
  expected.vertices = vertexCount;
  expected.polygons = header.faceElement >= 0 ? header.elements[static_cast<std::size_t>(header.faceElement)].count : 0;
  return expected;
}

Expected checkPly(const std::filesystem::path& path, std::string_view bytes) {
  const PlyHeader header = parsePlyHeader(path, bytes);
  return header.format == PlyFormat::Ascii ? checkPlyAscii(path, bytes, header) : checkPlyBinary(path, bytes, header);
}

// ---------------------------------------------------------------------------------------
// OFF (ascii): "[ST][C][N]OFF", then "nV nF nE", nV vertex lines, nF face lines.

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
  if (magic == "4OFF" || magic == "nOFF" || magic == "4nOFF")
    fail(path, "line 1: 4D and nD OFF files are not supported");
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
      !parseInteger(tokens[2], counts[2]) || counts[0] < 0 || counts[1] < 0 || counts[2] < 0 ||
      counts[0] > std::numeric_limits<std::int32_t>::max() || counts[1] > std::numeric_limits<std::int32_t>::max() ||
      counts[2] > std::numeric_limits<std::int32_t>::max())
    fail(path, lineRef(lines.number()) + "expected three counts: vertices, faces, edges");
  const auto vertexCount = static_cast<std::size_t>(counts[0]);
  const auto faceCount = static_cast<std::size_t>(counts[1]);

  const std::size_t perVertex = normals ? 6 : 3;
  for (std::size_t v = 0; v < vertexCount; ++v) {
    const auto line = nextLine();
    if (!line) fail(path, "truncated: the header declares " + plural(vertexCount, "vertex") + ", the file has " + std::to_string(v));
    const auto where = [&] {
      if (lines.lastLineCut()) fail(path, "truncated: the file ends inside vertex " + std::to_string(v));
      return lineRef(lines.number()) + "vertex " + std::to_string(v) + ": ";
    };
    splitTokens(*line, tokens);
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
    const auto line = nextLine();
    if (!line) fail(path, "truncated: the header declares " + plural(faceCount, "face") + ", the file has " + std::to_string(f));
    const auto where = [&] {
      if (lines.lastLineCut()) fail(path, "truncated: the file ends inside face " + std::to_string(f));
      return lineRef(lines.number()) + "face " + std::to_string(f) + ": ";
    };
    splitTokens(*line, tokens);
    long long size = 0;
    if (!parseInteger(tokens[0], size) || size < 0) fail(path, where() + "malformed vertex count " + quoted(tokens[0]));
    if (size < 3) fail(path, where() + "face has " + std::to_string(size) + " vertices; at least 3 are needed");
    if (tokens.size() < static_cast<std::size_t>(size) + 1)
      fail(path, where() + "declares " + std::to_string(size) + " vertices but lists " + std::to_string(tokens.size() - 1));
    if (!colours && tokens.size() > static_cast<std::size_t>(size) + 1)
      fail(path, where() + "values after its " + std::to_string(size) + " vertex indices (face colours need a COFF header)");
    for (long long k = 1; k <= size; ++k) {
      long long index = 0;
      if (!parseInteger(tokens[static_cast<std::size_t>(k)], index)) fail(path, where() + "malformed vertex index " + quoted(tokens[static_cast<std::size_t>(k)]));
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

// ---------------------------------------------------------------------------------------
// STL: binary when the size is exactly 84 + 50 * (triangle count), as OpenMesh decides;
// otherwise ascii "solid ... facet normal ... outer loop / vertex x y z (x3) / endloop ...".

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
  const std::string_view start = trim(bytes.substr(0, 512));
  if (lowerCase(std::string(start.substr(0, 5))) != "solid") {
    if (bytes.size() < 84) fail(path, "truncated: too short for a binary STL (" + std::to_string(bytes.size()) + " bytes)");
    const std::uint32_t triangles = readUInt32LE(bytes.data() + 80);
    fail(path, "truncated or malformed binary STL: the header declares " + std::to_string(triangles) + " triangles (" +
                   std::to_string(84 + 50 * static_cast<std::uint64_t>(triangles)) + " bytes), the file has " +
                   std::to_string(bytes.size()) + " bytes");
  }
  // Ascii: OpenMesh reads the three lines after any line containing "outer" as vertices.
  LineReader lines(bytes);
  std::vector<std::string_view> tokens;
  std::string lastLine;
  while (auto line = lines.next()) {
    const std::string_view content = trim(*line);
    if (content.empty()) continue;
    lastLine = lowerCase(std::string(content.substr(0, 8)));
    if (content.find("outer") == std::string_view::npos && content.find("OUTER") == std::string_view::npos) continue;
    const std::string facet = "facet " + std::to_string(expected.polygons) + ": ";
    for (int k = 0; k < 3; ++k) {
      const auto vertexLine = lines.next();
      if (!vertexLine) fail(path, "truncated: the file ends inside " + facet.substr(0, facet.size() - 2));
      const auto where = [&] {
        if (lines.lastLineCut()) fail(path, "truncated: the file ends inside " + facet.substr(0, facet.size() - 2));
        return lineRef(lines.number()) + facet;
      };
      splitTokens(*vertexLine, tokens);
      if (tokens.empty() || lowerCase(std::string(tokens[0])) != "vertex" || tokens.size() != 4)
        fail(path, where() + "expected 'vertex X Y Z'");
      for (int c = 1; c <= 3; ++c) parseCoordinate(path, where, tokens[static_cast<std::size_t>(c)]);
    }
    const auto end = lines.next();
    if (!end) fail(path, "truncated: the file ends inside " + facet.substr(0, facet.size() - 2));
    const std::string endText = lowerCase(std::string(trim(*end)));
    if (endText.rfind("endloop", 0) != 0) {
      if (lines.lastLineCut()) fail(path, "truncated: the file ends inside " + facet.substr(0, facet.size() - 2));
      if (endText.rfind("vertex", 0) == 0) fail(path, lineRef(lines.number()) + facet + "more than three vertices");
      fail(path, lineRef(lines.number()) + facet + "expected 'endloop'");
    }
    ++expected.polygons;
  }
  if (lastLine.rfind("endsolid", 0) != 0) fail(path, "truncated: the ascii STL does not end with 'endsolid'");
  return expected;
}

// ---------------------------------------------------------------------------------------
// The OpenMesh importer: appends to plain arrays in file order.

class ArrayImporter : public OpenMesh::IO::BaseImporter {
 public:
  using VertexHandle = OpenMesh::VertexHandle;
  using FaceHandle = OpenMesh::FaceHandle;
  using HalfedgeHandle = OpenMesh::HalfedgeHandle;
  using EdgeHandle = OpenMesh::EdgeHandle;
  using Vec2f = OpenMesh::Vec2f;
  using Vec3f = OpenMesh::Vec3f;
  using Vec3d = OpenMesh::Vec3d;
  using Vec3uc = OpenMesh::Vec3uc;
  using Vec4uc = OpenMesh::Vec4uc;
  using Vec4f = OpenMesh::Vec4f;
  using StatusInfo = OpenMesh::Attributes::StatusInfo;

  explicit ArrayImporter(Mesh& mesh) : mesh_(mesh) {}

  /// The first problem seen (an index out of range, a face with < 3 vertices), or empty.
  const std::string& error() const { return error_; }
  std::size_t polygons() const { return polygons_; }

  VertexHandle add_vertex(const Vec3f& p) override { return push(Eigen::Vector3f(p[0], p[1], p[2])); }
  VertexHandle add_vertex(const Vec3d& p) override {
    return push(Eigen::Vector3d(p[0], p[1], p[2]).cast<float>());
  }
  VertexHandle add_vertex() override { return push(Eigen::Vector3f::Zero()); }
  void set_point(VertexHandle v, const Vec3f& p) override {
    if (v.idx() >= 0 && static_cast<std::size_t>(v.idx()) < mesh_.positions.size())
      mesh_.positions[static_cast<std::size_t>(v.idx())] = Eigen::Vector3f(p[0], p[1], p[2]);
    else
      record("a position was set for vertex " + std::to_string(v.idx()) + ", which does not exist");
  }

  /// Fan-triangulates the polygon (v0, vi, vi+1); indices are checked against the vertices so far.
  FaceHandle add_face(const VHandles& polygon) override {
    const std::size_t face = polygons_++;
    if (polygon.size() < 3) {
      record("face " + std::to_string(face) + " has " + std::to_string(polygon.size()) + " vertices; at least 3 are needed");
      return FaceHandle();
    }
    for (const VertexHandle& v : polygon) {
      if (v.idx() < 0 || static_cast<std::size_t>(v.idx()) >= mesh_.positions.size()) {
        record("face " + std::to_string(face) + ": vertex index " + std::to_string(v.idx()) +
               " is out of range (the file has " + std::to_string(mesh_.positions.size()) + " vertices so far)");
        return FaceHandle();
      }
    }
    const auto index = [&](std::size_t k) { return static_cast<std::uint32_t>(polygon[k].idx()); };
    for (std::size_t k = 1; k + 1 < polygon.size(); ++k) mesh_.triangles.push_back({index(0), index(k), index(k + 1)});
    return FaceHandle(static_cast<int>(mesh_.triangles.size() - 1));
  }

  void reserve(unsigned int vertices, unsigned int, unsigned int faces) override {
    // The counts come from a header the checks above have matched against the data.
    mesh_.positions.reserve(vertices);
    mesh_.triangles.reserve(faces);
  }
  std::size_t n_vertices() const override { return mesh_.positions.size(); }
  std::size_t n_faces() const override { return mesh_.triangles.size(); }
  std::size_t n_edges() const override { return 0; }

  // Everything else a reader may report (normals, colours, texture coordinates, status,
  // half-edge connectivity) is not kept.
  HalfedgeHandle add_edge(VertexHandle, VertexHandle) override { return HalfedgeHandle(); }
  FaceHandle add_face(HalfedgeHandle) override {
    record("the reader built faces from half-edges, which is not supported");
    return FaceHandle();
  }
  void add_face_texcoords(FaceHandle, VertexHandle, const std::vector<Vec2f>&) override {}
  void add_face_texcoords(FaceHandle, VertexHandle, const std::vector<Vec3f>&) override {}
  void set_face_texindex(FaceHandle, int) override {}
  void set_halfedge(VertexHandle, HalfedgeHandle) override {}
  void set_normal(VertexHandle, const Vec3f&) override {}
  void set_normal(VertexHandle, const Vec3d&) override {}
  void set_color(VertexHandle, const Vec3uc&) override {}
  void set_color(VertexHandle, const Vec4uc&) override {}
  void set_color(VertexHandle, const Vec3f&) override {}
  void set_color(VertexHandle, const Vec4f&) override {}
  void set_texcoord(VertexHandle, const Vec2f&) override {}
  void set_status(VertexHandle, const StatusInfo&) override {}
  void set_next(HalfedgeHandle, HalfedgeHandle) override {}
  void set_face(HalfedgeHandle, FaceHandle) override {}
  void request_face_texcoords2D() override {}
  void set_texcoord(HalfedgeHandle, const Vec2f&) override {}
  void set_texcoord(VertexHandle, const Vec3f&) override {}
  void set_texcoord(HalfedgeHandle, const Vec3f&) override {}
  void set_status(HalfedgeHandle, const StatusInfo&) override {}
  void set_color(EdgeHandle, const Vec3uc&) override {}
  void set_color(EdgeHandle, const Vec4uc&) override {}
  void set_color(EdgeHandle, const Vec3f&) override {}
  void set_color(EdgeHandle, const Vec4f&) override {}
  void set_status(EdgeHandle, const StatusInfo&) override {}
  void set_normal(FaceHandle, const Vec3f&) override {}
  void set_normal(FaceHandle, const Vec3d&) override {}
  void set_color(FaceHandle, const Vec3uc&) override {}
  void set_color(FaceHandle, const Vec4uc&) override {}
  void set_color(FaceHandle, const Vec3f&) override {}
  void set_color(FaceHandle, const Vec4f&) override {}
  void set_status(FaceHandle, const StatusInfo&) override {}
  void add_texture_information(int, std::string) override {}

 private:
  VertexHandle push(const Eigen::Vector3f& p) {
    mesh_.positions.push_back(p);
    return VertexHandle(static_cast<int>(mesh_.positions.size() - 1));
  }
  void record(std::string message) {
    if (error_.empty()) error_ = std::move(message);
  }

  Mesh& mesh_;
  std::string error_;
  std::size_t polygons_ = 0;
};

/// Silences OpenMesh's omerr/omlog/omout for one read and restores them after.
class QuietOpenMesh {
 public:
  QuietOpenMesh()
      : err_(::omerr().is_enabled()), log_(::omlog().is_enabled()), out_(::omout().is_enabled()) {
    ::omerr().disable();
    ::omlog().disable();
    ::omout().disable();
  }
  QuietOpenMesh(const QuietOpenMesh&) = delete;
  QuietOpenMesh& operator=(const QuietOpenMesh&) = delete;
  ~QuietOpenMesh() {
    if (err_) ::omerr().enable();
    if (log_) ::omlog().enable();
    if (out_) ::omout().enable();
  }

 private:
  bool err_, log_, out_;
};

Mesh readWithOpenMesh(const std::filesystem::path& path, const Expected& expected) {
  Mesh mesh;
  ArrayImporter importer(mesh);
  bool ok = false;
  {
    // OpenMesh's readers are singletons with per-read state, and the streams are global.
    static std::mutex openMeshMutex;
    std::lock_guard<std::mutex> lock(openMeshMutex);
    QuietOpenMesh quiet;
    OpenMesh::IO::Options options;  // positions and faces only
    ok = OpenMesh::IO::IOManager().read(path.string(), importer, options);
  }
  if (!importer.error().empty()) fail(path, importer.error());
  // The ascii PLY reader reports an end of file before an empty face element; the
  // checks above are authoritative where they know the counts, and these match below.
  if (!ok && !expected.vertices) fail(path, "OpenMesh's reader could not read the file");
  if (expected.vertices && mesh.positions.size() != *expected.vertices)
    fail(path, "OpenMesh's reader returned " + std::to_string(mesh.positions.size()) + " vertices, the file has " +
                   std::to_string(*expected.vertices));
  if (expected.vertices && importer.polygons() != expected.polygons)
    fail(path, "OpenMesh's reader returned " + std::to_string(importer.polygons()) + " faces, the file has " +
                   std::to_string(expected.polygons));
  return mesh;
}

// ---------------------------------------------------------------------------------------
// Writers

void appendFloat(std::string& out, float value) {
  char buffer[32];
  // max_digits10 significant digits: reading back (as double, then rounded to float,
  // which is how OpenMesh reads) gives the same float bit for bit.
  const auto result = std::to_chars(buffer, buffer + sizeof buffer, value, std::chars_format::general,
                                    std::numeric_limits<float>::max_digits10);
  out.append(buffer, result.ptr);
}

void appendInteger(std::string& out, std::uint64_t value) {
  char buffer[24];
  const auto result = std::to_chars(buffer, buffer + sizeof buffer, value);
  out.append(buffer, result.ptr);
}

std::string objText(const Mesh& mesh, const std::vector<Eigen::Vector3f>* normals) {
  std::string out;
  out.reserve(mesh.positions.size() * (normals ? 80 : 40) + mesh.triangles.size() * (normals ? 48 : 24) + 64);
  out += "# written by PoseMLS: ";
  appendInteger(out, mesh.positions.size());
  out += " vertices, ";
  appendInteger(out, mesh.triangles.size());
  out += " triangles\n";
  for (const auto& p : mesh.positions) {
    out += "v ";
    appendFloat(out, p.x());
    out += ' ';
    appendFloat(out, p.y());
    out += ' ';
    appendFloat(out, p.z());
    out += '\n';
  }
  if (normals) {
    for (const auto& n : *normals) {
      out += "vn ";
      appendFloat(out, n.x());
      out += ' ';
      appendFloat(out, n.y());
      out += ' ';
      appendFloat(out, n.z());
      out += '\n';
    }
  }
  for (const auto& t : mesh.triangles) {
    out += 'f';
    for (const std::uint32_t v : t) {
      out += ' ';
      appendInteger(out, std::uint64_t{v} + 1);
      if (normals) {
        out += "//";
        appendInteger(out, std::uint64_t{v} + 1);
      }
    }
    out += '\n';
  }
  return out;
}

template <typename T>
void appendLittleEndian(std::string& out, T value) {
  static_assert(sizeof(T) == 4);
  std::uint32_t bits;
  std::memcpy(&bits, &value, 4);
  if constexpr (std::endian::native == std::endian::big) bits = byteSwap(bits);
  char raw[4];
  std::memcpy(raw, &bits, 4);
  out.append(raw, 4);
}

std::string plyBytes(const Mesh& mesh, const std::vector<Eigen::Vector3f>* normals) {
  std::string out = "ply\nformat binary_little_endian 1.0\ncomment written by PoseMLS\nelement vertex ";
  appendInteger(out, mesh.positions.size());
  out += "\nproperty float x\nproperty float y\nproperty float z\n";
  if (normals) out += "property float nx\nproperty float ny\nproperty float nz\n";
  out += "element face ";
  appendInteger(out, mesh.triangles.size());
  out += "\nproperty list uchar int vertex_indices\nend_header\n";
  out.reserve(out.size() + mesh.positions.size() * (normals ? 24 : 12) + mesh.triangles.size() * 13);
  for (std::size_t v = 0; v < mesh.positions.size(); ++v) {
    for (int k = 0; k < 3; ++k) appendLittleEndian(out, mesh.positions[v][k]);
    if (normals)
      for (int k = 0; k < 3; ++k) appendLittleEndian(out, (*normals)[v][k]);
  }
  for (const auto& t : mesh.triangles) {
    out += static_cast<char>(3);
    for (const std::uint32_t v : t) appendLittleEndian(out, static_cast<std::int32_t>(v));
  }
  return out;
}

std::string extensionOf(const std::filesystem::path& path) { return lowerCase(path.extension().string()); }

std::string extensionList(const std::vector<std::string>& extensions) {
  std::string list;
  for (const auto& e : extensions) list += (list.empty() ? "" : " ") + e;
  return list;
}

}  // namespace

const std::vector<std::string>& supportedMeshExtensions() {
  static const std::vector<std::string> extensions = {".obj", ".ply", ".off", ".stl", ".gltf", ".glb"};
  return extensions;
}

Mesh loadMesh(const std::filesystem::path& path) {
  std::error_code error;
  const auto status = std::filesystem::status(path, error);
  if (!std::filesystem::exists(status)) fail(path, "file not found");
  if (!std::filesystem::is_regular_file(status)) fail(path, "not a regular file");
  const std::string extension = extensionOf(path);
  const auto& supported = supportedMeshExtensions();
  if (std::find(supported.begin(), supported.end(), extension) == supported.end())
    fail(path, "unknown extension '" + path.extension().string() + "' (supported: " + extensionList(supported) + ")");

  Mesh mesh;
  if (extension == ".gltf" || extension == ".glb") {
    mesh = detail::loadGltf(path, extension == ".glb");
  } else {
    const std::string bytes = readWholeFile(path);
    Expected expected;
    if (extension == ".obj") expected = checkObj(path, bytes);
    else if (extension == ".ply") expected = checkPly(path, bytes);
    else if (extension == ".off") expected = checkOff(path, bytes);
    else expected = checkStl(path, bytes);
    if (expected.vertices == std::size_t{0}) fail(path, "no vertices (empty mesh)");
    mesh = readWithOpenMesh(path, expected);
  }

  // Checks every format shares (after node transforms, for glTF).
  if (mesh.positions.empty()) fail(path, "no vertices (empty mesh)");
  if (mesh.positions.size() > std::numeric_limits<std::uint32_t>::max()) fail(path, "too many vertices");
  for (std::size_t v = 0; v < mesh.positions.size(); ++v)
    if (!mesh.positions[v].allFinite()) fail(path, "vertex " + std::to_string(v) + " has a non-finite coordinate");
  for (std::size_t t = 0; t < mesh.triangles.size(); ++t)
    for (const std::uint32_t v : mesh.triangles[t])
      if (v >= mesh.positions.size())
        fail(path, "triangle " + std::to_string(t) + ": vertex index " + std::to_string(v) + " is out of range (" +
                       std::to_string(mesh.positions.size()) + " vertices)");
  return mesh;
}

void saveMesh(const Mesh& mesh, const std::filesystem::path& path, const std::vector<Eigen::Vector3f>* normals) {
  const std::string extension = extensionOf(path);
  if (extension != ".obj" && extension != ".ply")
    throw MeshIoError("mesh '" + path.string() + "': cannot save with extension '" + path.extension().string() +
                      "' (supported: .obj .ply)");
  if (normals && normals->size() != mesh.positions.size())
    fail(path, "cannot save: " + std::to_string(normals->size()) + " normals for " + std::to_string(mesh.positions.size()) +
                   " vertices");
  if (mesh.positions.size() > static_cast<std::size_t>(std::numeric_limits<std::int32_t>::max()))
    fail(path, "cannot save: too many vertices");
  for (std::size_t t = 0; t < mesh.triangles.size(); ++t)
    for (const std::uint32_t v : mesh.triangles[t])
      if (v >= mesh.positions.size())
        fail(path, "cannot save: triangle " + std::to_string(t) + " uses vertex " + std::to_string(v) + ", the mesh has " +
                       std::to_string(mesh.positions.size()));
  try {
    writeFileAtomically(path, extension == ".obj" ? objText(mesh, normals) : plyBytes(mesh, normals));
  } catch (const MeshIoError&) {
    throw;
  } catch (const Error& e) {
    throw MeshIoError(e.what());
  }
}

}  // namespace posemls
