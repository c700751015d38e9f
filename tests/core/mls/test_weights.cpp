// Weights: normalisation, falloff, topological distances and their fallbacks.

#include <gtest/gtest.h>

#include "posemls/animation/pose_evaluation.h"
#include "posemls/mls/deformer.h"
#include "posemls/mls/edge_graph.h"
#include "posemls/mls/weights.h"
#include "test_meshes.h"

namespace posemls {
namespace {

Rig twoPoints(const Eigen::Vector3f& a, const Eigen::Vector3f& b, float radius = 0.1f) {
  Rig rig;
  rig.handles.push_back(RigHandle{{.name = "a", .head = a, .tail = a, .radius = radius}});
  rig.handles.push_back(RigHandle{{.name = "b", .head = b, .tail = b, .radius = radius}});
  return rig;
}

TEST(Weights, SumToOneAndFavourTheNearerHandle) {
  const Mesh mesh = test::sphereMesh(20, 30);
  for (DistanceType distance : {DistanceType::Euclidean, DistanceType::Topological}) {
    const Rig rig = test::randomRig(3, 6, {-1, -1, -1}, {1, 1, 1});
    WeightOptions options;
    options.distance = distance;
    const HandleWeights w = computeWeights(mesh, rig.deformationHandles(), options);
    ASSERT_EQ(w.weights.size(), mesh.positions.size() * rig.handles.size());
    for (std::size_t v = 0; v < mesh.positions.size(); ++v) {
      float sum = 0.0f;
      for (std::size_t h = 0; h < rig.handles.size(); ++h) {
        EXPECT_GE(w.weightsOf(h)[v], 0.0f);
        sum += w.weightsOf(h)[v];
      }
      EXPECT_NEAR(sum, 1.0f, 1e-5f);
    }
  }
  const Rig rig = twoPoints({0, 1, 0}, {0, -1, 0});
  const HandleWeights w = computeWeights(mesh, rig.deformationHandles(), {});
  for (std::size_t v = 0; v < mesh.positions.size(); ++v) {
    const float y = mesh.positions[v].y();
    if (std::fabs(y) > 0.05f) {
      EXPECT_EQ(w.weightsOf(0)[v] > w.weightsOf(1)[v], y > 0.0f);
    }
  }
}

TEST(Weights, AlphaSharpensTheFalloff) {
  const Mesh mesh = test::sphereMesh(20, 30);
  const Rig rig = twoPoints({0, 1, 0}, {0, -1, 0});
  auto weightNearA = [&](float alpha) {
    WeightOptions options;
    options.alpha = alpha;
    const HandleWeights w = computeWeights(mesh, rig.deformationHandles(), options);
    return w.weightsOf(0)[35];  // a vertex on the upper half (ring 1)
  };
  EXPECT_NEAR(weightNearA(0.0f), 0.5f, 1e-6f);  // alpha = 0: all handles weigh the same
  EXPECT_LT(weightNearA(0.5f), weightNearA(1.0f));
  EXPECT_LT(weightNearA(1.0f), weightNearA(2.0f));
}

TEST(Weights, PerHandleAlphaAndSize) {
  const Mesh mesh = test::sphereMesh(20, 30);
  Rig rig = twoPoints({0, 1, 0}, {0, -1, 0});
  const float base = computeWeights(mesh, rig.deformationHandles(), {}).weightsOf(0)[300];
  rig.handles[0].influence = 2.0f;  // a larger handle reaches further
  EXPECT_GT(computeWeights(mesh, rig.deformationHandles(), {}).weightsOf(0)[300], base);
  rig.handles[0].influence = 1.0f;
  rig.handles[1].alpha = 3.0f;
  const float mixed = computeWeights(mesh, rig.deformationHandles(), {}).weightsOf(0)[300];
  EXPECT_TRUE(std::isfinite(mixed));
  EXPECT_NE(mixed, base);
}

// The surface falloff's reason to be (docs/DEFORMATION.md): in mesh units the nearer
// capsule owns the skin, where the focal metric in each handle's own size lets a large
// bone out-weigh a small one on the small one's skin (the figure's chest and head).
TEST(Weights, TheSurfaceFalloffGivesTheSkinToTheNearerCapsule) {
  Mesh mesh;
  // The figure's chest (semi-major 0.15) and head (0.105) bones; skin points beside the
  // lower head, 0.03-0.07 outside the head's capsule and 0.1-0.13 outside the chest's.
  mesh.positions = {{0.08f, 1.5f, 0.0f}, {0.1f, 1.5f, 0.0f}, {0.12f, 1.52f, 0.0f}};
  Rig rig;
  rig.handles.push_back(RigHandle{
      {.name = "chest", .type = HandleType::Ellipsoid, .head = {0, 1.12f, 0}, .tail = {0, 1.35f, 0}, .radius = 0.096f}});
  rig.handles.push_back(
      RigHandle{{.name = "head", .type = HandleType::Ellipsoid, .head = {0, 1.49f, 0}, .tail = {0, 1.67f, 0}, .radius = 0.054f}});
  WeightOptions surface;  // the default
  ASSERT_EQ(surface.falloff, Falloff::Surface);
  const WeightOptions focal = deformOptionsBeforeSurfaceFalloff().weights;
  const HandleWeights ws = computeWeights(mesh, rig.deformationHandles(), surface),
                      wf = computeWeights(mesh, rig.deformationHandles(), focal);
  for (std::size_t v = 0; v < mesh.positions.size(); ++v) {
    EXPECT_GT(ws.weightsOf(1)[v], 0.85f) << "vertex " << v;  // focal: 0.77-0.82
    EXPECT_GT(ws.weightsOf(1)[v], wf.weightsOf(1)[v] + 0.07f) << "vertex " << v;
  }
  // Deep in the chest the chest owns it in both, and no weight falls below the floor.
  mesh.positions = {{0.0f, 1.15f, 0.0f}};
  EXPECT_GT(computeWeights(mesh, rig.deformationHandles(), surface).weightsOf(0)[0], 0.99f);
  EXPECT_GE(computeWeights(mesh, rig.deformationHandles(), surface).weightsOf(1)[0], 0.0f);
}

TEST(Weights, LambdaRunsFromHeadToTail) {
  const Mesh bar = test::barMesh(4.0f, 0.25f, 40);
  Rig rig;
  rig.handles.push_back(
      RigHandle{{.name = "bone", .type = HandleType::Ellipsoid, .head = {1, 0, 0}, .tail = {3, 0, 0}, .radius = 0.2f}});
  const HandleWeights w = computeWeights(bar, rig.deformationHandles(), {});
  const float* lambda = w.lambdasOf(0);
  ASSERT_NE(lambda, nullptr);
  for (std::size_t v = 0; v < bar.positions.size(); ++v) {
    const float x = bar.positions[v].x();
    EXPECT_GE(lambda[v], 0.0f);
    EXPECT_LE(lambda[v], 1.0f);
    if (x < 0.5f) {
      EXPECT_LT(lambda[v], 0.2f);
    }
    if (x > 3.5f) {
      EXPECT_GT(lambda[v], 0.8f);
    }
    if (std::fabs(x - 2.0f) < 0.01f) {
      EXPECT_NEAR(lambda[v], 0.5f, 1e-3f);
    }
  }
}

TEST(EdgeGraph, ComponentsAndShortestPaths) {
  Mesh mesh = test::gridMesh(5, 5, [](float s, float t) { return Eigen::Vector3f(4 * s, 4 * t, 0); });
  mesh.positions.push_back({10, 10, 10});  // unused: its own component
  const EdgeGraph graph = buildEdgeGraph(mesh);
  EXPECT_EQ(graph.componentCount, 2u);
  std::vector<float> d;
  shortestPaths(graph, {{0, 0.0f}}, d);
  EXPECT_FLOAT_EQ(d[0], 0.0f);
  EXPECT_FLOAT_EQ(d[4], 4.0f);                        // along a grid line
  EXPECT_NEAR(d[24], 4.0f * std::sqrt(2.0f), 1e-5f);  // along the diagonals
  EXPECT_TRUE(std::isinf(d[25]));
}

TEST(EdgeGraph, NearestNeighboursForAPointCloud) {
  Mesh cloud = test::sphereMesh(15, 20);
  cloud.triangles.clear();
  const EdgeGraph graph = buildEdgeGraph(cloud, 8);
  EXPECT_EQ(graph.componentCount, 1u);
  for (std::size_t v = 0; v < cloud.positions.size(); ++v) EXPECT_GE(graph.offsets[v + 1] - graph.offsets[v], 1u);
  Rig rig = twoPoints({0, 1, 0}, {0, -1, 0});
  WeightOptions options;
  options.distance = DistanceType::Topological;
  const HandleWeights w = computeWeights(cloud, rig.deformationHandles(), options);
  for (float x : w.weights) EXPECT_TRUE(std::isfinite(x));
}

TEST(Weights, TopologicalFallsBackToEuclideanOnUntouchedComponents) {
  Mesh mesh = test::sphereMesh(10, 12);
  const std::size_t first = mesh.positions.size();
  Mesh other = test::sphereMesh(10, 12);
  for (auto& p : other.positions) mesh.positions.push_back(p + Eigen::Vector3f(5, 0, 0));
  for (auto t : other.triangles)
    mesh.triangles.push_back({t[0] + std::uint32_t(first), t[1] + std::uint32_t(first), t[2] + std::uint32_t(first)});
  const Rig rig = twoPoints({0, 1, 0}, {0, -1, 0});
  WeightOptions topological;
  topological.distance = DistanceType::Topological;
  const auto dt = handleDistances(mesh, rig.deformationHandles(), topological);
  const auto de = handleDistances(mesh, rig.deformationHandles(), {});
  for (std::size_t v = first; v < mesh.positions.size(); ++v) EXPECT_FLOAT_EQ(dt[v], de[v]);
  for (float d : dt) EXPECT_TRUE(std::isfinite(d));
}

// Paper Fig. 6: with topological distance a handle on one leg barely moves the other leg
// where the two touch in space.
TEST(Weights, TopologicalDistanceKeepsTouchingLegsApart) {
  const float gap = 0.02f;
  const Mesh legs = test::hairpinMesh(gap);
  Rig rig;
  rig.handles.push_back(RigHandle{{.name = "footA", .head = {-gap / 2, -2, 0}, .tail = {-gap / 2, -2, 0}, .radius = 0.2f}});
  rig.handles.push_back(RigHandle{{.name = "footB", .head = {gap / 2, -2, 0}, .tail = {gap / 2, -2, 0}, .radius = 0.2f}});
  rig.handles.push_back(RigHandle{{.name = "hip", .head = {0, 0.0f, 0}, .tail = {0, 0.0f, 0}, .radius = 0.2f}});
  Pose pose = Pose::rest(3);
  pose.locals[0].translation = {-0.5f, 0.3f, 0.0f};  // kick leg A out
  auto legBMotion = [&](DistanceType distance) {
    DeformOptions options;
    options.weights.distance = distance;
    const auto out = deformMesh(legs, rig, pose, options);
    float motion = 0.0f;
    int count = 0;
    for (std::size_t v = 0; v < legs.positions.size(); ++v) {
      const Eigen::Vector3f& p = legs.positions[v];
      if (p.x() > 0 && p.y() < -1.0f) motion += (out[v] - p).norm(), ++count;  // leg B's lower half
    }
    return motion / float(count);
  };
  const float euclidean = legBMotion(DistanceType::Euclidean);
  const float topological = legBMotion(DistanceType::Topological);
  std::cout << "[locality] leg B mean motion: euclidean " << euclidean << ", topological " << topological << "\n";
  EXPECT_LT(topological, 0.2f * euclidean);
}

TEST(Weights, RejectsBadInput) {
  const Mesh mesh = test::sphereMesh(5, 5);
  EXPECT_THROW(computeWeights(mesh, Rig{}.deformationHandles(), {}), RigError);
  WeightOptions negative;
  negative.alpha = -1.0f;
  EXPECT_THROW(computeWeights(mesh, twoPoints({0, 0, 0}, {1, 0, 0}).deformationHandles(), negative), SolveError);
  EXPECT_THROW(computeWeights(Mesh{}, twoPoints({0, 0, 0}, {1, 0, 0}).deformationHandles(), {}), SolveError);
}

TEST(Weights, ProgressCanCancel) {
  const Mesh mesh = test::sphereMesh(20, 20);
  WeightOptions options;
  options.distance = DistanceType::Topological;
  int calls = 0;
  EXPECT_THROW(computeWeights(mesh, test::randomRig(1, 4, {-1, -1, -1}, {1, 1, 1}).deformationHandles(), options,
                              [&](double) { return ++calls < 2; }),
               Cancelled);
  EXPECT_GE(calls, 2);
}

}  // namespace
}  // namespace posemls
