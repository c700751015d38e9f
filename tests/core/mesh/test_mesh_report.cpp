// Tests of reportMesh / formatReport / reportToJson, on meshes built here and on the
// shared research meshes (whose documented counts are in ../shared/meshes/INDEX.md).

#include <gtest/gtest.h>

#include "test_meshes.h"

#include <chrono>
#include <filesystem>
#include <nlohmann/json.hpp>

#include "posemls/base/errors.h"
#include "posemls/mesh/mesh_io.h"
#include "posemls/mesh/mesh_report.h"
#include "test_paths.h"

using posemls::Mesh;
using posemls::MeshReport;
using posemls::reportMesh;

namespace {

Mesh tetrahedron() { return posemls::test::tetrahedron(); }

/// `mesh` with a copy of itself, moved by `offset`, appended.
Mesh withCopy(const Mesh& mesh, const Eigen::Vector3f& offset) {
  Mesh result = mesh;
  const auto base = static_cast<std::uint32_t>(mesh.positions.size());
  for (const auto& p : mesh.positions) result.positions.push_back(p + offset);
  for (const auto& t : mesh.triangles) result.triangles.push_back({t[0] + base, t[1] + base, t[2] + base});
  return result;
}

}  // namespace

TEST(MeshReport, ClosedTetrahedron) {
  const MeshReport report = reportMesh(tetrahedron());
  EXPECT_EQ(report.vertices, 4u);
  EXPECT_EQ(report.faces, 4u);
  EXPECT_EQ(report.components, 1u);
  EXPECT_EQ(report.boundaryEdges, 0u);
  EXPECT_EQ(report.nonManifoldEdges, 0u);
  EXPECT_EQ(report.degenerateFaces, 0u);
  EXPECT_EQ(report.unusedVertices, 0u);
  EXPECT_EQ(report.bounds.min, Eigen::Vector3f(0, 0, 0));
  EXPECT_EQ(report.bounds.max, Eigen::Vector3f(1, 1, 1));
}

TEST(MeshReport, OpenSurfaceHasBoundaryEdges) {
  Mesh mesh = tetrahedron();
  mesh.triangles.pop_back();  // a hole of three edges
  EXPECT_EQ(reportMesh(mesh).boundaryEdges, 3u);
  mesh.triangles.resize(1);
  EXPECT_EQ(reportMesh(mesh).boundaryEdges, 3u);
  EXPECT_EQ(reportMesh(mesh).unusedVertices, 1u);
}

TEST(MeshReport, ComponentsCountPiecesNotUnusedVertices) {
  Mesh mesh = withCopy(withCopy(tetrahedron(), {5, 0, 0}), {0, 5, 0});
  mesh.positions.push_back({9, 9, 9});  // used by no face: not a component
  const MeshReport report = reportMesh(mesh);
  EXPECT_EQ(report.components, 4u);
  EXPECT_EQ(report.unusedVertices, 1u);
  EXPECT_EQ(report.boundaryEdges, 0u);
  EXPECT_EQ(report.bounds.max, Eigen::Vector3f(9, 9, 9));
  // Two pieces touching at one vertex are one component (faces joined through vertices).
  Mesh touching = tetrahedron();
  touching.positions.push_back({-1, 0, 0});
  touching.positions.push_back({-1, 1, 0});
  touching.triangles.push_back({0, 4, 5});
  EXPECT_EQ(reportMesh(touching).components, 1u);
}

TEST(MeshReport, NonManifoldEdgeHasThreeOrMoreFaces) {
  Mesh mesh;
  mesh.positions = {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {0, -1, 0}, {0, 0, 1}};
  mesh.triangles = {{0, 1, 2}, {1, 0, 3}, {0, 1, 4}};  // three faces on edge 0-1
  const MeshReport report = reportMesh(mesh);
  EXPECT_EQ(report.nonManifoldEdges, 1u);
  EXPECT_EQ(report.boundaryEdges, 6u);
  EXPECT_EQ(report.components, 1u);
}

TEST(MeshReport, DegenerateFaces) {
  Mesh mesh;
  mesh.positions = {{0, 0, 0}, {1, 0, 0}, {2, 0, 0}, {0, 1, 0}, {1, 1e-9f, 0}, {1, 1e-3f, 0}, {0, 0, 0}};
  mesh.triangles = {
      {0, 1, 3},  // a real triangle
      {0, 0, 1},  // repeated index
      {0, 1, 2},  // exactly collinear
      {0, 4, 2},  // height 1e-9 of a 2-long base: below float resolution
      {0, 5, 2},  // thin (1e-3) but real
      {0, 6, 3},  // two corners at the same place
  };
  EXPECT_EQ(reportMesh(mesh).degenerateFaces, 4u);
}

TEST(MeshReport, EmptyMesh) {
  const MeshReport report = reportMesh(Mesh{});
  EXPECT_EQ(report.vertices, 0u);
  EXPECT_EQ(report.components, 0u);
  EXPECT_NE(posemls::formatReport(report).find("bounding box: empty"), std::string::npos);
  EXPECT_TRUE(nlohmann::json::parse(posemls::reportToJson(report))["bounds"].is_null());
}

TEST(MeshReport, IndexOutOfRangeThrowsInsteadOfCrashing) {
  Mesh mesh = tetrahedron();
  mesh.triangles.push_back({0, 1, 4});
  EXPECT_THROW(reportMesh(mesh), posemls::Error);
}

TEST(MeshReport, FormatUsesThousandsSeparators) {
  MeshReport report;
  report.vertices = 43243;
  report.faces = 1234567;
  report.components = 1;
  report.boundaryEdges = 999;
  report.nonManifoldEdges = 1000;
  report.bounds.min = {-0.5f, -1, 0};
  report.bounds.max = {0.5f, 1, 2};
  const std::string text = posemls::formatReport(report);
  EXPECT_NE(text.find("vertices: 43,243\n"), std::string::npos) << text;
  EXPECT_NE(text.find("faces: 1,234,567\n"), std::string::npos) << text;
  EXPECT_NE(text.find("components: 1\n"), std::string::npos) << text;
  EXPECT_NE(text.find("boundary edges: 999\n"), std::string::npos) << text;
  EXPECT_NE(text.find("non-manifold edges: 1,000\n"), std::string::npos) << text;
  EXPECT_NE(text.find("bounding box: [-0.5, -1, 0] .. [0.5, 1, 2]"), std::string::npos) << text;
  EXPECT_NE(text.find("closed: no"), std::string::npos) << text;
}

TEST(MeshReport, JsonHasEveryCountAsANumber) {
  const MeshReport report = reportMesh(withCopy(tetrahedron(), {0.1f, 0, 0}));
  const auto json = nlohmann::json::parse(posemls::reportToJson(report));
  EXPECT_EQ(json["vertices"], 8);
  EXPECT_EQ(json["faces"], 8);
  EXPECT_EQ(json["components"], 2);
  EXPECT_EQ(json["boundaryEdges"], 0);
  EXPECT_EQ(json["nonManifoldEdges"], 0);
  EXPECT_EQ(json["degenerateFaces"], 0);
  EXPECT_EQ(json["unusedVertices"], 0);
  ASSERT_EQ(json["bounds"]["min"].size(), 3u);
  ASSERT_EQ(json["bounds"]["max"].size(), 3u);
  EXPECT_DOUBLE_EQ(json["bounds"]["max"][0].get<double>(), 1.1);  // printed as 1.1, not 1.10000002384
  EXPECT_EQ(json["bounds"]["min"][1], 0.0);
}

TEST(MeshReport, CubeFromFileIsClosed) {
  const MeshReport report = reportMesh(posemls::loadMesh(posemls::test::dataDir() / "meshes" / "cube_quads.obj"));
  EXPECT_EQ(report.faces, 12u);
  EXPECT_EQ(report.boundaryEdges, 0u);
  EXPECT_NE(posemls::formatReport(report).find("closed: yes"), std::string::npos);
}

// ---------------------------------------------------------------------------------------
// The shared meshes: counts documented in ../shared/meshes/INDEX.md.

namespace {

/// A count INDEX.md does not document, so not checked.
constexpr std::size_t kUnchecked = static_cast<std::size_t>(-1);

struct SharedCounts {
  const char* name;
  std::size_t vertices, faces, components, boundaryEdges, unusedVertices;
};

void PrintTo(const SharedCounts& counts, std::ostream* out) { *out << counts.name; }

void expectCount(std::size_t actual, std::size_t expected, const char* what) {
  if (expected != kUnchecked) {
    EXPECT_EQ(actual, expected) << what;
  }
}

class MeshReportShared : public ::testing::TestWithParam<SharedCounts> {};

}  // namespace

TEST_P(MeshReportShared, CountsMatchTheIndex) {
  const SharedCounts& expected = GetParam();
  const auto path = posemls::test::sharedMesh(expected.name);
  if (!std::filesystem::exists(path)) GTEST_SKIP() << "shared mesh missing: " << path;
  const auto start = std::chrono::steady_clock::now();
  const Mesh mesh = posemls::loadMesh(path);
  const auto loaded = std::chrono::steady_clock::now();
  const MeshReport report = reportMesh(mesh);
  const auto reported = std::chrono::steady_clock::now();
  expectCount(report.vertices, expected.vertices, "vertices");
  expectCount(report.faces, expected.faces, "faces");
  expectCount(report.components, expected.components, "components");
  expectCount(report.boundaryEdges, expected.boundaryEdges, "boundary edges");
  expectCount(report.unusedVertices, expected.unusedVertices, "unused vertices");
  RecordProperty("load_ms", static_cast<int>(std::chrono::duration_cast<std::chrono::milliseconds>(loaded - start).count()));
  RecordProperty("report_ms", static_cast<int>(std::chrono::duration_cast<std::chrono::milliseconds>(reported - loaded).count()));
}

INSTANTIATE_TEST_SUITE_P(MeshReport, MeshReportShared,
                         ::testing::Values(SharedCounts{"armadillo.obj", 43243, 86482, 1, 0, kUnchecked},
                                           SharedCounts{"armadillo_14k.obj", 14587, 29170, 1, 0, kUnchecked},
                                           SharedCounts{"bunny.obj", 35947, 69451, kUnchecked, 223, 1113},
                                           SharedCounts{"human_man.obj", 6890, 13776, 1, 0, kUnchecked}),
                         [](const ::testing::TestParamInfo<SharedCounts>& info) {
                           std::string name = std::filesystem::path(info.param.name).stem().string();
                           for (char& c : name)
                             if (!std::isalnum(static_cast<unsigned char>(c))) c = '_';
                           return name;
                         });
