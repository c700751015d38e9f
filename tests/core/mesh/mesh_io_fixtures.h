#pragma once
// Helpers the mesh_io tests share: test-data paths, byte files, load-error checks, and the
// cube, binary PLY / STL and glTF builders several readers and the fuzz test use.

#include <gtest/gtest.h>
#include <tiny_gltf.h>

#include <Eigen/Geometry>

#include <algorithm>
#include <array>
#include <cstdint>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <string_view>
#include <vector>

#include "posemls/base/errors.h"
#include "posemls/mesh/mesh_io.h"
#include "posemls/mesh/mesh_report.h"
#include "test_paths.h"

namespace posemls::test::mesh_io_fixtures {

inline std::filesystem::path meshData(const std::string& name) { return posemls::test::dataDir() / "meshes" / name; }

inline void writeBytes(const std::filesystem::path& path, std::string_view bytes) {
  std::ofstream out(path, std::ios::binary | std::ios::trunc);
  out.write(bytes.data(), static_cast<std::streamsize>(bytes.size()));
  ASSERT_TRUE(out.good()) << path;
}

inline std::string readBytes(const std::filesystem::path& path) {
  std::ifstream in(path, std::ios::binary);
  std::ostringstream text;
  text << in.rdbuf();
  return text.str();
}

/// The message loadMesh throws for `path` (a test failure if it throws nothing or another type).
inline std::string loadError(const std::filesystem::path& path) {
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
inline void expectLoadError(const std::string& scratch, const std::string& name, std::string_view bytes,
                            const std::vector<std::string>& problem) {
  const std::filesystem::path path = posemls::test::scratchDir("mesh_io_errors_" + scratch) / name;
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

inline std::string binaryStl(const std::vector<Corners>& triangles, std::string header = "binary STL test data") {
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

inline const std::vector<Eigen::Vector3f> kCubePositions = {{0, 0, 0}, {1, 0, 0}, {1, 1, 0}, {0, 1, 0},
                                                            {0, 0, 1}, {1, 0, 1}, {1, 1, 1}, {0, 1, 1}};

inline double signedVolume(const Mesh& mesh) {
  double volume = 0.0;
  for (const auto& t : mesh.triangles)
    volume +=
        mesh.positions[t[0]].cast<double>().dot(mesh.positions[t[1]].cast<double>().cross(mesh.positions[t[2]].cast<double>())) /
        6.0;
  return volume;
}

inline double area(const Mesh& mesh) {
  double total = 0.0;
  for (const auto& t : mesh.triangles)
    total += 0.5 * (mesh.positions[t[1]] - mesh.positions[t[0]])
                       .cast<double>()
                       .cross((mesh.positions[t[2]] - mesh.positions[t[0]]).cast<double>())
                       .norm();
  return total;
}

/// The unit cube of tests/data: file order kept, quads fan-split, closed and outward.
inline void expectCube(const Mesh& mesh) {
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
inline tinygltf::Model oneMeshModel(const std::vector<Eigen::Vector3f>& positions, const std::vector<std::uint32_t>* indices,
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

inline void writeGltf(const tinygltf::Model& model, const std::filesystem::path& path, bool binary) {
  tinygltf::TinyGLTF writer;
  ASSERT_TRUE(writer.WriteGltfSceneToFile(&model, path.string(), true, true, !binary, binary)) << path;
}

/// The unit cube of tests/data saved by saveMesh as binary little-endian PLY, as bytes.
inline std::string cubeBinaryPly() {
  // A folder per test: ctest runs tests in parallel processes, and scratchDir empties its folder.
  const std::string test = ::testing::UnitTest::GetInstance()->current_test_info()->name();
  const std::filesystem::path path = posemls::test::scratchDir("mesh_io_cube_binary_" + test) / "cube.ply";
  posemls::saveMesh(posemls::loadMesh(meshData("cube_quads.obj")), path);
  return readBytes(path);
}

}  // namespace posemls::test::mesh_io_fixtures
