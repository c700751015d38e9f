// posemls-cli export PROJECT -o OUT.(glb|gltf) [--targets per-frame|compressed] [--max-error E]
//                    [--frame-step N] [--no-normals] [--handles] [--max-targets N]
//                    [--skin [--influences 4|8] [--correctives none|compressed]]
//
// Bakes every clip of the project and writes them as glTF 2.0 morph-target animation,
// or with --skin as a skinned mesh (the handles as joints, fitted weights, correctives).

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

constexpr long long kMaxFrameStep = 20000000;      // a clip's range is within +-1e7 frames
constexpr long long kMaxTargetsOption = 1000000;   // more morph targets than any viewer loads

void readSkinOptions(Args& args, SkinExportOptions& skin) {
  skin.enabled = args.flag("--skin");
  const auto influences = args.option("--influences");
  const auto correctives = args.option("--correctives");
  if (!skin.enabled && (influences || correctives))
    throw UsageError(std::string("option ") + (influences ? "--influences" : "--correctives") + ": only with --skin");
  if (influences) {
    skin.influences = int(toInteger(*influences, "--influences", 4, 8));
    if (skin.influences != 4 && skin.influences != 8) throw UsageError("option --influences: expected 4 or 8");
  }
  if (correctives) {
    try {
      skin.correctives = correctivesFromName(*correctives);
    } catch (const ExportError& e) {
      throw UsageError(std::string("option --correctives: ") + e.what());
    }
  }
}

GltfExportOptions readExportOptions(Args& args) {
  GltfExportOptions options;
  const auto targets = args.option("--targets");
  if (targets) {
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
    options.frameStep = int(toInteger(*step, "--frame-step", 1, kMaxFrameStep));
  }
  if (const auto limit = args.option("--max-targets"))
    options.maxTargets = std::size_t(toInteger(*limit, "--max-targets", 0, kMaxTargetsOption));
  options.normals = !args.flag("--no-normals");
  options.handles = args.flag("--handles");
  readSkinOptions(args, options.skin);
  // What a skin does not use is an error, not ignored.
  if (options.skin.enabled && targets)
    throw UsageError("option --targets: not with --skin (a skin's correctives are compressed targets: --correctives)");
  if (options.skin.enabled && options.handles)
    throw UsageError("option --handles: not with --skin (a skin's joints are the handles' animated nodes)");
  return options;
}

void printSkinReport(const ExportReport& report) {
  std::printf("  joints   %zu, %d influences per vertex, animated by %s\n", report.joints, report.influences,
              report.jointTransforms.c_str());
  std::printf("  rms      %.3g (%.3g of the diagonal)\n", report.rmsError,
              report.diagonal > 0.0 ? report.rmsError / report.diagonal : 0.0);
  std::printf("  fit      %.2f s\n", report.fitSeconds);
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
  const Deformer deformer(mesh, project.rig.deformationHandles(), project.deformation, weightsProgress.callback());
  weightsProgress.done();
  ProgressPrinter exportProgress("export");
  std::vector<const Clip*> clips;  // every clip becomes an animation
  for (const Clip& clip : project.clips) clips.push_back(&clip);
  checkExportSize(clips, mesh.vertexCount(), options);  // before the work, not at bad_alloc
  const ExportReport report = exportGltf(mesh, deformer, project.rig, clips, outPath, options, exportProgress.callback());
  exportProgress.done();
  const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();

  for (const auto& warning : report.warnings) std::cerr << "posemls-cli export: warning: " << warning << "\n";
  const std::string encoding = options.skin.enabled
                                   ? std::string("skin, correctives ") + correctivesName(options.skin.correctives)
                                   : targetEncodingName(options.targets);
  std::printf("exported %zu clip%s as %zu animation%s (%s) -> %s\n", clips.size(), clips.size() == 1 ? "" : "s",
              report.animations, report.animations == 1 ? "" : "s", encoding.c_str(), outPath.c_str());
  std::printf("  frames   %zu (every %d)\n", report.frames, report.frameStep);
  if (options.skin.enabled) printSkinReport(report);
  std::printf("  targets  %zu (%zu sparse accessors)\n", report.targets, report.sparseAccessors);
  std::printf("  error    %.3g (%.3g of the diagonal; bound %.3g)\n", report.maxError,
              report.diagonal > 0.0 ? report.maxError / report.diagonal : 0.0, report.errorBound);
  std::printf("  bytes    %zu in %zu file%s\n", report.bytes, report.files.size(), report.files.size() == 1 ? "" : "s");
  std::printf("  time     %.2f s (bake %.2f, encode %.2f, write %.2f)\n", seconds, report.bakeSeconds, report.encodeSeconds,
              report.writeSeconds);
  return 0;
}

}  // namespace posemls::cli
