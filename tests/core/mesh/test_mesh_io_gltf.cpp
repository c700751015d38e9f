// glTF / GLB import: node transforms, indexed and non-indexed primitives, strips and fans,
// and the errors broken glTF and GLB files give.

#include <gtest/gtest.h>

#include <sys/stat.h>

#include <cstdint>
#include <string>
#include <vector>

#include "mesh_io_fixtures.h"

namespace fs = std::filesystem;
using posemls::Mesh;
using posemls::Triangle;
using namespace posemls::test::mesh_io_fixtures;

TEST(MeshIo, GltfWithEmbeddedBufferAppliesComposedNodeTransforms) {
  // Scene nodes: "parent" (translate 10,0,0) > "child" (rotate 90 deg about z, scale 2)
  // holding the unit square, and "matrix" (translate 0,5,0) holding a non-indexed
  // triangle. A points primitive is skipped; node 3 is outside the scene.
  const Mesh mesh = posemls::loadMesh(meshData("square_and_triangle.gltf"));
  const std::vector<Eigen::Vector3f> expected = {{10, 0, 0}, {10, 2, 0}, {8, 2, 0}, {8, 0, 0}, {0, 5, 1}, {1, 5, 1}, {0, 6, 1}};
  ASSERT_EQ(mesh.vertexCount(), expected.size());
  for (std::size_t v = 0; v < expected.size(); ++v)
    EXPECT_LT((mesh.positions[v] - expected[v]).norm(), 1e-5f) << "vertex " << v << ": " << mesh.positions[v].transpose();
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

namespace {

std::string minimalGltf(const std::string& primitive, const std::string& accessors, const std::string& bufferBase64,
                        std::size_t bufferLength, const std::string& node = R"({"mesh":0})") {
  return R"({"asset":{"version":"2.0"},"scene":0,"scenes":[{"nodes":[0]}],"nodes":[)" + node +
         "],"
         R"("meshes":[{"primitives":[)" +
         primitive +
         R"(]}],)"
         R"("buffers":[{"byteLength":)" +
         std::to_string(bufferLength) + R"(,"uri":"data:application/octet-stream;base64,)" + bufferBase64 +
         R"("}],)"
         R"("bufferViews":[{"buffer":0,"byteOffset":0,"byteLength":)" +
         std::to_string(bufferLength) +
         R"(}],)"
         R"("accessors":[)" +
         accessors + "]}";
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
  expectLoadError(
      "gltf_index", "index.gltf",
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

// Issue 36: node graphs that are not trees. A chain 100,000 deep overflowed the stack
// (SIGSEGV); 40 nodes each listing the next twice (2^40 paths) ran forever. The walk has
// no recursion, visits each node once, and names the node at fault.
TEST(MeshIoErrors, GltfNodeGraphsThatAreNotTreesAreRefusedQuickly) {
  const auto chain = [](std::size_t depth) {
    std::string nodes = R"({"mesh":0,"children":[1]})";
    for (std::size_t n = 1; n < depth; ++n) nodes += ",{\"children\":[" + (n + 1 < depth ? std::to_string(n + 1) : "") + "]}";
    return nodes;
  };
  expectLoadError("gltf_deep", "deep.gltf", minimalGltf(R"({"attributes":{"POSITION":0}})", kTriangleAccessor, kTriangleBase64, 36, chain(100000)),
                  {"more than 1000 levels deep in the scene"});
  // Each node lists the next twice: a DAG of 2^40 paths.
  std::string dag = R"({"mesh":0,"children":[1,1]})";
  for (int n = 1; n < 40; ++n) dag += ",{\"children\":[" + (n + 1 < 40 ? std::to_string(n + 1) + "," + std::to_string(n + 1) : "") + "]}";
  expectLoadError("gltf_dag", "dag.gltf", minimalGltf(R"({"attributes":{"POSITION":0}})", kTriangleAccessor, kTriangleBase64, 36, dag),
                  {"node 0 lists child 1 twice: glTF nodes form a tree"});
  // The root listed again as a child further down: a cycle through the root.
  expectLoadError("gltf_root_cycle", "root_cycle.gltf",
                  minimalGltf(R"({"attributes":{"POSITION":0}})", kTriangleAccessor, kTriangleBase64, 36,
                              R"({"mesh":0,"children":[1]},{"children":[2]},{"children":[0]})"),
                  {"the scene lists node 0 as a root, but it is a child of 2"});
  // A cycle away from the scene's tree does not matter (those nodes are not drawn), but
  // a node reached from two parents does.
  expectLoadError("gltf_two_parents", "two_parents.gltf",
                  minimalGltf(R"({"attributes":{"POSITION":0}})", kTriangleAccessor, kTriangleBase64, 36,
                              R"({"mesh":0,"children":[1,2]},{"children":[2]},{})"),
                  {"node 2 is a child of both 0 and 1"});
  // 1,000 deep is accepted (the limit, documented in docs/ERRORS.md and mesh/gltf_model.h).
  const fs::path folder = posemls::test::scratchDir("mesh_io_gltf_depth");
  std::ofstream(folder / "thousand.gltf")
      << minimalGltf(R"({"attributes":{"POSITION":0}})", kTriangleAccessor, kTriangleBase64, 36, chain(1000));
  EXPECT_EQ(posemls::loadMesh(folder / "thousand.gltf").vertexCount(), 3u);
}

// Issue 36: external URIs resolve only to regular files in the glTF's folder or below; a
// buffer URI of `../outside.bin` was read (its bytes would have become positions); a
// FIFO hung. Images are never opened (PoseMLS uses none): an image URI naming a FIFO loads.
TEST(MeshIoErrors, GltfExternalFilesStayInTheFilesFolderAndImagesAreNotOpened) {
  const fs::path root = posemls::test::scratchDir("mesh_io_gltf_uris");
  const fs::path folder = root / "model";
  fs::create_directories(folder / "buffers");
  // The triangle's 36 bytes as a file, outside and inside the folder.
  std::string triangle(36, '\0');
  const float corners[9] = {0, 0, 0, 1, 0, 0, 0, 1, 0};
  std::memcpy(triangle.data(), corners, 36);
  for (const fs::path& p : {root / "outside.bin", folder / "buffers" / "inside.bin"}) std::ofstream(p, std::ios::binary) << triangle;
  const auto withUri = [&](const std::string& uri, const std::string& extra = "") {
    std::string text = minimalGltf(R"({"attributes":{"POSITION":0}})", kTriangleAccessor, "", 36);
    const std::string data = "data:application/octet-stream;base64,";
    text.replace(text.find(data), data.size(), uri);
    if (!extra.empty()) text.insert(text.size() - 1, "," + extra);
    return text;
  };
  std::ofstream(folder / "inside.gltf") << withUri("buffers/inside.bin");
  EXPECT_EQ(posemls::loadMesh(folder / "inside.gltf").vertexCount(), 3u) << "a buffer below the folder is read";
  expectLoadError("gltf_uri_parent", "parent.gltf", withUri("../../mesh_io_gltf_uris/outside.bin"), {"is outside the glTF's folder"});
  fs::remove(folder / "link.bin");
  fs::create_symlink(root / "outside.bin", folder / "link.bin");
  std::ofstream(folder / "link.gltf") << withUri("link.bin");
  try {
    posemls::loadMesh(folder / "link.gltf");
    ADD_FAILURE() << "a symlink out of the folder was followed";
  } catch (const posemls::MeshIoError& e) {
    EXPECT_NE(std::string(e.what()).find("is outside the glTF's folder"), std::string::npos) << e.what();
  }
  fs::remove(folder / "fifo.bin");
  ASSERT_EQ(mkfifo((folder / "fifo.bin").c_str(), 0600), 0);
  std::ofstream(folder / "fifo.gltf") << withUri("fifo.bin");
  try {
    posemls::loadMesh(folder / "fifo.gltf");
    ADD_FAILURE() << "a FIFO was accepted";
  } catch (const posemls::MeshIoError& e) {
    EXPECT_NE(std::string(e.what()).find("not a regular file"), std::string::npos) << e.what();
  }
  // An image whose URI is a FIFO: never opened, so no hang and no error.
  std::ofstream(folder / "image.gltf") << withUri("buffers/inside.bin", R"("images":[{"uri":"fifo.bin"}])");
  EXPECT_EQ(posemls::loadMesh(folder / "image.gltf").vertexCount(), 3u);
}
