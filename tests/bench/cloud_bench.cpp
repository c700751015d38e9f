// posemls_bench_cloud: topological weights on point clouds (no faces): the k-d tree
// neighbour graph, then one shortest-path pass per handle. Rows for 100k (the baseline
// each ratio is against, measured in the same run), 300k and 1M points; 10M with --huge.
//
//   posemls_bench_cloud [--quick] [--huge]
//
// Prints: points, handles, seconds for the graph alone on the points as generated (random
// order, as a scan's may be) and renumbered along the Morton curve as computeWeights does
// (the renumbering included), seconds for the whole weights, and the whole weights'
// seconds per point relative to the 100k row (1.0 = linear).

#include <chrono>
#include <cstdio>
#include <cstring>
#include <functional>
#include <random>
#include <string>
#include <vector>

#include "mesh/spatial_order.h"
#include "posemls/mls/edge_graph.h"
#include "posemls/mls/weights.h"
#include "posemls/rig/rig.h"
#include "timing.h"

namespace {

using namespace posemls;

using bench::secondsOf;

/// Points on a noisy unit-sphere shell (a scanned surface, as a point cloud is).
Mesh shell(std::size_t n) {
  std::mt19937 rng(7);
  std::normal_distribution<float> normal(0.0f, 1.0f);
  Mesh mesh;
  mesh.positions.resize(n);
  for (auto& p : mesh.positions) {
    const Eigen::Vector3f d(normal(rng), normal(rng), normal(rng));
    p = d.normalized() * (1.0f + 0.01f * normal(rng));
  }
  return mesh;
}

Rig fiveHandles() {
  Rig rig;
  const Eigen::Vector3f at[] = {{1, 0, 0}, {-1, 0, 0}, {0, 1, 0}, {0, -1, 0}, {0, 0, 1}};
  for (int i = 0; i < 5; ++i) {
    RigHandle h;
    h.name = "h" + std::to_string(i);
    h.head = h.tail = at[i];
    h.radius = 0.2f;
    rig.handles.push_back(h);
  }
  return rig;
}

}  // namespace

int main(int argc, char** argv) {
  bool quick = false, huge = false;
  for (int i = 1; i < argc; ++i) {
    if (!std::strcmp(argv[i], "--quick")) quick = true;
    else if (!std::strcmp(argv[i], "--huge"))
      huge = true;
    else {
      std::fprintf(stderr, "usage: posemls_bench_cloud [--quick] [--huge]\n");
      return 2;
    }
  }
  std::vector<std::size_t> sizes =
      quick ? std::vector<std::size_t>{20000, 50000} : std::vector<std::size_t>{100000, 300000, 1000000};
  if (huge && !quick) sizes.push_back(10000000);
  const Rig rig = fiveHandles();
  WeightOptions options;
  options.distance = DistanceType::Topological;
  std::printf("%10s %8s %10s %12s %12s %14s\n", "points", "handles", "graph s", "curve graph s", "weights s", "s/point ratio");
  double baseline = 0;
  for (const std::size_t n : sizes) {
    const Mesh cloud = shell(n);
    const double graph = secondsOf([&] { (void)buildEdgeGraph(cloud, options.knnNeighbours); });
    const double curveGraph = secondsOf([&] {
      Mesh renumbered;
      for (const std::uint32_t v : mesh_detail::spatialOrder(cloud.positions)) renumbered.positions.push_back(cloud.positions[v]);
      (void)buildEdgeGraph(renumbered, options.knnNeighbours);
    });
    const double weights = secondsOf([&] { (void)computeWeights(cloud, rig.deformationHandles(), options); });
    const double perPoint = weights / double(n);
    if (baseline == 0) baseline = perPoint;
    std::printf("%10zu %8zu %10.2f %13.2f %12.2f %14.2f\n", n, rig.handles.size(), graph, curveGraph, weights,
                perPoint / baseline);
    std::fflush(stdout);
  }
  return 0;
}
