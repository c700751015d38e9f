// posemls_bench_quality: the rigidity report (posemls-cli rigidity) of the standard poses
// on the bundled rigs and meshes (figure, armadillo, human) and the shared horse and camel
// (the quadruped template fitted) for every mode and each candidate setting, with the goal
// of issue 16 checked row by row, then the compared settings side by side with Blender's
// automatic weights (issue 33; skipped where Blender is missing or with --no-blender; in
// --quick only with --blender) (docs/DEFORMATION.md). --compared-only runs only the
// settings compared with Blender (and the two the ratios need).
//
//   posemls_bench_quality [--quick] [--blender | --no-blender] [--compared-only] [--details LABEL]... [--flips LABEL]...

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <map>
#include <memory>
#include <optional>
#include <string>
#include <tuple>
#include <vector>

#include "blender_anchor.h"
#include "blender_comparison.h"
#include "flip_analysis.h"
#include "posemls/figure/figure.h"
#include "posemls/mesh/mesh_io.h"
#include "posemls/mls/arap_refiner.h"
#include "posemls/mls/deformer.h"
#include "posemls/mls/rigidity_report.h"
#include "posemls/rig/rig_fit.h"
#include "posemls/rig/rig_io.h"
#include "standard_poses.h"
#include "test_paths.h"
#include "timing.h"

namespace posemls::bench {
namespace {

struct Character {
  std::string label;
  Mesh mesh;
  Rig rig;
  std::vector<NamedPose> poses;
};

struct Setting {
  std::string label;
  DeformOptions options;
  int arapIterations = 0;  ///< an ArapRefiner's post-pass after MLS, with this pull
  float arapPull = 1.0f;
  bool arapHeldPull = false;  ///< the pull scaled up where one handle holds a vertex (1 + 1000 w_max^8)
};

DeformOptions make(TransformMode mode, DistanceType distance, Falloff falloff, float alpha, float band, float frameWeight,
                   float reach = 0.0f) {
  DeformOptions o;
  o.mode = mode;
  o.weights.distance = distance;
  o.weights.falloff = falloff;
  o.weights.alpha = alpha;
  o.weights.band = band;
  o.frameWeight = frameWeight;
  o.weights.reach = reach;
  return o;
}

// Issue 33's leads, each compared with Blender's automatic weights: bone heat's weights
// (Falloff::Heat; alpha the power they are raised to), Blender's cut of small weights, and
// the ARAP post-pass (its pull even, or "held": strong where one handle holds a vertex).
void appendBlenderLeads(std::vector<Setting>& list) {
  const auto heat = [](float power, float fw, float cutoff) {
    DeformOptions o = make(TransformMode::Rigid, DistanceType::Euclidean, Falloff::Heat, power, 1, fw);
    o.weights.cutoff = cutoff;
    return o;
  };
  const auto label = [](const char* format, auto... values) {
    char text[96];
    std::snprintf(text, sizeof text, format, double(values)...);
    return std::string(text);
  };
  for (const auto& [power, fw, cutoff] : std::vector<std::tuple<float, float, float>>{
           {1, 4, 0}, {2, 4, 0}, {1, 4, 0.025f}, {1.5f, 4, 0.025f}, {2, 4, 0.025f}, {2, 8, 0.025f}, {2, 4, 0.05f}, {3, 4, 0.025f}})
    list.push_back({cutoff > 0 ? label("heat a%g fw%g cut %g", power, fw, cutoff) : label("heat a%g fw%g", power, fw),
                    heat(power, fw, cutoff)});
  DeformOptions cut;
  cut.weights.cutoff = 0.025f;
  list.push_back({"default + cut 0.025", cut});
  for (float pull : {0.01f, 0.1f}) {
    list.push_back({label("default + arap 2 pull %g", pull), DeformOptions{}, 2, pull});
    list.push_back({label("heat a2 fw4 + arap 2 pull %g", pull), heat(2, 4, 0), 2, pull});
  }
  for (int iterations : {2, 6}) {
    list.push_back({label("default + arap %g held pull 0.003", iterations), DeformOptions{}, iterations, 0.003f, true});
    list.push_back({label("heat a2 fw4 cut 0.025 + arap %g held pull 0.003", iterations), heat(2, 4, 0.025f), iterations,
                    0.003f, true});
  }
}

std::vector<Setting> settings(bool quick) {
  using enum TransformMode;
  const auto E = DistanceType::Euclidean, T = DistanceType::Topological;
  const auto F = Falloff::Focal, S = Falloff::Surface;
  std::vector<Setting> list = {
      {"paper: focal a1 fw1", make(Rigid, E, F, 1, 1, 1)},
      {"old default: focal a2 fw1", make(Rigid, E, F, 2, 1, 1)},
      {"default: surface a4 b1 fw4", DeformOptions{}},
  };
  appendBlenderLeads(list);
  if (quick) return list;
  const std::vector<Setting> more = {
      {"focal a3 fw1", make(Rigid, E, F, 3, 1, 1)},
      {"focal topo a3 fw1", make(Rigid, T, F, 3, 1, 1)},
      {"focal a2 fw4", make(Rigid, E, F, 2, 1, 4)},
      {"surface a4 b1 fw1", make(Rigid, E, S, 4, 1.0f, 1)},
      {"surface a4 b1 fw16", make(Rigid, E, S, 4, 1.0f, 16)},
      {"surface a4 b0.25 fw4", make(Rigid, E, S, 4, 0.25f, 4)},
      {"surface a4 b0.5 fw4", make(Rigid, E, S, 4, 0.5f, 4)},
      {"surface a4 b2 fw4", make(Rigid, E, S, 4, 2.0f, 4)},
      {"surface a2 b1 fw4", make(Rigid, E, S, 2, 1.0f, 4)},
      {"surface a3 b1 fw4", make(Rigid, E, S, 3, 1.0f, 4)},
      {"surface a3 b0.25 fw4", make(Rigid, E, S, 3, 0.25f, 4)},
      {"surface a5 b1.5 fw4", make(Rigid, E, S, 5, 1.5f, 4)},
      {"surface a6 b0.5 fw4", make(Rigid, E, S, 6, 0.5f, 4)},
      {"surface topo a4 b1 fw4", make(Rigid, T, S, 4, 1.0f, 4)},
      {"surface a4 b1 fw4 r1", make(Rigid, E, S, 4, 1.0f, 4, 1)},
      {"surface a4 b1 fw4 r2", make(Rigid, E, S, 4, 1.0f, 4, 2)},
      {"surface a4 b1 fw4 r4", make(Rigid, E, S, 4, 1.0f, 4, 4)},
      {"surface a4 b2 fw4 r2", make(Rigid, E, S, 4, 2.0f, 4, 2)},
      {"surface a4 b1.5 fw4 r2", make(Rigid, E, S, 4, 1.5f, 4, 2)},
      {"surface a5 b1.5 fw4 r2", make(Rigid, E, S, 5, 1.5f, 4, 2)},
      {"surface a6 b2 fw4 r2", make(Rigid, E, S, 6, 2.0f, 4, 2)},
      {"surface a4 b0.5 fw4 r2", make(Rigid, E, S, 4, 0.5f, 4, 2)},
      {"surface a4 b1 fw1 r2", make(Rigid, E, S, 4, 1.0f, 1, 2)},
      {"surface a4 b1 fw16 r2", make(Rigid, E, S, 4, 1.0f, 16, 2)},
      {"surface a5 b1.5 fw4 r3", make(Rigid, E, S, 5, 1.5f, 4, 3)},
      {"surface a5 b1.5 fw4 r1.5", make(Rigid, E, S, 5, 1.5f, 4, 1.5f)},
      {"surface a6 b1.5 fw4 r2", make(Rigid, E, S, 6, 1.5f, 4, 2)},
      {"surface a5 b1.25 fw4 r2", make(Rigid, E, S, 5, 1.25f, 4, 2)},
      {"surface a4 b1.25 fw4 r2", make(Rigid, E, S, 4, 1.25f, 4, 2)},
      {"surface a5 b1.5 fw2 r2", make(Rigid, E, S, 5, 1.5f, 2, 2)},
      {"surface a4 b1 fw0 r2", make(Rigid, E, S, 4, 1.0f, 0, 2)},
      {"surface a4 b1 fw0 r4", make(Rigid, E, S, 4, 1.0f, 0, 4)},
      {"surface a4 b2 fw0 r4", make(Rigid, E, S, 4, 2.0f, 0, 4)},
      {"surface a4 b1 fw0 r1", make(Rigid, E, S, 4, 1.0f, 0, 1)},
      {"focal a2 fw1 r2", make(Rigid, E, F, 2, 1.0f, 1, 2)},
      {"focal a3 fw1 r2", make(Rigid, E, F, 3, 1.0f, 1, 2)},
      {"surface topo a4 b1 fw4 r2", make(Rigid, T, S, 4, 1.0f, 4, 2)},
  };
  list.insert(list.end(), more.begin(), more.end());
  for (TransformMode mode : {RigidFast, Similarity, Affine}) {
    DeformOptions o;
    o.mode = mode;
    list.push_back({std::string("default, ") + modeName(mode), o});
  }
  return list;
}

std::vector<Character> characters(bool quick) {
  std::vector<Character> list;
  FigureOptions figure;
  figure.resolution = quick ? 64 : 96;
  list.push_back({"figure", makeFigure(figure), loadRig(test::sourceDir() / "rigs" / "figure.json"), {}});
  auto shared = [&](const std::string& mesh, const std::string& rig, const std::string& label) {
    const auto path = test::sharedMesh(mesh);
    if (!std::filesystem::exists(path)) return;
    list.push_back({label, loadMesh(path), loadRig(test::sourceDir() / "rigs" / rig), {}});
  };
  shared("human_man.obj", "human.json", "human");
  if (!quick) {
    // Animals nobody rigged by hand: the quadruped template fitted by structure (issue 32).
    for (const auto& [mesh, label] : {std::pair{"horse_sumner.obj", "horse"}, std::pair{"camel_sumner.obj", "camel"}}) {
      const auto path = test::sharedMesh(mesh);
      if (!std::filesystem::exists(path)) continue;
      Mesh m = loadMesh(path);
      Rig rig = fitRig(loadRig(test::sourceDir() / "rigs" / "quadruped.json"), m).rig;
      list.push_back({label, std::move(m), std::move(rig), {}});
    }
    shared("armadillo.obj", "armadillo.json", "armadillo");  // last: the per-frame cost is timed on it
  }
  for (Character& c : list) c.poses = standardPoses(c.rig);
  return list;
}

// A part between two joints: it has a parent and a child.
bool betweenJoints(const Rig& rig, int handle) {
  if (rig.handles[std::size_t(handle)].parent < 0) return false;
  return std::any_of(rig.handles.begin(), rig.handles.end(), [&](const RigHandle& h) { return h.parent == handle; });
}

struct Run {
  std::string character, pose;
  RigidityReport report;
  FlipAnalysis flips;  // only for the settings --flips names
};

struct Summary {
  double meanFollow = 0, worstFollow = 1, twistFollow = 1;
  std::string worstPart;
  double jointPartEdgeP95 = 0;  // worst p95 edge change in the middle of a part between two joints
  std::string jointPart;
  double edgeMean = 0, p95Ratio = 0, p99Ratio = 0;  // ratios: worst over poses, against the paper's alpha 1
  std::size_t flips = 0;
  double msRatio = 0;  // per-frame time against the old default, same run
  bool meetsGoal() const {
    return worstFollow >= 0.95 && jointPartEdgeP95 <= 0.02 && p95Ratio <= 1.0 && p99Ratio <= 1.0 && flips == 0 && msRatio <= 1.3;
  }
};

Summary summarise(const std::vector<Run>& runs, const std::vector<Run>& paper, const std::map<std::string, const Rig*>& rigs) {
  Summary s;
  std::size_t parts = 0;
  for (std::size_t r = 0; r < runs.size(); ++r) {
    const RigidityReport& rep = runs[r].report;
    for (const PartRigidity& p : rep.parts) {
      s.meanFollow += p.follow, ++parts;
      const std::string where = runs[r].character + "/" + runs[r].pose + "/" + p.handle;
      if (p.follow < s.worstFollow) s.worstFollow = p.follow, s.worstPart = where;
      if (runs[r].pose == "head twist 30" && p.handle == "head") s.twistFollow = std::min(s.twistFollow, p.follow);
      if (betweenJoints(*rigs.at(runs[r].character), p.index) && p.midEdgeChangeP95 > s.jointPartEdgeP95)
        s.jointPartEdgeP95 = p.midEdgeChangeP95, s.jointPart = where;
    }
    s.edgeMean += rep.edgeChangeMean / double(runs.size());
    s.p95Ratio = std::max(s.p95Ratio, rep.edgeChangeP95 / std::max(paper[r].report.edgeChangeP95, 1e-12));
    s.p99Ratio = std::max(s.p99Ratio, rep.edgeChangeP99 / std::max(paper[r].report.edgeChangeP99, 1e-12));
    s.flips += rep.flippedTriangles;
  }
  if (parts) s.meanFollow /= double(parts);
  return s;
}

void printFlips(const std::string& label, const std::vector<Run>& runs) {
  std::printf("\nFlipped triangles: %s (own rotation: the triangle's rest frame to its posed one)\n", label.c_str());
  std::printf(
      "| character | pose | flipped | against neighbours | across owners | own rotation <45 / 45-90 / 90-135 / >=135 deg "
      "| median area ratio | owners | against the owner bone |\n|---|---|---|---|---|---|---|---|---|\n");
  for (const Run& r : runs) {
    const FlipAnalysis& f = r.flips;
    if (f.flipped == 0 && f.againstOwner == 0) continue;
    std::string owners;
    for (const auto& [name, count] : f.byOwner) owners += (owners.empty() ? "" : ", ") + name + " " + std::to_string(count);
    std::printf("| %s | %s | %zu | %zu | %zu | %zu / %zu / %zu / %zu | %.2f | %s | %zu |\n", r.character.c_str(), r.pose.c_str(),
                f.flipped, f.againstNeighbours, f.acrossOwners, f.turned[0], f.turned[1], f.turned[2], f.turned[3],
                f.medianAreaRatio, owners.c_str(), f.againstOwner);
  }
}

void printDetails(const std::string& label, const std::vector<Run>& runs) {
  std::printf("\nDetails: %s\n", label.c_str());
  std::printf(
      "| character | pose | part | follow | bone deg | fitted deg | part edge p95 | mid-part edge p95 |\n"
      "|---|---|---|---|---|---|---|---|\n");
  for (const Run& r : runs)
    for (const PartRigidity& p : r.report.parts)
      std::printf("| %s | %s | %s | %.1f%% | %.1f | %.1f | %.2f%% | %.2f%% |\n", r.character.c_str(), r.pose.c_str(),
                  p.handle.c_str(), 100 * p.follow, p.boneAngleDegrees, p.fittedAngleDegrees, 100 * p.edgeChangeP95,
                  100 * p.midEdgeChangeP95);
  std::printf("| character | pose | edge mean | p95 | p99 | flipped |\n|---|---|---|---|---|---|\n");
  for (const Run& r : runs)
    std::printf("| %s | %s | %.4f | %.4f | %.4f | %zu |\n", r.character.c_str(), r.pose.c_str(), r.report.edgeChangeMean,
                r.report.edgeChangeP95, r.report.edgeChangeP99, r.report.flippedTriangles);
}

bool named(const std::vector<std::string>& labels, const std::string& label) {
  return std::find(labels.begin(), labels.end(), label) != labels.end();
}

// Per vertex 1 + 1000 w_max^8: the ARAP pull strong where one handle holds a vertex.
std::vector<float> heldPull(const HandleWeights& w) {
  std::vector<float> scale(w.vertexCount, 0.0f);
  for (std::size_t h = 0; h < w.handleCount; ++h)
    for (std::size_t v = 0; v < w.vertexCount; ++v) scale[v] = std::max(scale[v], w.weightsOf(h)[v]);
  for (float& s : scale) s = 1.0f + 1000.0f * std::pow(s, 8.0f);
  return scale;
}

// The settings put side by side with Blender.
bool comparedWithBlender(const std::string& label) {
  return label.rfind("default:", 0) == 0 || label.rfind("default +", 0) == 0 || label.rfind("heat", 0) == 0;
}

int run(bool quick, bool blender, bool comparedOnly, const std::vector<std::string>& details,
        const std::vector<std::string>& flips) {
  const std::vector<Character> chars = characters(quick);
  std::map<std::string, const Rig*> rigs;
  for (const Character& c : chars) rigs[c.label] = &c.rig;
  std::vector<Setting> list = settings(quick);
  if (comparedOnly)  // the paper and the old default stay: the ratios are against them
    list.erase(std::remove_if(list.begin() + 2, list.end(), [](const Setting& s) { return !comparedWithBlender(s.label); }),
               list.end());
  // One owner of each vertex for every method compared with Blender: the default's weights.
  std::vector<std::unique_ptr<Deformer>> owners;
  for (const Character& c : chars) owners.push_back(std::make_unique<Deformer>(c.mesh, c.rig.deformationHandles()));
  std::vector<ComparedPose> compared;
  std::vector<std::string> comparedSettings;
  for (const Character& c : chars)
    for (const NamedPose& p : c.poses) compared.push_back({c.label, p.name, {}});
  std::vector<std::vector<Run>> runs(list.size());
  std::vector<double> ms(list.size(), 0.0);
  for (std::size_t s = 0; s < list.size(); ++s) {
    std::fprintf(stderr, "quality: %s\n", list[s].label.c_str());
    const bool compare = comparedWithBlender(list[s].label);
    if (compare) comparedSettings.push_back(list[s].label);
    std::size_t comparedPose = 0;
    for (std::size_t ci = 0; ci < chars.size(); ++ci) {
      const Character& c = chars[ci];
      Deformer deformer(c.mesh, c.rig.deformationHandles(), list[s].options);
      const std::optional<ArapRefiner> refiner =
          list[s].arapIterations > 0
              ? std::optional<ArapRefiner>(std::in_place, c.mesh, list[s].arapPull,
                                           list[s].arapHeldPull ? heldPull(deformer.weights()) : std::vector<float>{})
              : std::nullopt;
      const auto frame = [&](const std::vector<PosedHandle>& posed, std::vector<Eigen::Vector3f>& out) {
        deformer.deform(posed, out);
        if (refiner) refiner->refine(out, list[s].arapIterations);
      };
      std::vector<Eigen::Vector3f> out(c.mesh.positions.size());
      for (const NamedPose& p : c.poses) {
        const auto posed = poseRig(c.rig, p.pose);
        frame(posed, out);
        runs[s].push_back({c.label,
                           p.name,
                           rigidityReport(c.mesh, out, deformer.handles(), globalTransforms(c.rig, p.pose), deformer.weights()),
                           {}});
        if (compare)
          compared[comparedPose].rows.push_back({list[s].label, scorePose(c.mesh, c.rig, p.pose, out, *owners[ci])});
        ++comparedPose;
        if (named(flips, list[s].label)) runs[s].back().flips = analyseFlips(c.mesh, out, c.rig, p.pose, deformer.weights());
        for (const PartRigidity& part : runs[s].back().report.parts)
          if (!std::isfinite(part.follow) || !std::isfinite(part.midEdgeChangeP95)) {
            std::fprintf(stderr, "posemls_bench_quality: %s, %s, %s: not finite\n", list[s].label.c_str(), c.label.c_str(),
                         p.name.c_str());
            return 1;
          }
      }
      if (&c == &chars.back()) {  // per-frame cost on the largest character, first pose
        const auto posed = poseRig(c.rig, c.poses.front().pose);
        // One thread: with both, a 43k-vertex frame is short enough for the fork and join
        // to blur the ratio.
        deformer.setThreads(1);
        ms[s] = medianMs(quick ? 3 : 31, [&] { frame(posed, out); });
      }
    }
  }
  std::printf(
      "\nQuality of the standard poses (%zu characters, %zu poses each at most; ratios against the paper's\n"
      "alpha 1 on the same pose, worst pose; time against the old default on %s, one thread, same run:\n"
      "%.3f ms a frame)\n",
      chars.size(), chars.front().poses.size(), chars.back().label.c_str(), ms[1]);
  std::printf(
      "| setting | mean follow | worst follow (part) | head twist | mid-part edge p95 (part) | edge mean | "
      "p95 / paper | p99 / paper | flips | ms / old | goal |\n|---|---|---|---|---|---|---|---|---|---|---|\n");
  for (std::size_t s = 0; s < list.size(); ++s) {
    Summary m = summarise(runs[s], runs[0], rigs);
    m.msRatio = ms[s] / std::max(ms[1], 1e-9);  // against the default (row 1)
    std::printf("| %s | %.1f%% | %.1f%% (%s) | %.1f%% | %.2f%% (%s) | %.4f | %.2f | %.2f | %zu | %.2f | %s |\n",
                list[s].label.c_str(), 100 * m.meanFollow, 100 * m.worstFollow, m.worstPart.c_str(), 100 * m.twistFollow,
                100 * m.jointPartEdgeP95, m.jointPart.c_str(), m.edgeMean, m.p95Ratio, m.p99Ratio, m.flips, m.msRatio,
                m.meetsGoal() ? "met" : "missed");
  }
  if (blender && !blenderAvailable()) {
    std::printf("\nBlender's automatic weights: skipped (no `blender` here; scripts/check-blender.sh installs Debian's)\n");
  } else if (blender) {
    std::size_t comparedPose = 0;
    for (std::size_t ci = 0; ci < chars.size(); ++ci) {
      const Character& c = chars[ci];
      std::fprintf(stderr, "quality: Blender's automatic weights on %s\n", c.label.c_str());
      const auto anchor = blenderAutoWeights(c.mesh, c.rig, c.poses, c.label, "posemls_bench_quality.blender");
      if (!anchor) return 1;
      std::printf("Blender %s on %s: bone heat in %.1f s, mesh scaled by %g and %zu faces turned outward for it; %zu vertices "
                  "without weight, %zu empty groups\n",
                  anchor->version.c_str(), c.label.c_str(), anchor->weighSeconds, double(anchor->scale), anchor->flippedFaces,
                  anchor->unweightedVertices, anchor->emptyGroups);
      for (std::size_t k = 0; k < c.poses.size(); ++k, ++comparedPose) {
        const BlenderPose& b = anchor->poses[k];
        compared[comparedPose].rows.push_back({"Blender LBS", scorePose(c.mesh, c.rig, c.poses[k].pose, b.lbs, *owners[ci])});
        compared[comparedPose].rows.push_back({"Blender DQS", scorePose(c.mesh, c.rig, c.poses[k].pose, b.dqs, *owners[ci])});
      }
    }
    printBlenderComparison(compared, comparedSettings);
  }
  for (std::size_t s = 0; s < list.size(); ++s) {
    if (named(details, list[s].label)) printDetails(list[s].label, runs[s]);
    if (named(flips, list[s].label)) printFlips(list[s].label, runs[s]);
  }
  return 0;
}

}  // namespace
}  // namespace posemls::bench

int main(int argc, char** argv) {
  bool quick = false;
  int blender = -1;  // unset: on unless --quick
  bool comparedOnly = false;
  std::vector<std::string> details, flips;
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    if (a == "--quick") quick = true;
    else if (a == "--compared-only")
      comparedOnly = true;
    else if (a == "--blender" || a == "--no-blender")
      blender = a == "--blender";
    else if (a == "--details" && i + 1 < argc)
      details.push_back(argv[++i]);
    else if (a == "--flips" && i + 1 < argc)
      flips.push_back(argv[++i]);
    else {
      std::fprintf(stderr,
                   "usage: posemls_bench_quality [--quick] [--blender | --no-blender] [--compared-only] [--details LABEL]... [--flips LABEL]...\n");
      return 2;
    }
  }
  try {
    return posemls::bench::run(quick, blender < 0 ? !quick : blender == 1, comparedOnly, details, flips);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "posemls_bench_quality: %s\n", e.what());
    return 1;
  }
}
