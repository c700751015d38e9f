// checkPly: the PLY data, ascii or binary, against the header ply_header.cpp parsed,
// as far as OpenMesh's reader reads it (up to and including the face element).

#include <bit>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <limits>
#include <utility>

#include "mesh/mesh_format_checks.h"
#include "mesh/mesh_text.h"
#include "mesh/ply_header.h"

namespace posemls::detail {
namespace {

/// True if `value` fits the integer type (the PLY spec's ranges; OpenMesh's ascii reader
/// stops reading correctly at the first value its int or unsigned cannot hold).
bool fitsPlyInteger(long long value, PlyType type) {
  switch (type) {
    case PlyType::Int8: return value >= -128 && value <= 127;
    case PlyType::UInt8: return value >= 0 && value <= 255;
    case PlyType::Int16: return value >= -32768 && value <= 32767;
    case PlyType::UInt16: return value >= 0 && value <= 65535;
    case PlyType::Int32:
      return value >= std::numeric_limits<std::int32_t>::min() && value <= std::numeric_limits<std::int32_t>::max();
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

std::string elementRef(const PlyElement& element, std::size_t instance) { return element.name + " " + std::to_string(instance); }

/// Checks ascii PLY data: one element per line, every number readable, indices in range.
void checkPlyAscii(const std::filesystem::path& path, std::string_view bytes, const PlyHeader& header) {
  LineReader lines(bytes.substr(header.dataStart));
  const std::size_t offset = header.headerLines;
  const std::size_t vertexCount = header.vertexCount();
  std::vector<std::string_view> tokens;
  const std::size_t lastRead = header.lastRead();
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
        if (isVertex && header.isCoordinate(p)) {
          parseCoordinate(path, where, value);
        } else if (isFloat(property.type)) {
          double number = 0.0;
          if (parseReal(value, number) != Number::Ok)
            fail(path, where() + "malformed number " + quoted(value) + " for '" + property.name + "'");
          if ((isVertex || isFace) && readIntoFloat(property.name, property.type) && !std::isfinite(static_cast<float>(number)))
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
  // Elements after the faces are not checked (OpenMesh does not read them), so data past
  // the end can only be told when the last element was read.
  if (lastRead + 1 == header.elements.size()) {
    if (lines.nextNonBlank())
      fail(path, lineRef(lines.number() + offset) + "data after the last declared element (does the header's " +
                     header.elements.back().name + " count match the data?)");
  }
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
void checkPlyBinary(const std::filesystem::path& path, std::string_view bytes, const PlyHeader& header) {
  const bool bigEndian = header.format == PlyFormat::BinaryBigEndian;
  const std::size_t vertexCount = header.vertexCount();
  std::size_t position = header.dataStart;
  for (std::size_t e = 0; e <= header.lastRead(); ++e) {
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
    // A count checked against the bytes left up front keeps a huge declared count cheap.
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
          if (isVertex && header.isCoordinate(p)) {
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
}

}  // namespace

Expected checkPly(const std::filesystem::path& path, std::string_view bytes) {
  const PlyHeader header = parsePlyHeader(path, bytes);
  if (header.format == PlyFormat::Ascii) checkPlyAscii(path, bytes, header);
  else
    checkPlyBinary(path, bytes, header);
  Expected expected;
  expected.vertices = header.vertexCount();
  expected.polygons = header.faceCount();
  return expected;
}

}  // namespace posemls::detail
