// saveMesh: OBJ / PLY round trips keep positions bit for bit and order, normals are
// written when given, and save errors name the file.

#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <limits>
#include <random>
#include <string>
#include <vector>

#include "mesh_io_fixtures.h"

namespace fs = std::filesystem;
using posemls::Mesh;
using posemls::MeshIoError;
using namespace posemls::test::mesh_io_fixtures;

namespace {

/// A mesh of `count` vertices with coordinates across many magnitudes (fixed seed).
Mesh randomMesh(std::size_t count) {
  std::mt19937 random(20240611);
  std::uniform_real_distribution<float> unit(-1.0f, 1.0f);
  std::uniform_int_distribution<int> exponent(-30, 30);
  Mesh mesh;
  for (std::size_t v = 0; v < count; ++v) {
    Eigen::Vector3f p;
    for (int k = 0; k < 3; ++k) p[k] = unit(random) * std::pow(10.0f, static_cast<float>(exponent(random)));
    mesh.positions.push_back(p);
  }
  mesh.positions[0] = {std::numeric_limits<float>::max(), std::numeric_limits<float>::lowest(), 0.0f};
  mesh.positions[1] = {std::numeric_limits<float>::min(), std::numeric_limits<float>::denorm_min(), -0.0f};
  mesh.positions[2] = {0.1f, 1.0f / 3.0f, 16777217.0f};
  for (std::uint32_t v = 0; v + 2 < count; v += 2) mesh.triangles.push_back({v, v + 1, v + 2});
  return mesh;
}

void expectSameBits(const Mesh& a, const Mesh& b) {
  ASSERT_EQ(a.vertexCount(), b.vertexCount());
  for (std::size_t v = 0; v < a.vertexCount(); ++v)
    for (int k = 0; k < 3; ++k)
      ASSERT_EQ(std::memcmp(&a.positions[v][k], &b.positions[v][k], sizeof(float)), 0)
          << "vertex " << v << " coordinate " << k << ": " << a.positions[v][k] << " vs " << b.positions[v][k];
  EXPECT_EQ(a.triangles, b.triangles);
}

}  // namespace

TEST(MeshIo, RoundTripKeepsPositionsBitForBitAndOrder) {
  const Mesh mesh = randomMesh(2002);  // the last vertex is in no triangle
  const fs::path folder = posemls::test::scratchDir("mesh_io_round_trip");
  for (const char* name : {"random.obj", "random.ply"}) {
    SCOPED_TRACE(name);
    posemls::saveMesh(mesh, folder / name);
    expectSameBits(posemls::loadMesh(folder / name), mesh);
  }
}

TEST(MeshIo, RoundTripOfEveryTestMesh) {
  const fs::path folder = posemls::test::scratchDir("mesh_io_round_trip_files");
  for (const char* source : {"cube_quads.obj", "cube_quads.ply", "cube_quads.off", "cube_ascii.stl", "square_and_triangle.gltf",
                             "unused_vertex.obj"}) {
    const Mesh mesh = posemls::loadMesh(meshData(source));
    for (const char* extension : {".obj", ".ply"}) {
      SCOPED_TRACE(std::string(source) + " as " + extension);
      const fs::path path = folder / (fs::path(source).stem().string() + extension);
      posemls::saveMesh(mesh, path);
      expectSameBits(posemls::loadMesh(path), mesh);
    }
  }
}

TEST(MeshIo, RoundTripOfSharedArmadillo) {
  const fs::path source = posemls::test::sharedMesh("armadillo_14k.obj");
  if (!fs::exists(source)) GTEST_SKIP() << "shared mesh missing: " << source;
  const Mesh mesh = posemls::loadMesh(source);
  const fs::path folder = posemls::test::scratchDir("mesh_io_round_trip_shared");
  for (const char* name : {"armadillo.obj", "armadillo.ply"}) {
    SCOPED_TRACE(name);
    posemls::saveMesh(mesh, folder / name);
    expectSameBits(posemls::loadMesh(folder / name), mesh);
  }
}

TEST(MeshIo, SavesNormalsWhenGiven) {
  const Mesh cube = posemls::loadMesh(meshData("cube_quads.obj"));
  std::vector<Eigen::Vector3f> normals;
  posemls::computeVertexNormals(cube.positions, cube.triangles, normals);
  const fs::path folder = posemls::test::scratchDir("mesh_io_normals");
  posemls::saveMesh(cube, folder / "cube.obj", &normals);
  posemls::saveMesh(cube, folder / "cube.ply", &normals);

  const std::string obj = readBytes(folder / "cube.obj");
  std::size_t normalLines = 0;
  for (std::size_t at = obj.find("\nvn "); at != std::string::npos; at = obj.find("\nvn ", at + 1)) ++normalLines;
  EXPECT_EQ(normalLines, 8u);
  EXPECT_NE(obj.find("f 1//1 "), std::string::npos);
  const std::string ply = readBytes(folder / "cube.ply");
  EXPECT_NE(ply.find("property float nx\nproperty float ny\nproperty float nz\n"), std::string::npos);
  const std::size_t header = ply.find("end_header\n") + 11;
  EXPECT_EQ(ply.size() - header, 8u * 24u + 12u * 13u);
  for (const char* name : {"cube.obj", "cube.ply"}) expectSameBits(posemls::loadMesh(folder / name), cube);
}

TEST(MeshIo, SaveErrorsNameTheFile) {
  const Mesh cube = posemls::loadMesh(meshData("cube_quads.obj"));
  const fs::path folder = posemls::test::scratchDir("mesh_io_save_errors");
  try {
    posemls::saveMesh(cube, folder / "cube.stl");
    ADD_FAILURE() << "saving .stl did not throw";
  } catch (const MeshIoError& e) {
    EXPECT_NE(std::string(e.what()).find("cube.stl"), std::string::npos) << e.what();
  }
  const std::vector<Eigen::Vector3f> tooFew(3, Eigen::Vector3f::UnitZ());
  try {
    posemls::saveMesh(cube, folder / "normals.obj", &tooFew);
    ADD_FAILURE() << "mismatched normals did not throw";
  } catch (const MeshIoError& e) {
    EXPECT_NE(std::string(e.what()).find("normals.obj"), std::string::npos) << e.what();
  }
  try {
    posemls::saveMesh(cube, folder / "no" / "such" / "folder" / "cube.obj");
    ADD_FAILURE() << "saving into a missing folder did not throw";
  } catch (const MeshIoError& e) {
    EXPECT_NE(std::string(e.what()).find("cannot write '" + (folder / "no" / "such" / "folder" / "cube.obj").string() + "'"),
              std::string::npos)
        << e.what();
  }
  EXPECT_FALSE(fs::exists(folder / "cube.stl"));
}
