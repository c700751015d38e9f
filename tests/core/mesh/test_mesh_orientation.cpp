// Tests of analyzeOrientation / orientOutward / flipWinding on small meshes and on the
// shared meshes turned inside-out, split and cut open.

#include <gtest/gtest.h>

#include <cmath>

#include "hard_meshes.h"
#include "mesh_topology.h"
#include "posemls/base/errors.h"
#include "posemls/mesh/mesh_io.h"
#include "posemls/mesh/mesh_orientation.h"
#include "posemls/mesh/mesh_report.h"
#include "test_meshes.h"
#include "test_paths.h"

using namespace posemls;

namespace {

Mesh tetrahedron() { return test::tetrahedron(); }

Mesh twoPieces(const Mesh& a, const Mesh& b, const Eigen::Vector3f& offset) {
  Mesh m = a;
  const auto base = std::uint32_t(m.positions.size());
  for (const auto& p : b.positions) m.positions.push_back(p + offset);
  for (const auto& t : b.triangles) m.triangles.push_back({t[0] + base, t[1] + base, t[2] + base});
  return m;
}

/// A closed double cone around the Y axis, wound outward: each apex a hub of `segments` faces.
Mesh doubleCone(std::uint32_t segments) {
  Mesh m;
  m.positions = {{0, 1, 0}, {0, -1, 0}};
  for (std::uint32_t i = 0; i < segments; ++i) {
    const float angle = 6.2831853f * float(i) / float(segments);
    m.positions.emplace_back(std::cos(angle), 0.0f, std::sin(angle));
  }
  for (std::uint32_t i = 0; i < segments; ++i) {
    const std::uint32_t a = 2 + i, b = 2 + (i + 1) % segments;
    m.triangles.push_back({0, b, a});
    m.triangles.push_back({1, a, b});
  }
  return m;
}

}  // namespace

TEST(MeshOrientation, HubVerticesOfAnyValence) {
  // 24 faces round an apex take the quadratic pairing; 200,000 (a fan's centre) take the
  // sorted one, which must give the same answers, and at once rather than in minutes.
  for (const std::uint32_t segments : {12u, 100000u}) {
    Mesh cone = doubleCone(segments);
    OrientationReport r = analyzeOrientation(cone);
    EXPECT_EQ(r.orientation, SurfaceOrientation::Outward) << segments;
    ASSERT_EQ(r.pieces.size(), 1u);
    EXPECT_EQ(r.pieces[0].faces, cone.triangles.size());
    EXPECT_EQ(r.disagreeingEdges, 0u);
    EXPECT_NEAR(r.pieces[0].signedVolume, test::analyse(cone).signedVolume, 1e-9);

    std::swap(cone.triangles[5][1], cone.triangles[5][2]);  // one face against its three neighbours
    r = analyzeOrientation(cone);
    EXPECT_EQ(r.orientation, SurfaceOrientation::Mixed) << segments;
    EXPECT_EQ(r.disagreeingEdges, 3u) << segments;
    EXPECT_EQ(orientOutward(cone), 1u) << segments;
    EXPECT_EQ(analyzeOrientation(cone).orientation, SurfaceOrientation::Outward) << segments;
  }
}

TEST(MeshOrientation, OutwardInsideOutAndMixed) {
  Mesh tet = tetrahedron();
  OrientationReport r = analyzeOrientation(tet);
  EXPECT_EQ(r.orientation, SurfaceOrientation::Outward);
  ASSERT_EQ(r.pieces.size(), 1u);
  EXPECT_NEAR(r.pieces[0].signedVolume, 1.0 / 6.0, 1e-9);

  Mesh flipped = tet;
  flipWinding(flipped);
  r = analyzeOrientation(flipped);
  EXPECT_EQ(r.orientation, SurfaceOrientation::InsideOut);
  EXPECT_NEAR(r.pieces[0].signedVolume, -1.0 / 6.0, 1e-9);
  EXPECT_EQ(std::string(orientationName(r.orientation)), "inside-out");

  r = analyzeOrientation(twoPieces(tet, flipped, {3, 0, 0}));
  EXPECT_EQ(r.orientation, SurfaceOrientation::Mixed);
  EXPECT_EQ(r.outwardPieces, 1u);
  EXPECT_EQ(r.insideOutPieces, 1u);
  EXPECT_NE(describeOrientation(r).find("1 piece outward, 1 inside-out"), std::string::npos) << describeOrientation(r);

  Mesh oneBad = tet;
  std::swap(oneBad.triangles[2][1], oneBad.triangles[2][2]);
  r = analyzeOrientation(oneBad);
  EXPECT_EQ(r.orientation, SurfaceOrientation::Mixed);
  EXPECT_EQ(r.mixedPieces, 1u);
  EXPECT_EQ(r.disagreeingEdges, 3u);
}

TEST(MeshOrientation, OrientOutwardRepairsEveryCase) {
  Mesh sphere = test::sphereMesh(12, 16);  // the helper winds it clockwise from outside
  EXPECT_EQ(analyzeOrientation(sphere).orientation, SurfaceOrientation::InsideOut);
  EXPECT_EQ(orientOutward(sphere), sphere.triangles.size());
  Mesh flipped = sphere;
  flipWinding(flipped);
  Mesh mixed = twoPieces(sphere, flipped, {5, 0, 0});
  std::swap(mixed.triangles[7][1], mixed.triangles[7][2]);  // and one face wrong inside the first piece
  const std::size_t count = orientOutward(mixed);
  EXPECT_EQ(count, flipped.triangles.size() + 1);
  EXPECT_EQ(analyzeOrientation(mixed).orientation, SurfaceOrientation::Outward);
  EXPECT_EQ(test::analyse(mixed).misorientedEdges, 0);
  EXPECT_GT(test::analyse(mixed).signedVolume, 0.0);
  Mesh again = sphere;
  EXPECT_EQ(orientOutward(again), 0u);
  EXPECT_EQ(again.triangles, sphere.triangles);
}

TEST(MeshOrientation, FlatSheetIsUndetermined) {
  const Mesh sheet = test::gridMesh(8, 8, [](float s, float t) { return Eigen::Vector3f(s, t, 0.0f); });
  const OrientationReport r = analyzeOrientation(sheet);
  EXPECT_EQ(r.orientation, SurfaceOrientation::Undetermined);
  EXPECT_EQ(r.flatPieces, 1u);
  EXPECT_FALSE(reportWarnings(reportMesh(sheet)).empty());
  EXPECT_EQ(analyzeOrientation(Mesh{}).orientation, SurfaceOrientation::Undetermined);
}

TEST(MeshOrientation, BadIndexIsAnError) {
  Mesh tet = tetrahedron();
  tet.triangles[1][2] = 9;
  EXPECT_THROW(analyzeOrientation(tet), Error);
}

TEST(MeshOrientation, SharedMeshesAndTheirHardVariants) {
  for (const char* name : {"armadillo_14k.obj", "bunny.obj", "human_man.obj"}) {
    const Mesh base = loadMesh(test::sharedMesh(name));
    EXPECT_EQ(analyzeOrientation(base).orientation, SurfaceOrientation::Outward) << name;  // the bunny despite its holes
    for (const test::HardMesh& hard : test::hardMeshes(name, base)) {
      const OrientationReport r = analyzeOrientation(hard.mesh);
      EXPECT_EQ(r.orientation, hard.insideOut ? SurfaceOrientation::InsideOut : SurfaceOrientation::Outward) << hard.name;
      Mesh fixed = hard.mesh;
      orientOutward(fixed);
      EXPECT_EQ(analyzeOrientation(fixed).orientation, SurfaceOrientation::Outward) << hard.name;
    }
  }
}

TEST(MeshReport, OrientationInTextJsonAndWarnings) {
  Mesh tet = tetrahedron();
  flipWinding(tet);
  const MeshReport report = reportMesh(tet);
  EXPECT_NE(formatReport(report).find("orientation: inside-out"), std::string::npos);
  EXPECT_NE(reportToJson(report).find("\"orientation\": \"inside-out\""), std::string::npos);
  const auto warnings = reportWarnings(report);
  ASSERT_EQ(warnings.size(), 1u);
  EXPECT_NE(warnings[0].find("inside-out"), std::string::npos);
  EXPECT_TRUE(reportWarnings(reportMesh(tetrahedron())).empty());
  Mesh cut = tetrahedron();
  cut.triangles.pop_back();
  cut.positions.push_back({9, 9, 9});
  const auto cutWarnings = reportWarnings(reportMesh(cut));
  ASSERT_GE(cutWarnings.size(), 2u);
  EXPECT_NE(cutWarnings[0].find("3 boundary edges"), std::string::npos) << cutWarnings[0];
  EXPECT_NE(cutWarnings[1].find("1 vertex no face uses"), std::string::npos) << cutWarnings[1];
}
