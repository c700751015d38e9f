// Touching pieces (issue 34 item 7): clothing, eyes or armour modelled apart from the body,
// or a mesh split along seams, weigh as the surface they lie on. Topological distances
// and bone heat run over the mesh's edges, so without a joint a separate piece was an
// island weighed by the handles it alone reaches: a flap lying on the armadillo's hip
// moved up to 5x (topological) and 11x (heat) its rest distance away from the body when
// the thigh turned. Pieces within kPieceJoinFraction of the diagonal are now bridged.

#include <gtest/gtest.h>

#include <algorithm>

#include "hard_meshes.h"
#include "posemls/animation/pose_evaluation.h"
#include "posemls/mesh/mesh_io.h"
#include "posemls/mls/edge_graph.h"
#include "posemls/project/project.h"
#include "test_meshes.h"
#include "test_paths.h"

namespace posemls {
namespace {

/// A grid and a copy of it `gap` above it (a second piece).
Mesh twoSheets(float gap) {
  Mesh mesh = test::gridMesh(9, 9, [](float s, float t) { return Eigen::Vector3f(8 * s, 8 * t, 0); });
  const auto n = std::uint32_t(mesh.positions.size());
  const std::size_t faces = mesh.triangles.size();
  for (std::uint32_t v = 0; v < n; ++v) mesh.positions.push_back(mesh.positions[v] + Eigen::Vector3f(0, 0, gap));
  for (std::size_t f = 0; f < faces; ++f) {
    const Triangle t = mesh.triangles[f];
    mesh.triangles.push_back({t[0] + n, t[1] + n, t[2] + n});
  }
  return mesh;
}

TEST(PieceBridges, TouchingPiecesAreJoinedAndDistantOnesAreNot) {
  const Mesh near = twoSheets(0.05f);  // diagonal 11.3: the reach is 0.17
  const auto bridges = pieceBridges(near, kPieceJoinFraction * boundingBox(near.positions).diagonal());
  ASSERT_EQ(bridges.size(), 81u) << "each vertex of the smaller piece joins its twin";
  for (const PieceBridge& b : bridges) EXPECT_EQ(std::max(b.a, b.b) - std::min(b.a, b.b), 81u);
  const EdgeGraph graph = buildEdgeGraph(near);
  EXPECT_EQ(graph.componentCount, 1u);
  std::vector<float> d;
  shortestPaths(graph, {{0, 0.0f}}, d);
  EXPECT_NEAR(d[81 + 80], 8.0f * std::sqrt(2.0f) + 0.05f, 1e-4f) << "across the bridge, then along the sheet";

  const Mesh far = twoSheets(1.0f);
  EXPECT_TRUE(pieceBridges(far, kPieceJoinFraction * boundingBox(far.positions).diagonal()).empty());
  EXPECT_EQ(buildEdgeGraph(far).componentCount, 2u);
  Mesh cloud = near;
  cloud.triangles.clear();
  EXPECT_TRUE(pieceBridges(cloud, 1.0f).empty()) << "a point cloud has its nearest-neighbour graph instead";
  EXPECT_TRUE(pieceBridges(test::sphereMesh(10, 12), 1.0f).empty()) << "one piece";
}

// The armadillo (not made for the test) split by a plane, its cut's vertices doubled:
// with topological distances the halves deform as the whole mesh does, and the cut stays closed.
TEST(PieceBridges, ASplitMeshDeformsAsTheWholeOne) {
  const std::filesystem::path path = test::sourceDir() / "examples" / "02_armadillo_pose" / "armadillo_pose.posemls";
  const Project project = loadProject(path);
  const Mesh whole = loadProjectMesh(project, path);
  const BoundingBox box = boundingBox(whole.positions);
  const Rig& rig = project.rig;
  const Handle& thigh = rig.handles[std::size_t(rig.find("thigh.L"))];
  // Through the hip: the thigh's head on the cut.
  const Eigen::Vector3f normal = Eigen::Vector3f(0.2f, 1.0f, 0.1f).normalized();
  const Mesh split = test::splitByPlane(whole, normal, normal.dot(thigh.head));
  ASSERT_GT(split.vertexCount(), whole.vertexCount() + 50);
  Pose pose = Pose::rest(rig.handles.size());
  pose.locals[std::size_t(rig.find("thigh.L"))].rotation = Eigen::AngleAxisf(0.8f, Eigen::Vector3f::UnitX());
  DeformOptions options = project.deformation;
  options.weights.distance = DistanceType::Topological;
  const auto posedWhole = deformMesh(whole, rig, pose, options), posedSplit = deformMesh(split, rig, pose, options);
  float worst = 0.0f, widest = 0.0f;
  for (std::size_t v = 0; v < whole.vertexCount(); ++v) worst = std::max(worst, (posedSplit[v] - posedWhole[v]).norm());
  for (std::size_t v = whole.vertexCount(); v < split.vertexCount(); ++v) {
    const auto twin = std::find(whole.positions.begin(), whole.positions.end(), split.positions[v]) - whole.positions.begin();
    ASSERT_LT(std::size_t(twin), whole.vertexCount());
    widest = std::max(widest, (posedSplit[v] - posedSplit[std::size_t(twin)]).norm());
  }
  EXPECT_LT(worst, 0.01f * box.diagonal());
  EXPECT_LT(widest, 1e-4f * box.diagonal()) << "the cut opened";
}

/// The gaps between the flap and the body it lies on after posing, over their rest gap:
/// the median, the 95th percentile and the largest.
struct GapRatios {
  float median, p95, largest;
};

// A flap: a copy of the armadillo's skin around its left hip, lifted off it along the
// normals by `lift` of the diagonal, as a separate piece; the thigh turned 46 degrees.
GapRatios flapGaps(DistanceType distance, Falloff falloff, float lift) {
  const std::filesystem::path path = test::sourceDir() / "examples" / "02_armadillo_pose" / "armadillo_pose.posemls";
  const Project project = loadProject(path);
  const Mesh body = loadProjectMesh(project, path);
  const Rig& rig = project.rig;
  const int thigh = rig.find("thigh.L");
  const Handle& h = rig.handles[std::size_t(thigh)];
  const float offset = lift * boundingBox(body.positions).diagonal();
  std::vector<std::pair<std::uint32_t, std::uint32_t>> pairs;
  const Mesh mesh = test::withFlap(body, h.head, 2.5f * h.radius, offset, pairs);
  EXPECT_GT(pairs.size(), 1000u);
  const Eigen::Vector3f side = (rig.handles[std::size_t(rig.find("thigh.R"))].head - h.head).normalized();
  Pose pose = Pose::rest(rig.handles.size());
  pose.locals[std::size_t(thigh)].rotation = Eigen::AngleAxisf(0.8f, side);
  DeformOptions options = project.deformation;
  options.weights.distance = distance;
  options.weights.falloff = falloff;
  const auto posed = deformMesh(mesh, rig, pose, options);
  std::vector<float> ratios;
  for (const auto& [b, f] : pairs) ratios.push_back((posed[f] - posed[b]).norm() / offset);
  std::sort(ratios.begin(), ratios.end());
  return {ratios[ratios.size() / 2], ratios[ratios.size() * 95 / 100], ratios.back()};
}

TEST(PieceBridges, AFlapOnTheBodyFollowsItWithEveryWeighting) {
  const struct {
    const char* name;
    DistanceType distance;
    Falloff falloff;
  } cases[] = {{"euclidean surface (default)", DistanceType::Euclidean, Falloff::Surface},
               {"topological surface", DistanceType::Topological, Falloff::Surface},
               {"heat", DistanceType::Euclidean, Falloff::Heat}};
  for (const auto& c : cases) {
    for (const float lift : {0.004f, 0.01f}) {
      SCOPED_TRACE(std::string(c.name) + ", lifted " + std::to_string(lift));
      const GapRatios gaps = flapGaps(c.distance, c.falloff, lift);
      // The default's own spread (its weights are smooth in space): median 1.0, p95 1.1, max 1.3.
      EXPECT_LT(std::abs(gaps.median - 1.0f), 0.1f);
      EXPECT_LT(gaps.p95, 1.25f);
      EXPECT_LT(gaps.largest, 1.5f);
    }
  }
}

}  // namespace
}  // namespace posemls
