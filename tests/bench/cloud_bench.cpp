// posemls_bench_cloud: topological weights on point clouds (no faces): the k-d tree
// neighbour graph, then one shortest-path pass per handle. Rows for 100k (the baseline
// each ratio is against, measured in the same run), 300k and 1M points; 10M with --huge;
// then clouds of copies (issue 37): 1M points at one place, and 800k on the shell with
// 200k at the origin (a depth scan's invalid pixels), with how long a Cancel takes to stop.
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
#include "posemls/base/errors.h"
#include "posemls/base/progress.h"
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
  std::printf("%-22s %10s %8s %10s %12s %12s %14s %9s\n", "cloud", "points", "handles", "graph s", "curve graph s", "weights s",
              "s/point ratio", "cancel s");
  double baseline = 0;
  const auto measure = [&](const char* label, const Mesh& cloud) {
    const std::size_t n = cloud.positions.size();
    const double graph = secondsOf([&] { (void)buildEdgeGraph(cloud, options.knnNeighbours); });
    const double curveGraph = secondsOf([&] {
      Mesh renumbered;
      for (const std::uint32_t v : mesh_detail::spatialOrder(cloud.positions)) renumbered.positions.push_back(cloud.positions[v]);
      (void)buildEdgeGraph(renumbered, options.knnNeighbours);
    });
    const double weights = secondsOf([&] { (void)computeWeights(cloud, rig.deformationHandles(), options); });
    const double perPoint = weights / double(n);
    if (baseline == 0) baseline = perPoint;
    // Cancel asked for a third of the way in: the seconds until the work stops.
    using Clock = std::chrono::steady_clock;
    const auto start = Clock::now();
    Clock::time_point asked{};
    const ProgressCallback cancelling = [&](double) {
      if (asked == Clock::time_point{} && Clock::now() - start > std::chrono::duration<double>(weights / 3.0)) asked = Clock::now();
      return asked == Clock::time_point{};
    };
    try {
      (void)computeWeights(cloud, rig.deformationHandles(), options, cancelling);
    } catch (const Cancelled&) {
    }
    const double cancel = asked == Clock::time_point{} ? 0.0 : std::chrono::duration<double>(Clock::now() - asked).count();
    std::printf("%-22s %10zu %8zu %10.2f %13.2f %12.2f %14.2f %9.3f\n", label, n, rig.handles.size(), graph, curveGraph, weights,
                perPoint / baseline, cancel);
    std::fflush(stdout);
  };
  for (const std::size_t n : sizes) measure("shell", shell(n));
  const std::size_t copies = quick ? 20000 : 1000000;
  Mesh same;
  same.positions.assign(copies, Eigen::Vector3f(0.3f, 0.2f, 0.1f));
  measure("all at one place", same);
  Mesh scan = shell(copies - copies / 5);
  scan.positions.resize(copies, Eigen::Vector3f::Zero());
  measure("shell + 20% at origin", scan);
  return 0;
}
