// posemls-cli fit-rig MESH --template RIG.json -o OUT.json [--up auto|+y|+z|...] [--orientation auto|y-up]
//                     [--name NAME]

#include <chrono>
#include <cstdio>
#include <filesystem>
#include <string>

#include "commands.h"
#include "posemls/base/errors.h"
#include "posemls/mesh/mesh_io.h"
#include "posemls/mesh/mesh_up_axis.h"
#include "posemls/rig/rig_io.h"
#include "posemls/rig/rig_ops.h"

namespace posemls::cli {

/// Fits a template rig to a mesh (fitRig) and writes the fitted rig. Prints the scale,
/// the orientation found, how many joints the snapping moved and, as a warning, any joint
/// it could not place inside the mesh (the rig is still written). Returns 0; throws
/// UsageError for a bad command line, RigError naming the template file, MeshIoError
/// naming the mesh file (also for a mesh without triangles).
int runFitRig(Args& args) {
  const std::filesystem::path templatePath = args.required("--template");
  const std::filesystem::path outPath = args.required("-o");
  FitOptions options;
  const std::optional<std::string> orientation = args.option("--orientation");
  if (orientation) {
    if (*orientation == "auto") options.orientation = FitOrientation::Auto;
    else if (*orientation == "y-up")
      options.orientation = FitOrientation::YUp;
    else
      throw UsageError("option --orientation: expected auto or y-up, got '" + *orientation + "'");
  }
  // --up: the mesh's up axis; "auto" (and the default without --orientation) detects it.
  const std::optional<std::string> upText = args.option("--up");
  std::optional<UpAxis> up;
  if (upText && *upText != "auto") {
    up = parseUpAxis(*upText);
    if (!up) throw UsageError("option --up: expected auto, +x, -x, +y, -y, +z or -z, got '" + *upText + "'");
  }
  const bool detectUp = (upText && *upText == "auto") || (!upText && !orientation);
  const std::optional<std::string> name = args.option("--name");
  const std::filesystem::path meshPath = args.positional("MESH");
  args.finish();

  const Rig templateRig = loadRig(templatePath);
  const Mesh mesh = loadMesh(meshPath);
  if (mesh.triangles.empty())
    throw MeshIoError("mesh '" + meshPath.filename().string() + "': has no triangles to fit a rig into");

  std::string upSource = "given";
  if (detectUp) {
    up = detectUpAxis(mesh).axis;
    upSource = "detected";
  }
  options.up = up;
  const auto start = std::chrono::steady_clock::now();
  FitResult fit = fitRig(templateRig, mesh, options);
  const double ms = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start).count();
  fit.rig.name = name ? *name : outPath.stem().string();
  saveRig(fit.rig, outPath);

  const Eigen::Vector3f fittedUp = fit.rotation * Eigen::Vector3f::UnitY();
  const Eigen::Vector3f forward = fit.rotation * Eigen::Vector3f::UnitZ();
  std::printf("fitted template '%s' (%zu handles, %d joints) to %s (%zu vertices) in %.0f ms\n", templateRig.name.c_str(),
              templateRig.handles.size(), fit.joints, meshPath.filename().string().c_str(), mesh.vertexCount(), ms);
  std::printf(
      "  scale %.4g, up (%.3f, %.3f, %.3f), forward (%.3f, %.3f, %.3f); %.0f%% of the template inside after "
      "alignment\n",
      double(fit.scale), double(fittedUp.x()), double(fittedUp.y()), double(fittedUp.z()), double(forward.x()),
      double(forward.y()), double(forward.z()), 100.0 * double(fit.alignmentInside));
  if (up) std::printf("  mesh up axis %s (%s)\n", upAxisName(*up), upSource.c_str());
  std::printf("  %d of %d joints moved into the mesh's cross-sections; %s\n", fit.jointsMoved, fit.joints,
              fit.outside.empty() ? "every joint inside" : "some joints outside (see below)");
  if (fit.alignmentInside < 0.3f)
    std::printf(
        "warning: only %.0f%% of the template fell inside the mesh when aligned: is '%s' the right template "
        "for this mesh?\n",
        100.0 * double(fit.alignmentInside), templatePath.filename().string().c_str());
  if (!fit.outside.empty()) {
    std::printf("warning: %zu joint%s could not be placed inside the mesh:", fit.outside.size(),
                fit.outside.size() == 1 ? "" : "s");
    for (const std::string& joint : fit.outside) std::printf(" %s;", joint.c_str());
    std::printf("\n");
  }
  for (const std::string& retry : fit.retries) std::printf("  %s\n", retry.c_str());
  std::printf("chains: %zu placed, %d with warnings, %d failed\n",
              fit.chains.size() - std::size_t(fit.failedChains() + fit.warningChains()), fit.warningChains(), fit.failedChains());
  for (const ChainReport& chain : fit.chains) {
    if (chain.status == ChainStatus::Placed && chain.retry.empty()) continue;
    std::printf("%s chain %s: %s", chain.status == ChainStatus::Failed ? "error:" : "warning:", chain.name.c_str(),
                chainStatusName(chain.status));
    if (!chain.retry.empty()) std::printf(" (%s)", chain.retry.c_str());
    for (const std::string& problem : chain.problems) std::printf("; %s", problem.c_str());
    std::printf("\n");
  }
  std::printf("wrote %s\n", outPath.string().c_str());
  return 0;
}

}  // namespace posemls::cli
