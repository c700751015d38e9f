// posemls-cli rigidity MESH --rig RIG.json --pose POSE.json [deformer options] [--json]:
// how well each posed part follows its bone, and the mesh's edge change and flips.

#include <cstdio>
#include <iostream>
#include <nlohmann/json.hpp>

#include "commands.h"
#include "deform_options.h"
#include "posemls/animation/pose_evaluation.h"
#include "posemls/mls/rigidity_report.h"
#include "posemls/rig/pose.h"
#include "progress_printer.h"

namespace posemls::cli {

namespace {

nlohmann::ordered_json reportJson(const RigidityReport& r, const DeformOptions& o) {
  nlohmann::ordered_json parts = nlohmann::ordered_json::array();
  for (const PartRigidity& p : r.parts)
    parts.push_back({{"handle", p.handle},
                     {"vertices", p.vertices},
                     {"follow", p.follow},
                     {"boneAngleDeg", p.boneAngleDegrees},
                     {"fittedAngleDeg", p.fittedAngleDegrees},
                     {"angleErrorDeg", p.angleErrorDegrees},
                     {"edgeChangeMean", p.edgeChangeMean},
                     {"edgeChangeP95", p.edgeChangeP95},
                     {"midEdgeChangeP95", p.midEdgeChangeP95}});
  return {{"settings",
           {{"mode", modeName(o.mode)},
            {"distance", distanceName(o.weights.distance)},
            {"falloff", falloffName(o.weights.falloff)},
            {"alpha", o.weights.alpha},
            {"band", o.weights.band},
            {"frameWeight", o.frameWeight},
            {"reach", o.weights.reach},
            {"cutoff", o.weights.cutoff}}},
          {"parts", parts},
          {"meanFollow", r.meanFollow()},
          {"worstFollow", r.worstFollow()},
          {"edges",
           {{"count", r.edges},
            {"mean", r.edgeChangeMean},
            {"p95", r.edgeChangeP95},
            {"p99", r.edgeChangeP99},
            {"max", r.edgeChangeMax}}},
          {"triangles", r.triangles},
          {"flippedTriangles", r.flippedTriangles}};
}

void printText(const RigidityReport& r, const DeformOptions& o) {
  std::printf("rigidity (%s, %s, %s falloff, alpha %g, band %g, frame weight %g, reach %g, cutoff %g)\n", modeName(o.mode),
              distanceName(o.weights.distance), falloffName(o.weights.falloff), o.weights.alpha, o.weights.band, o.frameWeight,
              o.weights.reach, o.weights.cutoff);
  std::printf("%-16s %9s %8s %10s %10s %10s %11s %10s %10s\n", "part", "vertices", "follow", "bone deg", "fitted deg",
              "error deg", "edge mean", "edge p95", "mid p95");
  for (const PartRigidity& p : r.parts)
    std::printf("%-16s %9zu %7.1f%% %10.2f %10.2f %10.2f %10.2f%% %9.2f%% %9.2f%%\n", p.handle.c_str(), p.vertices,
                100.0 * p.follow, p.boneAngleDegrees, p.fittedAngleDegrees, p.angleErrorDegrees, 100.0 * p.edgeChangeMean,
                100.0 * p.edgeChangeP95, 100.0 * p.midEdgeChangeP95);
  std::printf("follow: mean %.1f%%, worst %.1f%%\n", 100.0 * r.meanFollow(), 100.0 * r.worstFollow());
  std::printf("edges (%zu): change mean %.4f, p95 %.4f, p99 %.4f, max %.4f\n", r.edges, r.edgeChangeMean, r.edgeChangeP95,
              r.edgeChangeP99, r.edgeChangeMax);
  std::printf("flipped triangles: %zu of %zu\n", r.flippedTriangles, r.triangles);
}

}  // namespace

int runRigidity(Args& args) {
  const DeformOptionArgs posing = DeformOptionArgs::read(args);
  const bool json = args.flag("--json");
  const std::string meshPath = args.positional("MESH");
  args.finish();

  const auto [mesh, rig, options, pose] = posing.load(meshPath);
  ProgressPrinter progress("weights");
  const Deformer deformer(mesh, rig.deformationHandles(), options, progress.callback());
  progress.done();
  std::vector<Eigen::Vector3f> deformed(mesh.positions.size());
  deformPose(deformer, rig, pose, deformed);
  const RigidityReport report =
      rigidityReport(mesh, deformed, deformer.handles(), globalTransforms(rig, pose), deformer.weights());
  if (json) std::cout << reportJson(report, options).dump(2) << "\n";
  else
    printText(report, options);
  return 0;
}

}  // namespace posemls::cli
