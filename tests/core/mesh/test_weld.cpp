// Welding on read (issue 35): coincident vertices are one for topology, the file's own
// vertices stay for everything else. On the armadillo exploded into a triangle soup (as
// three.js's exporter writes one) and on the shared CesiumMan (glTF splits its vertices
// along UV seams), the report, the orientation, topological distances and bone heat read
// the one surface they are.

#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <filesystem>

#include "hard_meshes.h"
#include "posemls/mesh/mesh_io.h"
#include "posemls/mesh/mesh_orientation.h"
#include "posemls/mesh/mesh_report.h"
#include "posemls/mesh/weld.h"
#include "posemls/mls/edge_graph.h"
#include "posemls/mls/weights.h"
#include "posemls/rig/rig.h"
#include "test_handles.h"
#include "test_meshes.h"
#include "test_paths.h"

namespace posemls {
namespace {

/// The 14k armadillo (not made for the test), turned so no axis is special.
Mesh armadillo() {
  Mesh mesh = loadMesh(test::sharedMesh("armadillo_14k.obj"));
  const Eigen::Matrix3f turn = Eigen::AngleAxisf(0.5f, Eigen::Vector3f(1, 2, 3).normalized()).toRotationMatrix();
  for (auto& p : mesh.positions) p = turn * p;
  return mesh;
}

TEST(Weld, ASoupWeldsBackToItsSurfaceAndKeepsItsOwnVertices) {
  const Mesh mesh = armadillo();
  const Mesh soup = test::triangleSoup(mesh);
  const Weld weld = findCoincidentVertices(soup);
  ASSERT_EQ(weld.representative.size(), soup.vertexCount());
  EXPECT_EQ(weld.welded, soup.vertexCount() - mesh.vertexCount()) << "one vertex left per position";
  for (std::size_t v = 0; v < soup.vertexCount(); ++v) {
    ASSERT_LE(weld.representative[v], v);
    ASSERT_EQ(soup.positions[weld.representative[v]], soup.positions[v]);
  }
  Mesh storage;
  const Mesh& topology = weldedTopology(soup, weld, storage);
  EXPECT_EQ(&topology, &storage);
  EXPECT_EQ(topology.positions, soup.positions) << "positions stay the file's";
  EXPECT_EQ(topology.triangles.size(), soup.triangles.size());

  const MeshReport original = reportMesh(mesh), exploded = reportMesh(soup);
  EXPECT_EQ(exploded.vertices, soup.vertexCount()) << "the file's count";
  EXPECT_EQ(exploded.weldedVertices, weld.welded);
  EXPECT_EQ(original.weldedVertices, 0u);
  EXPECT_EQ(exploded.components, original.components);
  EXPECT_EQ(exploded.boundaryEdges, original.boundaryEdges);
  EXPECT_EQ(exploded.nonManifoldEdges, original.nonManifoldEdges);
  EXPECT_EQ(exploded.unusedVertices, 0u);
  EXPECT_EQ(exploded.orientation.orientation, SurfaceOrientation::Outward);
  EXPECT_EQ(exploded.orientation.pieces.size(), original.orientation.pieces.size());
}

TEST(Weld, AnInsideOutSoupIsTurnedOutwardWithItsOwnVertices) {
  Mesh soup = test::triangleSoup(armadillo());
  flipWinding(soup);
  EXPECT_EQ(analyzeOrientation(soup).orientation, SurfaceOrientation::InsideOut) << "one piece, not 28k flat ones";
  const std::vector<Triangle> before = soup.triangles;
  EXPECT_EQ(orientOutward(soup), soup.triangles.size());
  for (std::size_t f = 0; f < soup.triangles.size(); ++f) {
    ASSERT_EQ(soup.triangles[f][0], before[f][0]) << "a face keeps its own vertices, turned";
    ASSERT_EQ(soup.triangles[f][1], before[f][2]);
  }
  EXPECT_EQ(analyzeOrientation(soup).orientation, SurfaceOrientation::Outward);
}

TEST(Weld, NearlyCoincidentWithinTheToleranceAndNotBeyond) {
  Mesh soup = test::triangleSoup(test::sphereMesh(12, 16));
  const float diagonal = boundingBox(soup.positions).diagonal();
  Mesh jittered = soup, apart = soup;
  for (std::size_t v = 0; v < soup.vertexCount(); ++v) {
    const Eigen::Vector3f offset(std::sin(float(v)), std::cos(float(v)), std::sin(2.0f * float(v)));
    jittered.positions[v] += 0.2f * kWeldFraction * diagonal * offset.normalized();
    apart.positions[v] += 1e-4f * diagonal * offset.normalized();
  }
  EXPECT_EQ(reportMesh(jittered).components, 1u);
  EXPECT_EQ(reportMesh(jittered).boundaryEdges, 0u);
  EXPECT_EQ(findCoincidentVertices(apart).welded, 0u);
  EXPECT_EQ(reportMesh(apart).components, soup.triangles.size()) << "beyond the tolerance a soup stays a soup";
  // Degenerate input: nothing to weld, and no hang.
  EXPECT_EQ(findCoincidentVertices(Mesh{}).welded, 0u);
  Mesh same;
  same.positions.assign(5, Eigen::Vector3f(1, 2, 3));
  EXPECT_EQ(findCoincidentVertices(same).welded, 4u) << "all at one point";
  same.positions[2].x() = std::numeric_limits<float>::quiet_NaN();
  EXPECT_EQ(findCoincidentVertices(same).welded, 0u) << "a NaN mesh is refused by the loaders, not welded";
}

// Topological distances and bone heat on the soup equal the welded mesh's, vertex for
// vertex: each soup vertex takes its position's weights.
TEST(Weld, TopologicalAndHeatWeightsOfASoupAreItsSurfaces) {
  const Mesh mesh = armadillo();
  const Mesh soup = test::triangleSoup(mesh);
  const BoundingBox box = boundingBox(mesh.positions);
  const Eigen::Vector3f c = box.center(), e = 0.3f * (box.max - box.min);
  const float r = 0.05f * box.diagonal();
  const std::vector<Handle> handles = {test::bone("a", c - e, c, -1, r), test::bone("b", c, c + e, 0, r),
                                       test::point("p", c + 1.4f * e, 1)};
  // The soup's vertex of each corner of each triangle is 3 f + k.
  const auto compare = [&](WeightOptions options, const char* what) {
    SCOPED_TRACE(what);
    const HandleWeights whole = computeWeights(mesh, handles, options), exploded = computeWeights(soup, handles, options);
    const std::size_t n = mesh.vertexCount(), m = soup.vertexCount();
    float worst = 0.0f;
    for (std::size_t h = 0; h < handles.size(); ++h)
      for (std::size_t f = 0; f < mesh.triangles.size(); ++f)
        for (std::size_t k = 0; k < 3; ++k)
          worst = std::max(worst, std::abs(whole.weights[h * n + mesh.triangles[f][k]] - exploded.weights[h * m + 3 * f + k]));
    EXPECT_LT(worst, 2e-3f);
  };
  WeightOptions topological;
  topological.distance = DistanceType::Topological;
  compare(topological, "topological");
  WeightOptions heat;
  heat.falloff = Falloff::Heat;
  compare(heat, "heat");
  const EdgeGraph graph = buildEdgeGraph(soup);
  EXPECT_EQ(graph.componentCount, 1u) << "one surface";
}

TEST(Weld, CesiumMansSeamsAreOneSurface) {
  const auto path = test::sharedMesh("../anim/CesiumMan.gltf");
  if (!std::filesystem::exists(path)) GTEST_SKIP() << "needs " << path;
  const Mesh mesh = loadMesh(path);
  const MeshReport report = reportMesh(mesh);
  EXPECT_EQ(report.vertices, 3273u) << "the file's vertices, not the welded ones";
  EXPECT_EQ(report.weldedVertices, 935u);
  EXPECT_EQ(report.components, 1u) << "138 pieces before welding";
  EXPECT_EQ(report.boundaryEdges, 0u) << "1,894 before";
  EXPECT_EQ(report.orientation.orientation, SurfaceOrientation::Outward);
}

}  // namespace
}  // namespace posemls
