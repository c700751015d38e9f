// The OBJ reader: quads, unused vertices, relative and repeated indices, CRLF and extra
// tokens, and the errors bad indices, non-finite or malformed lines give.

#include <gtest/gtest.h>
#include <sys/stat.h>

#include <vector>

#include "mesh_io_fixtures.h"

namespace fs = std::filesystem;
using posemls::Mesh;
using posemls::Triangle;
using namespace posemls::test::mesh_io_fixtures;

TEST(MeshIo, ObjCubeWithQuadsIsFanTriangulatedInFileOrder) {
  const Mesh mesh = posemls::loadMesh(meshData("cube_quads.obj"));
  expectCube(mesh);
  // Quad (a b c d) becomes (a b c), (a c d).
  EXPECT_EQ(mesh.triangles[0], (Triangle{0, 3, 2}));
  EXPECT_EQ(mesh.triangles[1], (Triangle{0, 2, 1}));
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

// Issue 36: `mtllib` and other side files are never opened (PoseMLS uses no materials):
// a material library that is a FIFO hung `info`; a missing one is no error either.
TEST(MeshIoObj, MaterialLibrariesAreNeverOpened) {
  const fs::path folder = posemls::test::scratchDir("mesh_io_obj_mtllib");
  fs::remove(folder / "fifo.mtl");
  ASSERT_EQ(mkfifo((folder / "fifo.mtl").c_str(), 0600), 0);
  const std::string body = "v 0 0 0\nv 1 0 0\nv 0 1 0\nusemtl skin\nf 1 2 3\n";
  std::ofstream(folder / "fifo.obj") << "mtllib fifo.mtl\n" << body;
  std::ofstream(folder / "missing.obj") << "  mtllib missing.mtl other.mtl\n" << body;
  for (const char* name : {"fifo.obj", "missing.obj"}) {
    SCOPED_TRACE(name);
    const posemls::Mesh mesh = posemls::loadMesh(folder / name);
    EXPECT_EQ(mesh.vertexCount(), 3u);
    EXPECT_EQ(mesh.triangles.size(), 1u);
  }
}
