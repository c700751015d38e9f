// posemls_bench_export: bake and glTF export of an animation on the reference character
// (the armadillo, 15 handles, 240 frames), per encoding, measured side by side in one run.
//
//   posemls_bench_export [--quick] [--frames N] [--out DIR] [--big-only]
//
// Prints: encoding, frames, targets K, the largest vertex error (fraction of the
// bounding-box diagonal), bytes, and the seconds of bake + encode + write (the weights
// are precomputed once before, and timed on their own line). Then the skinned exports
// (4 and 8 influences, without and with correctives): RMS and largest error, bytes, fit
// seconds and the size against the compressed morph file; and (not --quick) the same
// on the bundled example figure_wave, the anchor; and the armadillo subdivided
// twice (692k vertices) with the armadillo_pose example's clip, skinned (goal: within 15 s
// with 4 influences). --big-only runs that last row alone.

#include <chrono>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <string>

#include "posemls/export/gltf_export.h"
#include "posemls/mesh/mesh_io.h"
#include "posemls/project/project.h"
#include "posemls/rig/rig_io.h"
#include "hard_meshes.h"
#include "test_clips.h"
#include "test_paths.h"
#include "timing.h"

namespace {

using namespace posemls;

using bench::secondsOf;

/// The skinned exports of `clips` (4 and 8 influences, without and with correctives), one
/// row each; returns the number of broken ones (correctives above their bound).
int skinnedRows(const Mesh& mesh, const Deformer& deformer, const Rig& rig, const std::vector<const Clip*>& clips,
                const std::filesystem::path& stem, std::size_t compressedBytes) {
  std::printf("%-22s %7s %6s %10s %10s %12s %8s %8s %9s\n", "skin", "frames", "K", "rms/diag", "max/diag", "bytes", "fit s",
              "total s", "vs compr");
  int failures = 0;
  for (int influences : {4, 8})
    for (Correctives correctives : {Correctives::None, Correctives::Compressed}) {
      GltfExportOptions options;
      options.skin = {true, influences, correctives};
      const std::string name = std::to_string(influences) + " infl, " + correctivesName(correctives);
      ExportReport report;
      const auto file = stem.string() + "_skin" + std::to_string(influences) + "_" + correctivesName(correctives) + ".glb";
      const double total = secondsOf([&] { report = exportGltf(mesh, deformer, rig, clips, file, options); });
      std::printf("%-22s %7zu %6zu %10.2e %10.2e %12zu %8.3f %8.3f %9.3f\n", name.c_str(), report.frames, report.targets,
                  report.rmsError / report.diagonal, report.maxError / report.diagonal, report.bytes, report.fitSeconds, total,
                  compressedBytes ? double(report.bytes) / double(compressedBytes) : 0.0);
      for (const auto& warning : report.warnings) std::printf("  warning: %s\n", warning.c_str());
      if (correctives == Correctives::Compressed && !(report.maxError <= report.errorBound * 1.0001)) ++failures;
    }
  return failures;
}

/// The skinned export of the armadillo subdivided twice (692k vertices) and the
/// armadillo_pose example's clip: what File > Export with a skin does at scale.
int bigSkinnedRows(const std::filesystem::path& out) {
  const auto path = test::sourceDir() / "examples" / "02_armadillo_pose" / "armadillo_pose.posemls";
  const Project project = loadProject(path);
  const Mesh mesh = test::subdivided(test::subdivided(loadProjectMesh(project, path)));
  std::unique_ptr<Deformer> deformer;
  const double weightSeconds =
      secondsOf([&] { deformer = std::make_unique<Deformer>(mesh, project.rig.deformationHandles(), project.deformation); });
  std::printf("\narmadillo subdivided twice: %zu vertices, %zu handles, clip of frames %.0f-%.0f; weights %.3f s (goal: the skin within 15 s)\n",
              mesh.vertexCount(), project.rig.handles.size(), project.clip().startFrame, project.clip().endFrame, weightSeconds);
  return skinnedRows(mesh, *deformer, project.rig, {&project.clip()}, out / "armadillo_692k", 0);
}

}  // namespace

int main(int argc, char** argv) {
  bool quick = false, bigOnly = false;
  int frames = 240;
  std::filesystem::path out = std::filesystem::temp_directory_path() / "posemls_bench_export";
  for (int i = 1; i < argc; ++i) {
    if (!std::strcmp(argv[i], "--quick")) quick = true;
    else if (!std::strcmp(argv[i], "--big-only"))
      bigOnly = true;
    else if (!std::strcmp(argv[i], "--frames") && i + 1 < argc)
      frames = std::atoi(argv[++i]);
    else if (!std::strcmp(argv[i], "--out") && i + 1 < argc)
      out = argv[++i];
    else {
      std::fprintf(stderr, "usage: posemls_bench_export [--quick] [--frames N] [--out DIR] [--big-only]\n");
      return 2;
    }
  }
  if (quick) frames = std::min(frames, 48);
  const auto meshPath = test::sharedMesh(quick ? "armadillo_14k.obj" : "armadillo.obj");
  if (!std::filesystem::exists(meshPath)) {
    std::fprintf(stderr, "posemls_bench_export: %s not found\n", meshPath.string().c_str());
    return 1;
  }
  std::filesystem::create_directories(out);
  if (bigOnly) return bigSkinnedRows(out) == 0 ? 0 : 1;
  const Mesh mesh = loadMesh(meshPath);
  const Rig rig = loadRig(test::sourceDir() / "rigs" / "armadillo.json");
  const Clip clip = test::swingClip(rig, frames, 7);

  std::unique_ptr<Deformer> deformer;
  const double weightSeconds = secondsOf([&] { deformer = std::make_unique<Deformer>(mesh, rig.deformationHandles()); });
  std::printf("%s: %zu vertices, %zu handles, %d frames; weights %.3f s\n\n", meshPath.filename().string().c_str(),
              mesh.vertexCount(), rig.handles.size(), frames, weightSeconds);
  std::printf("%-11s %7s %6s %10s %12s %8s %8s %8s %8s %9s\n", "encoding", "frames", "K", "error/diag", "bytes", "bake s",
              "encode s", "write s", "total s", "vs p-f");

  std::size_t perFrameBytes = 0, compressedBytes = 0;
  int failures = 0;
  for (TargetEncoding encoding : {TargetEncoding::PerFrame, TargetEncoding::Compressed}) {
    GltfExportOptions options;
    options.targets = encoding;
    const auto file = out / (std::string("armadillo_") + targetEncodingName(encoding) + ".glb");
    ExportReport report;
    const double total = secondsOf([&] { report = exportGltf(mesh, *deformer, rig, clip, file, options); });
    if (encoding == TargetEncoding::PerFrame) perFrameBytes = report.bytes;
    else
      compressedBytes = report.bytes;
    const double ratio = perFrameBytes ? double(report.bytes) / double(perFrameBytes) : 0.0;
    std::printf("%-11s %7zu %6zu %10.2e %12zu %8.3f %8.3f %8.3f %8.3f %9.3f\n", targetEncodingName(encoding), report.frames,
                report.targets, report.maxError / report.diagonal, report.bytes, report.bakeSeconds, report.encodeSeconds,
                report.writeSeconds, total, ratio);
    for (const auto& warning : report.warnings) std::printf("  warning: %s\n", warning.c_str());
    if (report.targets == 0 || !(report.maxError <= report.errorBound * 1.0001)) ++failures;  // broken, not slow
  }

  std::printf("\nskinned (same clip; vs compressed: bytes of the compressed morph file; goal with correctives <= 0.2)\n");
  failures += skinnedRows(mesh, *deformer, rig, {&clip}, out / "armadillo", compressedBytes);
  const auto wave = test::sourceDir() / "examples" / "01_figure_wave" / "figure_wave.posemls";
  if (!quick) {  // the anchor: figure_wave, goal RMSE <= 1e-3 with 4 influences, fit under 2 s
    const Project project = loadProject(wave);
    const Mesh waveMesh = loadProjectMesh(project, wave);
    const Deformer waveDeformer(waveMesh, project.rig.deformationHandles(), project.deformation);
    GltfExportOptions compressed;
    const ExportReport morph =
        exportGltf(waveMesh, waveDeformer, project.rig, project.clip(), out / "figure_wave_compressed.glb", compressed);
    std::printf("\nfigure_wave: %zu vertices, %zu handles, %zu frames; compressed morph %zu bytes, %zu targets, %.2e\n",
                waveMesh.vertexCount(), project.rig.handles.size(), morph.frames, morph.bytes, morph.targets,
                morph.maxError / morph.diagonal);
    failures += skinnedRows(waveMesh, waveDeformer, project.rig, {&project.clip()}, out / "figure_wave", morph.bytes);
    failures += bigSkinnedRows(out);
  }
  return failures == 0 ? 0 : 1;
}
