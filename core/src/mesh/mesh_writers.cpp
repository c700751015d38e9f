// objText and plyBytes: the OBJ and binary PLY writers behind saveMesh.

#include "mesh/mesh_writers.h"

#include <bit>
#include <charconv>
#include <cstdint>
#include <cstring>
#include <limits>

namespace posemls::detail {
namespace {

void appendFloat(std::string& out, float value) {
  char buffer[32];
  // max_digits10 significant digits: reading back (as double, then rounded to float,
  // which is how OpenMesh reads) gives the same float bit for bit.
  const auto result =
      std::to_chars(buffer, buffer + sizeof buffer, value, std::chars_format::general, std::numeric_limits<float>::max_digits10);
  out.append(buffer, result.ptr);
}

void appendInteger(std::string& out, std::uint64_t value) {
  char buffer[24];
  const auto result = std::to_chars(buffer, buffer + sizeof buffer, value);
  out.append(buffer, result.ptr);
}

/// Appends "<keyword>x y z\n" (the OBJ "v " and "vn " lines).
void appendVectorLine(std::string& out, const char* keyword, const Eigen::Vector3f& p) {
  out += keyword;
  appendFloat(out, p.x());
  out += ' ';
  appendFloat(out, p.y());
  out += ' ';
  appendFloat(out, p.z());
  out += '\n';
}

template <typename T>
void appendLittleEndian(std::string& out, T value) {
  static_assert(sizeof(T) == 4);
  std::uint32_t bits;
  std::memcpy(&bits, &value, 4);
  if constexpr (std::endian::native == std::endian::big) bits = __builtin_bswap32(bits);
  char raw[4];
  std::memcpy(raw, &bits, 4);
  out.append(raw, 4);
}

}  // namespace

std::string objText(const Mesh& mesh, const std::vector<Eigen::Vector3f>* normals) {
  std::string out;
  out.reserve(mesh.positions.size() * (normals ? 80 : 40) + mesh.triangles.size() * (normals ? 48 : 24) + 64);
  out += "# written by PoseMLS: ";
  appendInteger(out, mesh.positions.size());
  out += " vertices, ";
  appendInteger(out, mesh.triangles.size());
  out += " triangles\n";
  for (const auto& p : mesh.positions) appendVectorLine(out, "v ", p);
  if (normals)
    for (const auto& n : *normals) appendVectorLine(out, "vn ", n);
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

}  // namespace posemls::detail
