// Point clouds with copies (issue 37): a depth scan puts its invalid pixels at the origin,
// a merge of scans repeats points. Copies are one point for the neighbour graph (found by a
// sort, not by k-d tree queries that would visit every copy), each joined to its original
// at distance 0: topological weights of a copy are its original's, and a cloud of nothing
// but copies is one point's weights. (Times: posemls_bench_cloud's last two rows.)

#include <gtest/gtest.h>

#include <random>

#include "posemls/mesh/weld.h"
#include "posemls/mls/edge_graph.h"
#include "posemls/mls/weights.h"
#include "posemls/rig/rig.h"
#include "test_handles.h"

namespace posemls {
namespace {

Mesh shellWithCopies(std::size_t shellPoints, std::size_t copiesOfOne, std::size_t atOrigin) {
  std::mt19937 rng(37);
  std::normal_distribution<float> normal(0.0f, 1.0f);
  Mesh mesh;
  for (std::size_t i = 0; i < shellPoints; ++i) mesh.positions.push_back(Eigen::Vector3f(normal(rng), normal(rng), normal(rng)).normalized());
  for (std::size_t i = 0; i < copiesOfOne; ++i) mesh.positions.push_back(mesh.positions[7]);
  for (std::size_t i = 0; i < atOrigin; ++i) mesh.positions.push_back(Eigen::Vector3f::Zero());
  return mesh;
}

TEST(CloudCopies, CopiesTakeTheirOriginalsTopologicalWeights) {
  const Mesh cloud = shellWithCopies(3000, 500, 400);
  const Weld weld = findCoincidentVertices(cloud);
  EXPECT_EQ(weld.welded, 500u + 399u) << "the copies of point 7, and all but one at the origin";
  EXPECT_EQ(weld.representative[3000], 7u);
  EXPECT_EQ(weld.representative[3899], 3500u);
  std::vector<Handle> handles = {test::point("a", {1, 0, 0}, -1), test::point("b", {-1, 0, 0}, -1), test::point("c", {0, 1, 0}, -1)};
  for (Handle& h : handles) h.radius = 0.2f;
  WeightOptions options;
  options.distance = DistanceType::Topological;
  const HandleWeights weights = computeWeights(cloud, handles, options);
  for (std::size_t h = 0; h < handles.size(); ++h) {
    const auto w = weights.weightsOf(h);
    for (std::size_t v = 3000; v < 3500; ++v) ASSERT_EQ(w[v], w[7]) << "copy " << v << ", handle " << h;
    for (std::size_t v = 3500; v < 3900; ++v) {
      ASSERT_TRUE(std::isfinite(w[v]));
      ASSERT_EQ(w[v], w[3500]) << "at the origin: " << v;
    }
  }
}

TEST(CloudCopies, ACloudOfOnePlaceIsOnePoint) {
  Mesh same;
  same.positions.assign(200000, Eigen::Vector3f(0.3f, 0.2f, 0.1f));
  const Weld weld = findCoincidentVertices(same);
  EXPECT_EQ(weld.welded, same.positions.size() - 1);
  const EdgeGraph graph = buildEdgeGraph(same, 8);
  EXPECT_EQ(graph.componentCount, 1u) << "every copy joined to the first";
}

}  // namespace
}  // namespace posemls
