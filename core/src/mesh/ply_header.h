#pragma once
// Private to core: the PLY header as the PLY format check reads it (ply_header.cpp parses
// it, ply_check.cpp checks the data against it). Kept apart because the header alone
// decides much of what OpenMesh's PLY reader misreads: types, list counts, byte layout.

#include <array>
#include <cstddef>
#include <filesystem>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

namespace posemls::detail {

enum class PlyType { Int8, UInt8, Int16, UInt16, Int32, UInt32, Float32, Float64 };

/// Bytes of one value of `type` in binary PLY.
std::size_t plySize(PlyType type);

/// True for float and double.
bool isFloat(PlyType type);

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
  std::size_t dataStart = 0;    ///< byte offset of the first data byte
  std::size_t headerLines = 0;  ///< number of header lines (for ascii line numbers)
  int vertexElement = -1;
  int faceElement = -1;
  std::array<int, 3> xyz{-1, -1, -1};  ///< property indices of x, y, z in the vertex element

  /// The last element OpenMesh's reader reads: the faces (it stops after them), else the last.
  std::size_t lastRead() const { return faceElement >= 0 ? static_cast<std::size_t>(faceElement) : elements.size() - 1; }
  std::size_t vertexCount() const { return elements[static_cast<std::size_t>(vertexElement)].count; }
  std::size_t faceCount() const { return faceElement >= 0 ? elements[static_cast<std::size_t>(faceElement)].count : 0; }
  /// True if property `p` of the vertex element is x, y or z.
  bool isCoordinate(std::size_t p) const {
    const int index = static_cast<int>(p);
    return index == xyz[0] || index == xyz[1] || index == xyz[2];
  }
};

/// Parses and checks a PLY header for what OpenMesh's PLY reader can read correctly;
/// throws MeshIoError naming the file and the header line or property.
PlyHeader parsePlyHeader(const std::filesystem::path& path, std::string_view bytes);

}  // namespace posemls::detail
