// posemls-cli fit-rig MESH --template RIG.json -o OUT.json [--up auto|+y|+z|...]
//                     [--markers MARKERS.json] [--name NAME]

#include <chrono>
#include <cstdio>
#include <filesystem>
#include <string>

#include "commands.h"
#include "posemls/base/errors.h"
#include "posemls/mesh/mesh_io.h"
#include "posemls/mesh/mesh_up_axis.h"
#include "posemls/rig/fit_markers.h"
#include "posemls/rig/rig_fit.h"
#include "posemls/rig/rig_io.h"

namespace posemls::cli {

namespace {

void printVector(const char* label, const Eigen::Vector3f& v) {
  std::printf("%s (%.3f, %.3f, %.3f)", label, double(v.x()), double(v.y()), double(v.z()));
}

}  // namespace

/// Fits a template rig to a mesh by its structure (fitRig) and writes the fitted rig.
/// Prints the frame found, each chain's extremity and status, a failed chain's reasons,
/// and what the mesh or the template has that the other lacks (the rig is written
/// either way). Returns 0; throws UsageError for a bad command line, RigError naming the
/// template or markers file, MeshIoError naming the mesh file (also for a mesh without
/// triangles).
int runFitRig(Args& args) {
  const std::filesystem::path templatePath = args.required("--template");
  const std::filesystem::path outPath = args.required("-o");
  FitOptions options;
  // --up: the mesh's up axis; "auto" (the default) reads it from the structure.
  if (const std::optional<std::string> upText = args.option("--up"); upText && *upText != "auto") {
    options.up = parseUpAxis(*upText);
    if (!options.up) throw UsageError("option --up: expected auto, +x, -x, +y, -y, +z or -z, got '" + *upText + "'");
  }
  const std::optional<std::string> markersPath = args.option("--markers");
  const std::optional<std::string> name = args.option("--name");
  const std::filesystem::path meshPath = args.positional("MESH");
  args.finish();

  const Rig templateRig = loadRig(templatePath);
  if (markersPath) options.markers = loadMarkers(*markersPath);
  const Mesh mesh = loadMesh(meshPath);
  if (mesh.triangles.empty())
    throw MeshIoError("mesh '" + meshPath.filename().string() + "': has no triangles to fit a rig into");

  const auto start = std::chrono::steady_clock::now();
  FitResult fit = fitRig(templateRig, mesh, options);
  const double ms = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start).count();
  fit.rig.name = name ? *name : outPath.stem().string();
  saveRig(fit.rig, outPath);

  std::printf("fitted template '%s' (%zu handles) to %s (%zu vertices) in %.0f ms%s\n", templateRig.name.c_str(),
              templateRig.handles.size(), meshPath.filename().string().c_str(), mesh.vertexCount(), ms,
              options.markers.empty() ? "" : (", with " + std::to_string(options.markers.points.size()) + " markers").c_str());
  std::printf("  ");
  printVector("up", fit.frame.up);
  std::printf("%s, ", options.up ? " (given)" : " (detected)");
  printVector("forward", fit.frame.forward);
  std::printf("; confidence up %.2f, forward %.2f\n", double(fit.frame.upConfidence), double(fit.frame.forwardConfidence));
  if (!fit.shapeProblem.empty()) std::printf("warning: %s\n", fit.shapeProblem.c_str());
  std::printf("chains: %zu placed, %d with warnings, %d failed\n",
              fit.chains.size() - std::size_t(fit.failedChains() + fit.warningChains()), fit.warningChains(), fit.failedChains());
  for (const ChainReport& chain : fit.chains) {
    std::printf("  %s %-14s %-6s %s", chain.status == ChainStatus::Failed ? "error:" : chain.status == ChainStatus::Warnings ? "warn: " : "ok:   ",
                chain.name.c_str(), chainRoleName(chain.role), chainStatusName(chain.status));
    if (!chain.extremity.empty()) std::printf(" at the %s", chain.extremity.c_str());
    for (const std::string& problem : chain.problems) std::printf("; %s", problem.c_str());
    std::printf("\n");
  }
  for (const std::string& left : fit.unmatched) std::printf("unmatched: %s\n", left.c_str());
  if (fit.wantsMarkers())
    std::printf("hint: place markers (--markers FILE, rigs/SCHEMA.md \"Markers\") where the fit went wrong\n");
  std::printf("wrote %s\n", outPath.string().c_str());
  return 0;
}

}  // namespace posemls::cli
