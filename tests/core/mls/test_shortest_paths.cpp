// Shortest paths (the radix heap) against a plain relaxation to a fixed point, and a point
// cloud's topological distances against the same cloud in another order (the graph runs on
// the points renumbered along a space-filling curve; the answer must not depend on it).

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <numeric>
#include <random>

#include "posemls/mls/edge_graph.h"
#include "posemls/mls/weights.h"
#include "test_meshes.h"

namespace posemls {
namespace {

/// Relaxes every edge until nothing changes (Bellman-Ford): the same float recurrence as
/// Dijkstra's, so the same distances to the bit.
std::vector<float> relaxed(const EdgeGraph& g, const std::vector<Seed>& seeds) {
  std::vector<float> d(g.vertexCount(), INFINITY);
  for (const Seed& s : seeds) d[s.vertex] = std::min(d[s.vertex], std::max(s.distance, 0.0f));
  for (bool changed = true; changed;) {
    changed = false;
    for (std::uint32_t v = 0; v < g.vertexCount(); ++v)
      for (std::uint32_t e = g.offsets[v]; e < g.offsets[v + 1]; ++e)
        if (d[v] + g.lengths[e] < d[g.neighbours[e]]) d[g.neighbours[e]] = d[v] + g.lengths[e], changed = true;
  }
  return d;
}

/// A random graph with repeated lengths (ties), zero-length edges and lengths over many
/// powers of two (the heap's buckets), in two components.
EdgeGraph randomGraph(std::uint32_t n, std::mt19937& rng) {
  std::vector<std::vector<std::pair<std::uint32_t, float>>> lists(n);
  std::uniform_int_distribution<std::uint32_t> half(0, n / 2 - 1), kind(0, 3);
  std::uniform_real_distribution<float> exponent(-20.0f, 10.0f);
  for (std::uint32_t i = 0; i < 4 * n; ++i) {
    const std::uint32_t side = (i % 2) * (n / 2), a = side + half(rng), b = side + half(rng);
    const std::uint32_t k = kind(rng);
    const float length = k == 0 ? 0.0f : k == 1 ? 1.0f : std::exp2(exponent(rng));
    lists[a].push_back({b, length});
    lists[b].push_back({a, length});
  }
  EdgeGraph g;
  g.offsets.push_back(0);
  for (const auto& list : lists) {
    for (const auto& [u, length] : list) g.neighbours.push_back(u), g.lengths.push_back(length);
    g.offsets.push_back(std::uint32_t(g.neighbours.size()));
  }
  return g;
}

TEST(ShortestPaths, EqualARelaxationToTheBitWithTiesZerosAndManyScales) {
  std::mt19937 rng(11);
  for (int round = 0; round < 5; ++round) {
    const EdgeGraph g = randomGraph(2000, rng);
    const std::vector<Seed> seeds = {{3, 0.0f}, {17, 2.5f}, {17, 0.25f}, {40, -0.0f}, {41, -1.0f}};
    std::vector<float> d;
    shortestPaths(g, seeds, d);
    const std::vector<float> expected = relaxed(g, seeds);
    ASSERT_EQ(d.size(), expected.size());
    std::size_t unreached = 0;
    for (std::size_t v = 0; v < d.size(); ++v) {
      if (std::isinf(expected[v])) ++unreached;
      ASSERT_EQ(d[v], expected[v]) << "vertex " << v << " round " << round;
      ASSERT_FALSE(std::signbit(d[v])) << v;  // -0 seeds start at +0
    }
    EXPECT_GT(unreached, 0u);  // the second half has no seed
  }
}

TEST(ShortestPaths, ACloudsTopologicalDistancesDoNotDependOnItsPointOrder) {
  Mesh cloud = test::sphereMesh(40, 60);
  cloud.triangles.clear();
  // Jittered, so no two neighbours tie for the k-th place (either could be taken).
  std::mt19937 jitter(3);
  std::uniform_real_distribution<float> offset(-2e-3f, 2e-3f);
  for (auto& p : cloud.positions) p += Eigen::Vector3f(offset(jitter), offset(jitter), offset(jitter));
  std::vector<std::uint32_t> shuffle(cloud.positions.size());
  std::iota(shuffle.begin(), shuffle.end(), 0u);
  std::shuffle(shuffle.begin(), shuffle.end(), std::mt19937(5));
  Mesh shuffled;
  for (const std::uint32_t v : shuffle) shuffled.positions.push_back(cloud.positions[v]);
  Rig rig;
  rig.handles.push_back(RigHandle{{.name = "top", .head = {0, 1, 0}, .tail = {0, 1, 0}, .radius = 0.2f}});
  rig.handles.push_back(RigHandle{{.name = "side", .head = {-0.2f, 0, 0.9f}, .tail = {0.2f, 0, 0.9f}, .radius = 0.3f}});
  WeightOptions options;
  options.distance = DistanceType::Topological;
  const std::vector<float> d = handleDistances(cloud, rig.deformationHandles(), options),
                           e = handleDistances(shuffled, rig.deformationHandles(), options);
  const std::size_t n = cloud.positions.size();
  ASSERT_EQ(d.size(), 2 * n);
  const std::vector<float> euclidean = handleDistances(cloud, rig.deformationHandles(), {});
  std::size_t longer = 0;
  for (std::size_t h = 0; h < 2; ++h)
    for (std::size_t i = 0; i < n; ++i) {
      EXPECT_NEAR(e[h * n + i], d[h * n + shuffle[i]], 1e-5f) << "handle " << h << " point " << i;
      longer += d[h * n + i] > euclidean[h * n + i] * 1.01f;  // paths over the surface, not through it
    }
  EXPECT_GT(longer, n / 2);
}

}  // namespace
}  // namespace posemls
