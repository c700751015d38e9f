// posemls-cli export PROJECT -o OUT.(glb|gltf) [--targets per-frame|compressed] [--max-error E]
//                    [--frame-step N] [--no-normals] [--handles] [--max-targets N]
//
// Bakes every clip of the project and writes them as glTF 2.0 morph-target animation.

#include <chrono>
#include <cstdio>
#include <iostream>

#include "cli_checks.h"
#include "commands.h"
#include "posemls/base/errors.h"
#include "posemls/export/gltf_export.h"
#include "posemls/project/project.h"
#include "progress_printer.h"

namespace posemls::cli {

namespace {

GltfExportOptions readExportOptions(Args& args) {
  GltfExportOptions options;
  if (const auto targets = args.option("--targets")) {
    try {
      options.targets = targetEncodingFromName(*targets);
    } catch (const ExportError& e) {
      throw UsageError(std::string("option --targets: ") + e.what());
    }
  }
  if (const auto error = args.option("--max-error")) {
    options.maxError = toNumber(*error, "--max-error");
    if (!(options.maxError > 0.0)) throw UsageError("option --max-error: expected a positive fraction of the diagonal");
  }
  if (const auto step = args.option("--frame-step")) {
    options.frameStep = int(toInteger(*step, "--frame-step"));
    if (options.frameStep < 1) throw UsageError("option --frame-step: expected an integer >= 1");
  }
  if (const auto limit = args.option("--max-targets")) options.maxTargets = std::size_t(toInteger(*limit, "--max-targets"));
  options.normals = !args.flag("--no-normals");
  options.handles = args.flag("--handles");
  return options;
}

}  // namespace

int runExport(Args& args) {
  const std::string outPath = args.required("-o");
  GltfExportOptions options = readExportOptions(args);
  const std::string projectPath = args.positional("PROJECT");
  args.finish();

  const auto start = std::chrono::steady_clock::now();
  const Project project = loadProject(projectPath);
  refuseProjectInput(outPath, project, projectPath);
  const Mesh mesh = loadProjectMesh(project, projectPath);
  options.meshName = project.mesh.builtinFigure ? "figure" : std::filesystem::path(project.mesh.path).stem().string();
  ProgressPrinter weightsProgress("weights");
  const Deformer deformer(mesh, project.rig, project.deformation, weightsProgress.callback());
  weightsProgress.done();
  ProgressPrinter exportProgress("export");
  std::vector<const Clip*> clips;  // every clip becomes an animation
  for (const Clip& clip : project.clips) clips.push_back(&clip);
  checkExportSize(clips, mesh.vertexCount(), options);  // before the work, not at bad_alloc
  const ExportReport report = exportGltf(mesh, deformer, clips, outPath, options, exportProgress.callback());
  exportProgress.done();
  const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();

  for (const auto& warning : report.warnings) std::cerr << "posemls-cli export: warning: " << warning << "\n";
  std::printf("exported %zu clip%s as %zu animation%s (%s) -> %s\n", clips.size(), clips.size() == 1 ? "" : "s",
              report.animations, report.animations == 1 ? "" : "s", targetEncodingName(options.targets), outPath.c_str());
  std::printf("  frames   %zu (every %d)\n", report.frames, report.frameStep);
  std::printf("  targets  %zu (%zu sparse accessors)\n", report.targets, report.sparseAccessors);
  std::printf("  error    %.3g (%.3g of the diagonal; bound %.3g)\n", report.maxError,
              report.diagonal > 0.0 ? report.maxError / report.diagonal : 0.0, report.errorBound);
  std::printf("  bytes    %zu in %zu file%s\n", report.bytes, report.files.size(), report.files.size() == 1 ? "" : "s");
  std::printf("  time     %.2f s (bake %.2f, encode %.2f, write %.2f)\n", seconds, report.bakeSeconds,
              report.encodeSeconds, report.writeSeconds);
  return 0;
}

}  // namespace posemls::cli
