// The PLY (ascii, binary, both byte orders) and ASCII OFF readers, and the errors broken
// or truncated PLY and OFF files give.

#include <gtest/gtest.h>

#include <array>
#include <cstdint>
#include <cstring>
#include <limits>
#include <string>
#include <vector>

#include "mesh_io_fixtures.h"

namespace fs = std::filesystem;
using posemls::Mesh;
using namespace posemls::test::mesh_io_fixtures;

TEST(MeshIo, AsciiPlyAndOffGiveTheSameMeshAsObj) {
  const Mesh obj = posemls::loadMesh(meshData("cube_quads.obj"));
  for (const char* name : {"cube_quads.ply", "cube_quads.off"}) {
    SCOPED_TRACE(name);
    const Mesh mesh = posemls::loadMesh(meshData(name));
    expectCube(mesh);
    EXPECT_EQ(mesh.positions, obj.positions);
    EXPECT_EQ(mesh.triangles, obj.triangles);
  }
}

TEST(MeshIo, BinaryPlyWrittenBySaveMeshLoads) {
  const Mesh cube = posemls::loadMesh(meshData("cube_quads.obj"));
  const fs::path path = posemls::test::scratchDir("mesh_io_binary_ply") / "cube.ply";
  posemls::saveMesh(cube, path);
  EXPECT_EQ(readBytes(path).rfind("ply\nformat binary_little_endian 1.0\n", 0), 0u);
  const Mesh mesh = posemls::loadMesh(path);
  expectCube(mesh);
  EXPECT_EQ(mesh.triangles, cube.triangles);
}

TEST(MeshIo, HandWrittenBigEndianBinaryPlyWithDoublesAndExtraProperties) {
  // Doubles for x y z, a uchar colour and a custom float per vertex, quads with a
  // uint16 list count and uint32 indices, and a trailing element OpenMesh never reads.
  std::string bytes =
      "ply\nformat binary_big_endian 1.0\ncomment hand-written\nelement vertex 8\n"
      "property double x\nproperty double y\nproperty double z\nproperty uchar red\nproperty float quality\n"
      "element face 6\nproperty list uint16 uint32 vertex_indices\nproperty uchar flags\n"
      "element camera 1\nproperty float view_px\nend_header\n";
  for (const auto& p : kCubePositions) {
    for (int k = 0; k < 3; ++k) append(bytes, static_cast<double>(p[k]), true);
    append(bytes, std::uint8_t{200}, true);
    append(bytes, 0.5f, true);
  }
  const std::array<std::array<std::uint32_t, 4>, 6> quads = {
      {{0, 3, 2, 1}, {4, 5, 6, 7}, {0, 1, 5, 4}, {1, 2, 6, 5}, {2, 3, 7, 6}, {3, 0, 4, 7}}};
  for (const auto& q : quads) {
    append(bytes, std::uint16_t{4}, true);
    for (const std::uint32_t v : q) append(bytes, v, true);
    append(bytes, std::uint8_t{1}, true);
  }
  append(bytes, 1.0f, true);
  const fs::path path = posemls::test::scratchDir("mesh_io_big_endian") / "cube_be.ply";
  writeBytes(path, bytes);
  const Mesh mesh = posemls::loadMesh(path);
  expectCube(mesh);
  EXPECT_EQ(mesh.triangles, posemls::loadMesh(meshData("cube_quads.obj")).triangles);
}

namespace {

std::string asciiPlyHeader(std::size_t vertices, std::size_t faces) {
  return "ply\nformat ascii 1.0\nelement vertex " + std::to_string(vertices) +
         "\nproperty float x\nproperty float y\nproperty float z\nelement face " + std::to_string(faces) +
         "\nproperty list uchar int vertex_indices\nend_header\n";
}

const std::string kSquareVertices = "0 0 0\n1 0 0\n1 1 0\n0 1 0\n";
const std::string kSquareFaces = "4 0 1 2 3\n3 0 1 3\n";

}  // namespace

TEST(MeshIoErrors, PlyTruncatedBinary) {
  const std::string bytes = cubeBinaryPly();
  const std::size_t header = bytes.find("end_header\n") + 11;
  expectLoadError("ply_truncated_faces", "cut_faces.ply", bytes.substr(0, bytes.size() - 7), {"truncated", "12 faces"});
  expectLoadError("ply_truncated_vertices", "cut_vertices.ply", bytes.substr(0, header + 50), {"truncated", "8 vertices"});
  expectLoadError("ply_truncated_header", "cut_header.ply", bytes.substr(0, header - 4), {"end_header"});
}

TEST(MeshIoErrors, PlyHeaderClaimsMoreThanTheData) {
  // Ascii, faces following: the face lines would be read as vertices.
  expectLoadError("ply_more_vertices", "more_vertices.ply", asciiPlyHeader(6, 2) + kSquareVertices + kSquareFaces,
                  {"line 14", "vertex 4", "extra values", "vertex count"});
  expectLoadError("ply_more_vertices_only", "more_vertices_only.ply",
                  "ply\nformat ascii 1.0\nelement vertex 6\nproperty float x\nproperty float y\nproperty float z\nend_header\n" +
                      kSquareVertices,
                  {"truncated", "declares 6 vertices", "ends after 4"});
  expectLoadError("ply_more_faces", "more_faces.ply", asciiPlyHeader(4, 3) + kSquareVertices + kSquareFaces,
                  {"truncated", "declares 3 faces", "ends after 2"});
  expectLoadError("ply_fewer_faces", "fewer_faces.ply", asciiPlyHeader(4, 1) + kSquareVertices + kSquareFaces,
                  {"line 15", "data after the last"});
  std::string bytes = cubeBinaryPly();
  const std::string declared = "element vertex 8\n";
  bytes.replace(bytes.find(declared), declared.size(), "element vertex 9\n");
  expectLoadError("ply_more_vertices_binary", "more_vertices_binary.ply", bytes, {"truncated", "12 faces"});
}

TEST(MeshIoErrors, PlyBadValues) {
  expectLoadError("ply_nan", "nan.ply", asciiPlyHeader(4, 2) + "0 0 0\n1 nan 0\n1 1 0\n0 1 0\n" + kSquareFaces,
                  {"line 11", "vertex 1", "not finite"});
  expectLoadError("ply_word", "word.ply", asciiPlyHeader(4, 2) + "0 0 0\n1 abc 0\n1 1 0\n0 1 0\n" + kSquareFaces,
                  {"line 11", "malformed coordinate 'abc'"});
  expectLoadError("ply_index", "index.ply", asciiPlyHeader(4, 2) + kSquareVertices + "4 0 1 2 3\n3 0 1 7\n",
                  {"line 15", "face 1", "vertex index 7 is out of range"});
  expectLoadError("ply_negative", "negative.ply", asciiPlyHeader(4, 2) + kSquareVertices + "4 0 1 2 3\n3 0 1 -1\n",
                  {"vertex index -1 is out of range"});
  expectLoadError("ply_short_face", "short_face.ply", asciiPlyHeader(4, 2) + kSquareVertices + "4 0 1 2 3\n3 0 1\n",
                  {"line 15", "too few values"});
  expectLoadError("ply_two", "two.ply", asciiPlyHeader(4, 1) + kSquareVertices + "2 0 1\n", {"at least 3"});
  // Values OpenMesh's stream cannot hold would silently break every value after them.
  expectLoadError("ply_normal_range", "normal_range.ply",
                  "ply\nformat ascii 1.0\nelement vertex 1\nproperty float x\nproperty float y\nproperty float z\n"
                  "property double nx\nend_header\n0 0 0 1e39\n",
                  {"line 9", "'nx'", "beyond float range"});
  expectLoadError("ply_uchar_range", "uchar_range.ply",
                  "ply\nformat ascii 1.0\nelement vertex 1\nproperty float x\nproperty float y\nproperty float z\n"
                  "property uchar red\nend_header\n0 0 0 300\n",
                  {"'red'", "does not fit type 'uchar'"});

  std::string bytes = cubeBinaryPly();
  const std::size_t header = bytes.find("end_header\n") + 11;
  const float nan = std::numeric_limits<float>::quiet_NaN();
  std::memcpy(bytes.data() + header + 12 * 3 + 4, &nan, 4);
  expectLoadError("ply_nan_binary", "nan_binary.ply", bytes, {"vertex 3", "not finite"});
  bytes = cubeBinaryPly();
  const std::int32_t bad = 8;
  std::memcpy(bytes.data() + header + 8 * 12 + 13 * 5 + 1 + 4, &bad, 4);
  expectLoadError("ply_index_binary", "index_binary.ply", bytes, {"face 5", "vertex index 8 is out of range"});
}

TEST(MeshIoErrors, PlyHeadersOpenMeshWouldMisread) {
  // A comment as the last header line shifts OpenMesh's binary reader by one byte.
  std::string bytes = cubeBinaryPly();
  bytes.insert(bytes.find("end_header\n"), "comment last\n");
  expectLoadError("ply_comment_last", "comment_last.ply", bytes, {"misreads"});
  expectLoadError("ply_int_xyz", "int_xyz.ply",
                  "ply\nformat ascii 1.0\nelement vertex 1\nproperty int x\nproperty int y\nproperty int z\nend_header\n1 2 3\n",
                  {"'x'", "float or double"});
  expectLoadError("ply_no_z", "no_z.ply",
                  "ply\nformat ascii 1.0\nelement vertex 1\nproperty float x\nproperty float y\nend_header\n1 2\n",
                  {"x, y and z"});
  expectLoadError("ply_uint_count", "uint_count.ply",
                  "ply\nformat ascii 1.0\nelement vertex 3\nproperty float x\nproperty float y\nproperty float z\n"
                  "element face 1\nproperty list uint int vertex_indices\nend_header\n0 0 0\n1 0 0\n0 1 0\n3 0 1 2\n",
                  {"list count type 'uint'"});
  expectLoadError("ply_not_ply", "not_ply.ply", "solid nothing\n", {"not a PLY file"});
  expectLoadError("ply_format", "format.ply", "ply\nformat utf8 1.0\nend_header\n", {"unknown PLY format"});
  // OpenMesh's header parser never returns when the version is not a number.
  std::string version = readBytes(meshData("cube_quads.ply"));
  version.replace(version.find("ascii 1.0"), 9, "ascii E.0");
  expectLoadError("ply_version", "version.ply", version, {"header line 2", "malformed format line"});
  // Nor when it is a number beyond a float (the fuzzer's "1" and 40 zeros).
  std::string hugeVersion = readBytes(meshData("cube_quads.ply"));
  hugeVersion.replace(hugeVersion.find("ascii 1.0"), 9, "ascii 1" + std::string(40, '0') + ".0");
  expectLoadError("ply_huge_version", "huge_version.ply", hugeVersion, {"header line 2", "PLY version", "out of range"});
  expectLoadError("ply_format_late", "format_late.ply",
                  "ply\ncomment first\nformat ascii 1.0\nelement vertex 1\nproperty float x\nproperty float y\n"
                  "property float z\nend_header\n0 0 0\n",
                  {"header line 3", "right after 'ply'"});
}

TEST(MeshIoErrors, OffMissingNumbers) {
  expectLoadError("off_vertex", "vertex.off", "OFF\n4 2 0\n0 0 0\n1 0\n1 1 0\n0 1 0\n4 0 1 2 3\n3 0 1 3\n",
                  {"line 4", "vertex 1", "expected 3 numbers, found 2"});
  expectLoadError("off_face", "face.off", "OFF\n4 2 0\n" + kSquareVertices + "4 0 1 2 3\n3 0 1\n",
                  {"line 8", "face 1", "declares 3 vertices but lists 2"});
  expectLoadError("off_counts", "counts.off", "OFF\n4 2\n" + kSquareVertices, {"line 2", "three counts"});
  expectLoadError("off_fewer_vertices", "fewer_vertices.off", "OFF\n6 0 0\n" + kSquareVertices,
                  {"truncated", "declares 6 vertices", "has 4"});
  expectLoadError("off_fewer_faces", "fewer_faces.off", "OFF\n4 3 0\n" + kSquareVertices + kSquareFaces,
                  {"truncated", "declares 3 faces", "has 2"});
}

TEST(MeshIoErrors, OffBadValuesAndUnsupportedForms) {
  expectLoadError("off_nan", "nan.off", "OFF\n4 1 0\n0 0 0\n1 nan 0\n1 1 0\n0 1 0\n3 0 1 2\n", {"line 4", "not finite"});
  expectLoadError("off_index", "index.off", "OFF\n4 1 0\n" + kSquareVertices + "3 0 1 9\n",
                  {"line 7", "vertex index 9 is out of range"});
  expectLoadError("off_extra", "extra.off", "OFF\n4 1 0\n" + kSquareVertices + "3 0 1 2 255 0 0\n", {"COFF"});
  expectLoadError("off_comment", "comment.off", "OFF\n# made by hand\n4 1 0\n" + kSquareVertices + "3 0 1 2\n",
                  {"line 2", "comments"});
  expectLoadError("off_one_line", "one_line.off", "OFF 4 1 0\n" + kSquareVertices + "3 0 1 2\n", {"line after 'OFF'"});
  expectLoadError("off_binary", "binary.off", "OFF BINARY\n", {"binary OFF"});
  expectLoadError("off_magic", "magic.off", "PLY\n", {"not an OFF file"});
  expectLoadError("off_trailing", "trailing.off", "OFF\n4 1 0\n" + kSquareVertices + "3 0 1 2\n3 0 2 3\n",
                  {"data after the last face"});
}
