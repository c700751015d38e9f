// Tests of loadMesh / saveMesh: every reader on small hand-written files, round trips,
// and every error a broken file must give (message names the file and the problem).

#include <gtest/gtest.h>
#include <tiny_gltf.h>

#include <Eigen/Geometry>

#include <array>
#include <cmath>
#include <cstring>
#include <fstream>
#include <random>
#include <sstream>
#include <string>
#include <vector>

#include "posemls/errors.h"
#include "posemls/mesh_io.h"
#include "posemls/mesh_report.h"
#include "test_paths.h"

namespace fs = std::filesystem;
using posemls::Mesh;
using posemls::MeshIoError;
using posemls::Triangle;

namespace {

fs::path meshData(const std::string& name) { return posemls::test::dataDir() / "meshes" / name; }

void writeBytes(const fs::path& path, std::string_view bytes) {
  std::ofstream out(path, std::ios::binary | std::ios::trunc);
  out.write(bytes.data(), static_cast<std::streamsize>(bytes.size()));
  ASSERT_TRUE(out.good()) << path;
}

std::string readBytes(const fs::path& path) {
  std::ifstream in(path, std::ios::binary);
  std::ostringstream text;
  text << in.rdbuf();
  return text.str();
}

/// The message loadMesh throws for `path` (a test failure if it throws nothing or another type).
std::string loadError(const fs::path& path) {
  try {
    posemls::loadMesh(path);
  } catch (const MeshIoError& e) {
    return e.what();
  } catch (const std::exception& e) {
    ADD_FAILURE() << "loadMesh(" << path << ") threw a non-MeshIoError: " << e.what();
    return {};
  }
  ADD_FAILURE() << "loadMesh(" << path << ") did not throw";
  return {};
}

/// Writes `bytes` as scratch/`name` and checks loading it fails naming the file and `problem`.
void expectLoadError(const std::string& scratch, const std::string& name, std::string_view bytes,
                     const std::vector<std::string>& problem) {
  const fs::path path = posemls::test::scratchDir("mesh_io_errors_" + scratch) / name;
  writeBytes(path, bytes);
  const std::string message = loadError(path);
  EXPECT_NE(message.find(name), std::string::npos) << "message does not name the file: " << message;
  for (const auto& part : problem) EXPECT_NE(message.find(part), std::string::npos) << "'" << part << "' not in: " << message;
}

template <typename T>
void append(std::string& bytes, T value, bool bigEndian = false) {
  char raw[sizeof(T)];
  std::memcpy(raw, &value, sizeof(T));
  if (bigEndian) std::reverse(raw, raw + sizeof(T));
  bytes.append(raw, sizeof(T));
}

using Corners = std::array<Eigen::Vector3f, 3>;

std::string binaryStl(const std::vector<Corners>& triangles, std::string header = "binary STL test data") {
  header.resize(80, ' ');
  std::string bytes = header;
  append(bytes, static_cast<std::uint32_t>(triangles.size()));
  for (const auto& t : triangles) {
    const Eigen::Vector3f n = (t[1] - t[0]).cross(t[2] - t[0]).normalized();
    for (int k = 0; k < 3; ++k) append(bytes, n[k]);
    for (const auto& p : t)
      for (int k = 0; k < 3; ++k) append(bytes, p[k]);
    append(bytes, std::uint16_t{0});
  }
  return bytes;
}

const std::vector<Eigen::Vector3f> kCubePositions = {{0, 0, 0}, {1, 0, 0}, {1, 1, 0}, {0, 1, 0},
                                                     {0, 0, 1}, {1, 0, 1}, {1, 1, 1}, {0, 1, 1}};

double signedVolume(const Mesh& mesh) {
  double volume = 0.0;
  for (const auto& t : mesh.triangles)
    volume += mesh.positions[t[0]].cast<double>().dot(
                  mesh.positions[t[1]].cast<double>().cross(mesh.positions[t[2]].cast<double>())) / 6.0;
  return volume;
}

double area(const Mesh& mesh) {
  double total = 0.0;
  for (const auto& t : mesh.triangles)
    total += 0.5 * (mesh.positions[t[1]] - mesh.positions[t[0]]).cast<double>()
                       .cross((mesh.positions[t[2]] - mesh.positions[t[0]]).cast<double>()).norm();
  return total;
}

/// The unit cube of tests/data: file order kept, quads fan-split, closed and outward.
void expectCube(const Mesh& mesh) {
  ASSERT_EQ(mesh.positions, kCubePositions);
  ASSERT_EQ(mesh.faceCount(), 12u);
  EXPECT_NEAR(area(mesh), 6.0, 1e-9);
  EXPECT_NEAR(signedVolume(mesh), 1.0, 1e-9);
  const auto report = posemls::reportMesh(mesh);
  EXPECT_EQ(report.boundaryEdges, 0u);
  EXPECT_EQ(report.nonManifoldEdges, 0u);
  EXPECT_EQ(report.components, 1u);
  EXPECT_EQ(report.degenerateFaces, 0u);
}

/// A glTF model of one node (translated by `translation`) holding one primitive.
tinygltf::Model oneMeshModel(const std::vector<Eigen::Vector3f>& positions, const std::vector<std::uint32_t>* indices,
                             int mode, const std::vector<double>& translation = {}) {
  tinygltf::Model model;
  model.asset.version = "2.0";
  tinygltf::Buffer buffer;
  buffer.data.resize(positions.size() * 12);
  std::memcpy(buffer.data.data(), positions.data(), buffer.data.size());
  const std::size_t indexOffset = buffer.data.size();
  if (indices) {
    buffer.data.resize(indexOffset + indices->size() * 4);
    std::memcpy(buffer.data.data() + indexOffset, indices->data(), indices->size() * 4);
  }
  model.buffers.push_back(buffer);

  tinygltf::BufferView positionView;
  positionView.buffer = 0;
  positionView.byteLength = indexOffset;
  positionView.target = TINYGLTF_TARGET_ARRAY_BUFFER;
  model.bufferViews.push_back(positionView);
  tinygltf::Accessor positionAccessor;
  positionAccessor.bufferView = 0;
  positionAccessor.componentType = TINYGLTF_COMPONENT_TYPE_FLOAT;
  positionAccessor.type = TINYGLTF_TYPE_VEC3;
  positionAccessor.count = positions.size();
  const auto box = posemls::boundingBox(positions);
  positionAccessor.minValues = {box.min.x(), box.min.y(), box.min.z()};
  positionAccessor.maxValues = {box.max.x(), box.max.y(), box.max.z()};
  model.accessors.push_back(positionAccessor);

  tinygltf::Primitive primitive;
  primitive.attributes["POSITION"] = 0;
  primitive.mode = mode;
  if (indices) {
    tinygltf::BufferView indexView;
    indexView.buffer = 0;
    indexView.byteOffset = indexOffset;
    indexView.byteLength = indices->size() * 4;
    indexView.target = TINYGLTF_TARGET_ELEMENT_ARRAY_BUFFER;
    model.bufferViews.push_back(indexView);
    tinygltf::Accessor indexAccessor;
    indexAccessor.bufferView = 1;
    indexAccessor.componentType = TINYGLTF_COMPONENT_TYPE_UNSIGNED_INT;
    indexAccessor.type = TINYGLTF_TYPE_SCALAR;
    indexAccessor.count = indices->size();
    model.accessors.push_back(indexAccessor);
    primitive.indices = 1;
  }
  tinygltf::Mesh mesh;
  mesh.primitives.push_back(primitive);
  model.meshes.push_back(mesh);
  tinygltf::Node node;
  node.mesh = 0;
  node.translation = translation;
  model.nodes.push_back(node);
  tinygltf::Scene scene;
  scene.nodes = {0};
  model.scenes.push_back(scene);
  model.defaultScene = 0;
  return model;
}

void writeGltf(const tinygltf::Model& model, const fs::path& path, bool binary) {
  tinygltf::TinyGLTF writer;
  ASSERT_TRUE(writer.WriteGltfSceneToFile(&model, path.string(), true, true, !binary, binary)) << path;
}

}  // namespace

// ---------------------------------------------------------------------------------------
// Readers

TEST(MeshIo, SupportedExtensions) {
  const auto& extensions = posemls::supportedMeshExtensions();
  for (const char* e : {".obj", ".ply", ".off", ".stl", ".gltf", ".glb"})
    EXPECT_NE(std::find(extensions.begin(), extensions.end(), e), extensions.end()) << e;
}

TEST(MeshIo, ObjCubeWithQuadsIsFanTriangulatedInFileOrder) {
  const Mesh mesh = posemls::loadMesh(meshData("cube_quads.obj"));
  expectCube(mesh);
  // Quad (a b c d) becomes (a b c), (a c d).
  EXPECT_EQ(mesh.triangles[0], (Triangle{0, 3, 2}));
  EXPECT_EQ(mesh.triangles[1], (Triangle{0, 2, 1}));
}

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

TEST(MeshIo, ExtensionIsCaseInsensitive) {
  const fs::path path = posemls::test::scratchDir("mesh_io_case") / "CUBE.OBJ";
  fs::copy_file(meshData("cube_quads.obj"), path);
  expectCube(posemls::loadMesh(path));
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

TEST(MeshIo, GltfWithEmbeddedBufferAppliesComposedNodeTransforms) {
  // Scene nodes: "parent" (translate 10,0,0) > "child" (rotate 90 deg about z, scale 2)
  // holding the unit square, and "matrix" (translate 0,5,0) holding a non-indexed
  // triangle. A points primitive is skipped; node 3 is outside the scene.
  const Mesh mesh = posemls::loadMesh(meshData("square_and_triangle.gltf"));
  const std::vector<Eigen::Vector3f> expected = {{10, 0, 0}, {10, 2, 0}, {8, 2, 0}, {8, 0, 0},
                                                 {0, 5, 1},  {1, 5, 1},  {0, 6, 1}};
  ASSERT_EQ(mesh.vertexCount(), expected.size());
  for (std::size_t v = 0; v < expected.size(); ++v)
    EXPECT_LT((mesh.positions[v] - expected[v]).norm(), 1e-5f)
        << "vertex " << v << ": " << mesh.positions[v].transpose();
  EXPECT_EQ(mesh.triangles, (std::vector<Triangle>{{0, 1, 2}, {0, 2, 3}, {4, 5, 6}}));
}

TEST(MeshIo, GlbWrittenByTinygltfLoads) {
  const std::vector<Eigen::Vector3f> tetrahedron = {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {0, 0, 1}, {7, 7, 7}};
  const std::vector<std::uint32_t> indices = {0, 2, 1, 0, 1, 3, 0, 3, 2, 1, 2, 3};
  const fs::path path = posemls::test::scratchDir("mesh_io_glb") / "tetrahedron.glb";
  writeGltf(oneMeshModel(tetrahedron, &indices, TINYGLTF_MODE_TRIANGLES, {1, 2, 3}), path, true);
  ASSERT_EQ(readBytes(path).substr(0, 4), "glTF");
  const Mesh mesh = posemls::loadMesh(path);
  ASSERT_EQ(mesh.vertexCount(), 5u);  // vertex 4 is in the accessor but no index uses it: kept
  for (std::size_t v = 0; v < tetrahedron.size(); ++v)
    EXPECT_EQ(mesh.positions[v], tetrahedron[v] + Eigen::Vector3f(1, 2, 3)) << v;
  ASSERT_EQ(mesh.faceCount(), 4u);
  for (std::size_t f = 0; f < 4; ++f)
    EXPECT_EQ(mesh.triangles[f], (Triangle{indices[3 * f], indices[3 * f + 1], indices[3 * f + 2]}));
  const auto report = posemls::reportMesh(mesh);
  EXPECT_EQ(report.boundaryEdges, 0u);
  EXPECT_EQ(report.unusedVertices, 1u);
}

TEST(MeshIo, GltfTriangleStripAndFanAreTriangulated) {
  const std::vector<Eigen::Vector3f> points = {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {1, 1, 0}, {0, 2, 0}};
  const fs::path folder = posemls::test::scratchDir("mesh_io_gltf_modes");
  writeGltf(oneMeshModel(points, nullptr, TINYGLTF_MODE_TRIANGLE_STRIP), folder / "strip.gltf", false);
  const Mesh strip = posemls::loadMesh(folder / "strip.gltf");
  // Strip triangle i is (i, i + 1 + i % 2, i + 2 - i % 2): every other one flipped.
  EXPECT_EQ(strip.triangles, (std::vector<Triangle>{{0, 1, 2}, {1, 3, 2}, {2, 3, 4}}));
  writeGltf(oneMeshModel(points, nullptr, TINYGLTF_MODE_TRIANGLE_FAN), folder / "fan.gltf", false);
  const Mesh fan = posemls::loadMesh(folder / "fan.gltf");
  EXPECT_EQ(fan.triangles, (std::vector<Triangle>{{1, 2, 0}, {2, 3, 0}, {3, 4, 0}}));
}

TEST(MeshIo, UnusedVertexIsKeptInPlace) {
  const Mesh mesh = posemls::loadMesh(meshData("unused_vertex.obj"));
  ASSERT_EQ(mesh.vertexCount(), 5u);
  EXPECT_EQ(mesh.positions[2], Eigen::Vector3f(9, 9, 9));
  EXPECT_EQ(mesh.triangles, (std::vector<Triangle>{{0, 1, 3}, {0, 3, 4}}));
  EXPECT_EQ(posemls::reportMesh(mesh).unusedVertices, 1u);
}

TEST(MeshIo, ObjNegativeIndicesAreRelativeToTheVerticesSoFar) {
  const fs::path path = posemls::test::scratchDir("mesh_io_obj_relative") / "relative.obj";
  writeBytes(path, "v 0 0 0\nv 1 0 0\nv 0 1 0\nf -3 -2 -1\nv 1 1 0\nf -3 -1 -2\nf 1/1/1 2//2 4\n");
  const Mesh mesh = posemls::loadMesh(path);
  EXPECT_EQ(mesh.vertexCount(), 4u);
  EXPECT_EQ(mesh.triangles, (std::vector<Triangle>{{0, 1, 2}, {1, 3, 2}, {0, 1, 3}}));
}

TEST(MeshIo, ObjFaceWithRepeatedIndicesIsDeduplicatedByOpenMesh) {
  // OpenMesh's OBJ reader removes repeated indices from a face and drops the face when
  // fewer than three remain; the vertex count is unaffected.
  const fs::path path = posemls::test::scratchDir("mesh_io_obj_repeat") / "repeat.obj";
  writeBytes(path, "v 0 0 0\nv 1 0 0\nv 0 1 0\nv 1 1 0\nf 1 1 2\nf 1 2 1 3\nf 2 4 3\n");
  const Mesh mesh = posemls::loadMesh(path);
  EXPECT_EQ(mesh.vertexCount(), 4u);
  EXPECT_EQ(mesh.triangles, (std::vector<Triangle>{{0, 1, 2}, {1, 3, 2}}));
}

TEST(MeshIo, WindowsLineEndingsAndExtraTokensAreAccepted) {
  const fs::path path = posemls::test::scratchDir("mesh_io_crlf") / "crlf.obj";
  writeBytes(path, "# comment\r\nv 0 0 0 1 0 0\r\nv 1 0 0\r\nv 0 1 0\r\nvt 0 0\r\nvn 0 0 1\r\ns off\r\nf 1/1/1 2/1/1 3/1/1\r\n");
  const Mesh mesh = posemls::loadMesh(path);
  EXPECT_EQ(mesh.vertexCount(), 3u);
  EXPECT_EQ(mesh.triangles, (std::vector<Triangle>{{0, 1, 2}}));
}

// ---------------------------------------------------------------------------------------
// Round trips and writers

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
  for (const char* source : {"cube_quads.obj", "cube_quads.ply", "cube_quads.off", "cube_ascii.stl",
                             "square_and_triangle.gltf", "unused_vertex.obj"}) {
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

// ---------------------------------------------------------------------------------------
// Errors: each names the file and the problem.

TEST(MeshIoErrors, MissingFile) {
  const fs::path path = posemls::test::scratchDir("mesh_io_errors_missing") / "nothing_here.obj";
  const std::string message = loadError(path);
  EXPECT_NE(message.find("nothing_here.obj"), std::string::npos) << message;
  EXPECT_NE(message.find("not found"), std::string::npos) << message;
}

TEST(MeshIoErrors, FolderIsNotAMesh) {
  const fs::path path = posemls::test::scratchDir("mesh_io_errors_folder") / "folder.obj";
  fs::create_directories(path);
  EXPECT_NE(loadError(path).find("not a regular file"), std::string::npos);
}

TEST(MeshIoErrors, UnknownExtension) {
  expectLoadError("extension", "cube.xyz", "v 0 0 0\n", {"unknown extension '.xyz'", ".obj"});
  expectLoadError("extension", "no_extension", "v 0 0 0\n", {"unknown extension"});
}

TEST(MeshIoErrors, EmptyMeshes) {
  expectLoadError("empty", "empty.obj", "", {"no vertices"});
  expectLoadError("empty", "comments.obj", "# nothing\n\ng group\n", {"no vertices"});
  expectLoadError("empty", "empty.ply", "ply\nformat ascii 1.0\nelement vertex 0\nproperty float x\nproperty float y\n"
                  "property float z\nend_header\n", {"no vertices"});
  expectLoadError("empty", "empty.off", "OFF\n0 0 0\n", {"no vertices"});
  expectLoadError("empty", "empty.stl", binaryStl({}), {"no vertices"});
  expectLoadError("empty", "empty_ascii.stl", "solid empty\nendsolid empty\n", {"no vertices"});
}

TEST(MeshIoErrors, ObjFaceIndexZeroOrBeyondTheEnd) {
  expectLoadError("obj_zero", "zero.obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 0 1 2\n", {"line 4", "vertex index 0"});
  expectLoadError("obj_beyond", "beyond.obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\nf 1 2 9\n",
                  {"line 5", "vertex index 9 is out of range", "3 vertices"});
  expectLoadError("obj_relative", "relative.obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\nf -4 -2 -1\n",
                  {"line 4", "relative vertex index -4"});
}

TEST(MeshIoErrors, ObjNonFiniteCoordinates) {
  // OpenMesh's reader silently skips such vertex lines, which shifts every later index.
  expectLoadError("obj_nan", "nan.obj", "v 0 0 0\nv 1 nan 0\nv 0 1 0\nf 1 2 3\n", {"line 2", "'nan'", "not finite"});
  expectLoadError("obj_inf", "inf.obj", "v 0 0 -inf\nv 1 0 0\nv 0 1 0\n", {"line 1", "not finite"});
  expectLoadError("obj_big", "big.obj", "v 0 0 0\nv 1e39 0 0\n", {"line 2", "not finite"});
  expectLoadError("obj_huge", "huge.obj", "v 0 0 0\nv 1e999 0 0\n", {"line 2", "not finite"});
}

TEST(MeshIoErrors, ObjMalformedLines) {
  expectLoadError("obj_short", "short.obj", "v 0 0 0\nv 1 2\n", {"line 2", "three coordinates"});
  expectLoadError("obj_word", "word.obj", "v 0 0 0\nv 1 abc 0\n", {"line 2", "malformed coordinate 'abc'"});
  expectLoadError("obj_comma", "comma.obj", "v 0 0 0\nv 1,5 0 0\n", {"line 2", "malformed coordinate"});
  expectLoadError("obj_face", "face.obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 x\n", {"line 4", "malformed face vertex 'x'"});
  expectLoadError("obj_two", "two.obj", "v 0 0 0\nv 1 0 0\nf 1 2\n", {"line 3", "at least three vertices"});
  expectLoadError("obj_vt", "vt.obj", "v 0 0 0\nvt 0.5\n", {"line 2", "texture coordinate"});
}

namespace {

std::string asciiPlyHeader(std::size_t vertices, std::size_t faces) {
  return "ply\nformat ascii 1.0\nelement vertex " + std::to_string(vertices) +
         "\nproperty float x\nproperty float y\nproperty float z\nelement face " + std::to_string(faces) +
         "\nproperty list uchar int vertex_indices\nend_header\n";
}

const std::string kSquareVertices = "0 0 0\n1 0 0\n1 1 0\n0 1 0\n";
const std::string kSquareFaces = "4 0 1 2 3\n3 0 1 3\n";

std::string cubeBinaryPly() {
  // A folder per test: ctest runs tests in parallel processes, and scratchDir empties its folder.
  const std::string test = ::testing::UnitTest::GetInstance()->current_test_info()->name();
  const fs::path path = posemls::test::scratchDir("mesh_io_cube_binary_" + test) / "cube.ply";
  posemls::saveMesh(posemls::loadMesh(meshData("cube_quads.obj")), path);
  return readBytes(path);
}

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
  expectLoadError("off_index", "index.off", "OFF\n4 1 0\n" + kSquareVertices + "3 0 1 9\n", {"line 7", "vertex index 9 is out of range"});
  expectLoadError("off_extra", "extra.off", "OFF\n4 1 0\n" + kSquareVertices + "3 0 1 2 255 0 0\n", {"COFF"});
  expectLoadError("off_comment", "comment.off", "OFF\n# made by hand\n4 1 0\n" + kSquareVertices + "3 0 1 2\n", {"line 2", "comments"});
  expectLoadError("off_one_line", "one_line.off", "OFF 4 1 0\n" + kSquareVertices + "3 0 1 2\n", {"line after 'OFF'"});
  expectLoadError("off_binary", "binary.off", "OFF BINARY\n", {"binary OFF"});
  expectLoadError("off_magic", "magic.off", "PLY\n", {"not an OFF file"});
  expectLoadError("off_trailing", "trailing.off", "OFF\n4 1 0\n" + kSquareVertices + "3 0 1 2\n3 0 2 3\n", {"data after the last face"});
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

namespace {

std::string minimalGltf(const std::string& primitive, const std::string& accessors, const std::string& bufferBase64,
                        std::size_t bufferLength, const std::string& node = R"({"mesh":0})") {
  return R"({"asset":{"version":"2.0"},"scene":0,"scenes":[{"nodes":[0]}],"nodes":[)" + node + "],"
         R"("meshes":[{"primitives":[)" + primitive + R"(]}],)"
         R"("buffers":[{"byteLength":)" + std::to_string(bufferLength) +
         R"(,"uri":"data:application/octet-stream;base64,)" + bufferBase64 + R"("}],)"
         R"("bufferViews":[{"buffer":0,"byteOffset":0,"byteLength":)" + std::to_string(bufferLength) + R"(}],)"
         R"("accessors":[)" + accessors + "]}";
}

// 36 bytes: the float triangle (0,0,0) (1,0,0) (0,1,0).
const std::string kTriangleBase64 = "AAAAAAAAAAAAAAAAAACAPwAAAAAAAAAAAAAAAAAAgD8AAAAA";
const std::string kTriangleAccessor = R"({"bufferView":0,"componentType":5126,"count":3,"type":"VEC3"})";

}  // namespace

TEST(MeshIoErrors, GltfBrokenFiles) {
  // The well-formed base first, so the broken variants below fail for their own reason.
  const fs::path good = posemls::test::scratchDir("mesh_io_gltf_good") / "triangle.gltf";
  writeBytes(good, minimalGltf(R"({"attributes":{"POSITION":0}})", kTriangleAccessor, kTriangleBase64, 36));
  EXPECT_EQ(posemls::loadMesh(good).triangles, (std::vector<Triangle>{{0, 1, 2}}));

  expectLoadError("gltf_json", "broken.gltf", R"({"asset":{"version":"2.0"},)", {"not a valid glTF"});
  expectLoadError("gltf_points", "points.gltf",
                  minimalGltf(R"({"attributes":{"POSITION":0},"mode":0})", kTriangleAccessor, kTriangleBase64, 36),
                  {"no triangle primitives", "1 point or line primitives were skipped"});
  expectLoadError("gltf_past_buffer", "past_buffer.gltf",
                  minimalGltf(R"({"attributes":{"POSITION":0}})",
                              R"({"bufferView":0,"componentType":5126,"count":4,"type":"VEC3"})", kTriangleBase64, 36),
                  {"mesh 0 primitive 0 POSITION", "reach past the end"});
  expectLoadError("gltf_index", "index.gltf",
                  minimalGltf(R"({"attributes":{"POSITION":0},"indices":1})",
                              kTriangleAccessor + R"(,{"bufferView":0,"byteOffset":12,"componentType":5121,"count":3,"type":"SCALAR"})",
                              kTriangleBase64, 36),
                  {"index 128 is out of range"});
  expectLoadError("gltf_int_positions", "int_positions.gltf",
                  minimalGltf(R"({"attributes":{"POSITION":0}})",
                              R"({"bufferView":0,"componentType":5125,"count":3,"type":"VEC3"})", kTriangleBase64, 36),
                  {"float VEC3"});
  expectLoadError("gltf_empty", "empty.gltf",
                  minimalGltf(R"({"attributes":{"POSITION":0}})",
                              R"({"bufferView":0,"componentType":5126,"count":0,"type":"VEC3"})", kTriangleBase64, 36),
                  {"no vertices"});
  expectLoadError("gltf_no_mesh", "no_mesh.gltf", R"({"asset":{"version":"2.0"},"scenes":[{"nodes":[0]}],"nodes":[{}]})",
                  {"no triangle primitives"});
  expectLoadError("gltf_nan", "nan.gltf",
                  minimalGltf(R"({"attributes":{"POSITION":0}})", kTriangleAccessor, kTriangleBase64, 36,
                              R"({"mesh":0,"scale":[1e300,1,1]})"),
                  {"non-finite"});

  // A GLB cut short.
  const fs::path folder = posemls::test::scratchDir("mesh_io_glb_cut");
  const std::vector<Eigen::Vector3f> triangle = {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}};
  writeGltf(oneMeshModel(triangle, nullptr, TINYGLTF_MODE_TRIANGLES), folder / "whole.glb", true);
  const std::string glb = readBytes(folder / "whole.glb");
  expectLoadError("glb_cut", "cut.glb", glb.substr(0, glb.size() - 10), {"not a valid GLB"});
}

TEST(MeshIoErrors, NeverCrashesOnCutOrCorruptedFiles) {
  // Every prefix, and random byte changes (fixed seed), of every kind of test file either
  // loads or throws MeshIoError; nothing else escapes.
  std::vector<std::pair<std::string, std::string>> files;
  for (const char* name : {"cube_quads.obj", "cube_quads.ply", "cube_quads.off", "cube_ascii.stl", "square_and_triangle.gltf"})
    files.emplace_back(fs::path(name).extension().string(), readBytes(meshData(name)));
  files.emplace_back(".ply", cubeBinaryPly());
  const Mesh cube = posemls::loadMesh(meshData("cube_quads.obj"));
  std::vector<Corners> corners;
  for (const auto& t : cube.triangles) corners.push_back({cube.positions[t[0]], cube.positions[t[1]], cube.positions[t[2]]});
  files.emplace_back(".stl", binaryStl(corners));
  const fs::path folder = posemls::test::scratchDir("mesh_io_fuzz");
  writeGltf(oneMeshModel(cube.positions, nullptr, TINYGLTF_MODE_TRIANGLES), folder / "cube.glb", true);
  files.emplace_back(".glb", readBytes(folder / "cube.glb"));

  std::mt19937 random(7);
  std::size_t cases = 0;
  auto loadsOrThrowsMeshIoError = [&](const std::string& extension, const std::string& bytes, const std::string& what) {
    // A fresh name each time: truncating a file in place is slow on some file systems.
    const fs::path path = folder / ("case" + std::to_string(cases++) + extension);
    writeBytes(path, bytes);
    try {
      posemls::loadMesh(path);
    } catch (const MeshIoError&) {
    } catch (const std::exception& e) {
      ADD_FAILURE() << what << ": " << e.what();
    }
    fs::remove(path);
  };
  for (const auto& [extension, bytes] : files) {
    for (std::size_t size = 0; size < bytes.size(); ++size)
      loadsOrThrowsMeshIoError(extension, bytes.substr(0, size), extension + " cut at " + std::to_string(size));
    for (int round = 0; round < 200; ++round) {
      std::string changed = bytes;
      const int edits = 1 + static_cast<int>(random() % 4);
      for (int k = 0; k < edits; ++k) {
        const char pool[] = "0123456789 -.\n/eEnaif#x\0\xff";
        changed[random() % changed.size()] = (random() % 2) ? pool[random() % (sizeof pool - 1)] : static_cast<char>(random());
      }
      loadsOrThrowsMeshIoError(extension, changed, extension + " changed, round " + std::to_string(round));
    }
  }
}
