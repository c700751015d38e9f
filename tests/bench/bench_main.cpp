// posemls_bench: per-frame cost of every transform mode against linear blend skinning,
// a naive per-vertex SVD and the memory-bandwidth floor, all measured side by side in
// one run (ratios stay meaningful on a shared machine), plus the weights' precomputation.
//
//   posemls_bench [--quick] [--repeats N] [--json FILE]

#include <omp.h>
#include <cstdio>
#include <fstream>
#include <iostream>
#include <nlohmann/json.hpp>
#include <string>

#include "baselines.h"
#include "bench_cases.h"
#include "posemls/mls/deformer.h"
#include "timing.h"

namespace posemls::bench {
namespace {

struct Row {
  std::string label, method;
  int threads;
  double ms, nsPerPointHandle, vsLbs, vsSvd, bytesPerPointHandle, floorMs, vsFloor;
};

struct PrecomputeRow {
  std::string label;
  std::size_t vertices, handles;
  double euclideanMs, topologicalMs;  // < 0: not measured
};

std::vector<float> restSoA(const Mesh& mesh) {
  const std::size_t n = mesh.positions.size();
  std::vector<float> soa(3 * n);
  for (std::size_t v = 0; v < n; ++v)
    for (int a = 0; a < 3; ++a) soa[a * n + v] = mesh.positions[v][a];
  return soa;
}

PrecomputeRow precompute(const Case& c, int repeats) {
  PrecomputeRow row{c.label, c.mesh.positions.size(), c.rig.handles.size(), -1, -1};
  WeightOptions options;
  row.euclideanMs = medianMs(repeats, [&] { computeWeights(c.mesh, c.rig.deformationHandles(), options); });
  if (c.topological) {
    options.distance = DistanceType::Topological;
    row.topologicalMs = medianMs(std::max(1, repeats / 2), [&] { computeWeights(c.mesh, c.rig.deformationHandles(), options); });
  }
  return row;
}

void runCase(const Case& c, int repeats, std::vector<Row>& rows) {
  Deformer deformer(c.mesh, c.rig.deformationHandles());  // timed in every mode: the weights do not depend on it
  // The default before the surface falloff (focal, alpha 2): issue 16 keeps the per-frame
  // cost within 1.3 times its rigid mode's (same kernel, other weights).
  Deformer focal(c.mesh, c.rig.deformationHandles(), deformOptionsBeforeSurfaceFalloff());
  // The point pairs' reach (an option, docs/DEFORMATION.md): one more stream and the
  // offsets carried by each bone.
  DeformOptions reachOptions;
  reachOptions.weights.reach = 2.0f;
  Deformer reach(c.mesh, c.rig.deformationHandles(), reachOptions);
  const auto posed = poseRig(c.rig, c.pose);
  const auto globals = globalTransforms(c.rig, c.pose);
  const auto soa = restSoA(c.mesh);
  const std::size_t n = c.mesh.positions.size(), h = c.rig.handles.size();
  std::vector<Eigen::Vector3f> out(n);
  const double pointHandles = double(n) * double(h);
  // Per frame the deformer reads its state (weights, lambdas, rest positions) and writes the output.
  const std::size_t frameBytes = deformer.stateBytes() + n * sizeof(Eigen::Vector3f);
  const int svdRepeats = n >= 1000000 ? 1 : std::max(1, repeats / 3);

  for (int threads : {1, omp_get_max_threads()}) {
    if (threads == 1 && omp_get_max_threads() == 1 && !rows.empty() && rows.back().label == c.label) break;
    const double lbs = medianMs(repeats, [&] { linearBlendSkinning(deformer, globals, soa, out, threads); });
    const double svd = medianMs(svdRepeats, [&] { naiveSvdRigid(deformer, posed, c.mesh, out, threads); });
    const double floor = readFloorMs(frameBytes, threads, repeats);
    auto add = [&](const std::string& method, double ms) {
      rows.push_back({c.label, method, threads, ms, ms * 1e6 / pointHandles, ms / lbs, ms / svd,
                      double(deformer.stateBytes()) / pointHandles, floor, ms / floor});
    };
    for (TransformMode mode :
         {TransformMode::Rigid, TransformMode::RigidFast, TransformMode::Similarity, TransformMode::Affine}) {
      deformer.setMode(mode);
      deformer.setThreads(threads);
      add(modeName(mode), medianMs(repeats, [&] { deformer.deform(posed, out); }));
    }
    focal.setThreads(threads);
    add("rigid-focal", medianMs(repeats, [&] { focal.deform(posed, out); }));
    reach.setThreads(threads);
    add("rigid-reach", medianMs(repeats, [&] { reach.deform(posed, out); }));
    add("lbs", lbs);
    add("naive-svd", svd);
  }
}

void printTable(const std::vector<Row>& rows, const std::vector<PrecomputeRow>& pre) {
  std::printf("\nPer frame (median; ratios measured in the same run)\n");
  std::printf("%-18s %-11s %3s %10s %9s %7s %8s %7s %9s %7s\n", "case", "method", "thr", "ms", "ns/ph", "xLBS", "xSVD", "B/ph",
              "floor ms", "xfloor");
  for (const Row& r : rows)
    std::printf("%-18s %-11s %3d %10.3f %9.3f %7.2f %8.4f %7.2f %9.3f %7.2f\n", r.label.c_str(), r.method.c_str(), r.threads,
                r.ms, r.nsPerPointHandle, r.vsLbs, r.vsSvd, r.bytesPerPointHandle, r.floorMs, r.vsFloor);
  std::printf("\nPrecomputation of weights (median, all cores)\n");
  std::printf("%-18s %10s %8s %14s %16s\n", "case", "vertices", "handles", "euclidean ms", "topological ms");
  for (const PrecomputeRow& p : pre) {
    char topo[32] = "-";
    if (p.topologicalMs >= 0) std::snprintf(topo, sizeof topo, "%.2f", p.topologicalMs);
    std::printf("%-18s %10zu %8zu %14.2f %16s\n", p.label.c_str(), p.vertices, p.handles, p.euclideanMs, topo);
  }
}

nlohmann::json toJson(const std::vector<Row>& rows, const std::vector<PrecomputeRow>& pre) {
  nlohmann::json doc = {
      {"threads", omp_get_max_threads()}, {"frames", nlohmann::json::array()}, {"precompute", nlohmann::json::array()}};
  for (const Row& r : rows)
    doc["frames"].push_back({{"case", r.label},
                             {"method", r.method},
                             {"threads", r.threads},
                             {"ms", r.ms},
                             {"ns_per_point_handle", r.nsPerPointHandle},
                             {"ratio_lbs", r.vsLbs},
                             {"ratio_svd", r.vsSvd},
                             {"bytes_per_point_handle", r.bytesPerPointHandle},
                             {"floor_ms", r.floorMs},
                             {"ratio_floor", r.vsFloor}});
  for (const PrecomputeRow& p : pre)
    doc["precompute"].push_back({{"case", p.label},
                                 {"vertices", p.vertices},
                                 {"handles", p.handles},
                                 {"euclidean_ms", p.euclideanMs},
                                 {"topological_ms", p.topologicalMs}});
  return doc;
}

}  // namespace
}  // namespace posemls::bench

int main(int argc, char** argv) {
  using namespace posemls::bench;
  bool quick = false;
  int repeats = 15;
  std::string jsonPath;
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    if (a == "--quick") quick = true;
    else if (a == "--repeats" && i + 1 < argc)
      repeats = std::max(1, std::atoi(argv[++i]));
    else if (a == "--json" && i + 1 < argc)
      jsonPath = argv[++i];
    else {
      std::fprintf(stderr, "usage: posemls_bench [--quick] [--repeats N] [--json FILE]\n");
      return 2;
    }
  }
  try {
    std::vector<Row> rows;
    std::vector<PrecomputeRow> pre;
    for (const Case& c : allCases(quick)) {
      std::fprintf(stderr, "bench: %s\n", c.label.c_str());
      pre.push_back(precompute(c, std::max(3, repeats / 3)));
      runCase(c, repeats, rows);
    }
    Case bunny;
    if (meshCase("bunny.obj", "armadillo.json", bunny)) {
      // The paper's Table 2 timed the 35,947-vertex bunny; its rig here is 5 point handles.
      bunny.rig = syntheticCase(1000, 5).rig;
      for (std::size_t i = 0; i < bunny.rig.handles.size(); ++i)
        bunny.rig.handles[i].head = bunny.rig.handles[i].tail = bunny.mesh.positions[(i * 7919) % bunny.mesh.positions.size()];
      for (auto& h : bunny.rig.handles) h.radius = 0.02f;
      bunny.label = "bunny x 5";
      pre.push_back(precompute(bunny, std::max(3, repeats / 3)));
    }
    printTable(rows, pre);
    if (!jsonPath.empty()) std::ofstream(jsonPath) << toJson(rows, pre).dump(2) << "\n";
  } catch (const std::exception& e) {
    std::fprintf(stderr, "posemls_bench: %s\n", e.what());
    return 1;
  }
  return 0;
}
