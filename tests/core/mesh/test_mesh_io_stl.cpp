// The STL reader (ascii and binary, corners merged into vertices) and the errors truncated
// or broken STL files give.

#include <gtest/gtest.h>

#include <cstring>
#include <limits>
#include <string>
#include <vector>

#include "mesh_io_fixtures.h"

namespace fs = std::filesystem;
using posemls::Mesh;
using namespace posemls::test::mesh_io_fixtures;

TEST(MeshIo, AsciiStlMergesEqualCornersInFirstAppearanceOrder) {
  // STL has no vertex list: OpenMesh's reader merges corners with identical coordinates,
  // numbering vertices by first appearance, and drops triangles that collapse.
  const Mesh mesh = posemls::loadMesh(meshData("cube_ascii.stl"));
  ASSERT_EQ(mesh.vertexCount(), 8u);
  EXPECT_EQ(mesh.faceCount(), 12u);
  EXPECT_EQ(mesh.positions[0], Eigen::Vector3f(0, 0, 0));
  EXPECT_EQ(mesh.positions[1], Eigen::Vector3f(0, 1, 0));
  EXPECT_NEAR(area(mesh), 6.0, 1e-9);
  EXPECT_NEAR(signedVolume(mesh), 1.0, 1e-9);
  const auto report = posemls::reportMesh(mesh);
  EXPECT_EQ(report.boundaryEdges, 0u);
  EXPECT_EQ(report.components, 1u);
}

TEST(MeshIo, BinaryStlLoads) {
  const Mesh cube = posemls::loadMesh(meshData("cube_quads.obj"));
  std::vector<Corners> triangles;
  for (const auto& t : cube.triangles) triangles.push_back({cube.positions[t[0]], cube.positions[t[1]], cube.positions[t[2]]});
  const fs::path folder = posemls::test::scratchDir("mesh_io_binary_stl");
  // A header starting with "solid" must not make it ascii: the size decides.
  for (const std::string header : {"binary STL test data", "solid but binary"}) {
    SCOPED_TRACE(header);
    writeBytes(folder / "cube.stl", binaryStl(triangles, header));
    const Mesh mesh = posemls::loadMesh(folder / "cube.stl");
    EXPECT_EQ(mesh.vertexCount(), 8u);
    EXPECT_EQ(mesh.faceCount(), 12u);
    EXPECT_NEAR(signedVolume(mesh), 1.0, 1e-9);
    EXPECT_EQ(posemls::reportMesh(mesh).boundaryEdges, 0u);
  }
}

TEST(MeshIoErrors, StlTruncatedOrBroken) {
  const std::vector<Corners> triangles = {{Eigen::Vector3f(0, 0, 0), Eigen::Vector3f(1, 0, 0), Eigen::Vector3f(0, 1, 0)},
                                          {Eigen::Vector3f(1, 0, 0), Eigen::Vector3f(1, 1, 0), Eigen::Vector3f(0, 1, 0)}};
  const std::string binary = binaryStl(triangles);
  expectLoadError("stl_truncated", "truncated.stl", binary.substr(0, binary.size() - 20),
                  {"truncated", "declares 2 triangles (184 bytes)", "164 bytes"});
  expectLoadError("stl_short", "short.stl", binary.substr(0, 40), {"too short"});
  std::string nan = binary;
  const float value = std::numeric_limits<float>::quiet_NaN();
  std::memcpy(nan.data() + 84 + 50 + 12 + 4, &value, 4);
  expectLoadError("stl_nan", "nan.stl", nan, {"triangle 1", "non-finite"});

  const std::string ascii = readBytes(meshData("cube_ascii.stl"));
  expectLoadError("stl_ascii_truncated", "ascii_truncated.stl", ascii.substr(0, ascii.size() / 2), {"truncated"});
  expectLoadError("stl_ascii_no_end", "ascii_no_end.stl", ascii.substr(0, ascii.find("endsolid")), {"truncated", "endsolid"});
  std::string word = ascii;
  word.replace(word.find("vertex 1 1 0"), 12, "vertex 1 x 0");
  expectLoadError("stl_ascii_word", "ascii_word.stl", word, {"line 6", "facet 0", "malformed coordinate 'x'"});
  std::string nanAscii = ascii;
  nanAscii.replace(nanAscii.find("vertex 1 1 0"), 12, "vertex 1 nan 0");
  expectLoadError("stl_ascii_nan", "ascii_nan.stl", nanAscii, {"line 6", "not finite"});
  std::string quad = ascii;
  quad.insert(quad.find("    endloop"), "      vertex 2 2 0\n");
  expectLoadError("stl_ascii_quad", "ascii_quad.stl", quad, {"facet 0", "more than three vertices"});
}
