// What opening a mesh and fitting a template cost. Opening: the character axes (the shape
// analysis, shape/shape_analysis.h) and the orientation check on the armadillo subdivided
// to 692k vertices, against the validation report measured in the same run. Fitting: the
// shape analysis and the fit by structure at about 100k vertices (the human subdivided:
// goal under 1 s) and over 1M (the camel subdivided to 1.4M: goal under 5 s), against the
// fit of the human as it comes (7k vertices).
//   posemls_bench_open_fit [--quick] [--repeats N]
// --quick (the CI smoke) uses the meshes as they are, one repeat, and asserts no time.

#include <cstdio>
#include <cstdlib>
#include <string>

#include "hard_meshes.h"
#include "posemls/mesh/mesh_io.h"
#include "posemls/mesh/mesh_orientation.h"
#include "posemls/mesh/mesh_report.h"
#include "posemls/mesh/mesh_up_axis.h"
#include "posemls/rig/rig_fit.h"
#include "posemls/rig/rig_io.h"
#include "posemls/shape/character_axes.h"
#include "posemls/shape/shape_analysis.h"
#include "test_paths.h"
#include "timing.h"

using namespace posemls;

namespace {

void row(const char* what, const Mesh& mesh, double ms, double baselineMs, const char* goal) {
  std::printf("| %-36s | %9zu | %9zu | %9.1f | %7.2f | %-8s |\n", what, mesh.vertexCount(), mesh.faceCount(), ms, ms / baselineMs,
              goal);
}

}  // namespace

int main(int argc, char** argv) {
  bool quick = false;
  int repeats = 5;
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    if (a == "--quick") quick = true;
    else if (a == "--repeats" && i + 1 < argc)
      repeats = std::max(1, std::atoi(argv[++i]));
    else {
      std::fprintf(stderr, "usage: posemls_bench_open_fit [--quick] [--repeats N]\n");
      return 2;
    }
  }
  if (quick) repeats = 1;
  const auto armadilloPath = test::sharedMesh(quick ? "armadillo_14k.obj" : "armadillo.obj");
  const auto humanPath = test::sharedMesh("human_man.obj");
  if (!std::filesystem::exists(armadilloPath) || !std::filesystem::exists(humanPath)) {
    std::printf("shared meshes not found: nothing to measure\n");
    return 0;
  }
  std::printf("| %-36s | %9s | %9s | %9s | %7s | %-8s |\n", "work", "vertices", "triangles", "ms", "ratio", "goal");
  std::printf("|%s|%s|%s|%s|%s|%s|\n", std::string(38, '-').c_str(), std::string(11, '-').c_str(), std::string(11, '-').c_str(),
              std::string(11, '-').c_str(), std::string(9, '-').c_str(), std::string(10, '-').c_str());

  // Opening: the armadillo subdivided twice (1.38M triangles), Z-up and inside-out as a scan may come.
  Mesh big = loadMesh(armadilloPath);
  if (!quick) big = test::subdivided(test::subdivided(big));
  big = test::mirroredX(test::turnedUp(big, Eigen::Vector3f::UnitZ()));
  const double report = bench::medianMs(repeats, [&] { (void)reportMesh(big); });
  const double up = bench::medianMs(repeats, [&] { (void)detectCharacterAxes(big); });
  const double orientation = bench::medianMs(repeats, [&] { (void)analyzeOrientation(big); });
  row("validation report (baseline)", big, report, report, "");
  row("detectCharacterAxes", big, up, report, "");
  row("analyzeOrientation", big, orientation, report, "");
  row("detection + orientation on open", big, up + orientation, report, "");
  // The goal's size: the first million of those triangles (an open mesh: a cut scan).
  Mesh million = big;
  if (million.triangles.size() > 1000000) million.triangles.resize(1000000);
  const double upMillion = bench::medianMs(repeats, [&] { (void)detectCharacterAxes(million); });
  const double orientationMillion = bench::medianMs(repeats, [&] { (void)analyzeOrientation(million); });
  row("  the same at 1M triangles", million, upMillion + orientationMillion, report, "");
  std::printf("  (detected %s, orientation %s)\n", upAxisName(detectCharacterAxes(big).up),
              orientationName(analyzeOrientation(big).orientation));

  // Fitting: the biped into the human as it is and subdivided to 110k vertices; the
  // quadruped into the camel subdivided to 1.4M. Shape analysis alone, then the whole fit.
  const Rig biped = loadRig(test::sourceDir() / "rigs" / "biped.json");
  const Rig quadruped = loadRig(test::sourceDir() / "rigs" / "quadruped.json");
  const Mesh human = loadMesh(humanPath);
  const Mesh dense = quick ? human : test::subdivided(test::subdivided(human));
  Mesh camel = loadMesh(test::sharedMesh("camel_sumner.obj"));
  if (!quick) camel = test::subdivided(test::subdivided(test::subdivided(camel)));
  int failed = 0;
  const double small = bench::medianMs(repeats, [&] { failed = fitRig(biped, human).failedChains(); });
  const double shape100k = bench::medianMs(repeats, [&] { (void)analyseShape(dense); });
  const double fit100k = bench::medianMs(repeats, [&] { failed += fitRig(biped, dense).failedChains(); });
  const double shape1M = bench::medianMs(repeats, [&] { (void)analyseShape(camel); });
  const double fit1M = bench::medianMs(repeats, [&] { failed += fitRig(quadruped, camel).failedChains(); });
  row("fit-rig biped, human as is (base)", human, small, small, "");
  row("shape analysis, human subdivided", dense, shape100k, small, "");
  row("fit-rig biped, human subdivided", dense, fit100k, small, "< 1 s");
  row("shape analysis, camel subdivided", camel, shape1M, small, "");
  row("fit-rig quadruped, camel subdivided", camel, fit1M, small, "< 5 s");
  std::printf("  (failed chains: %d)\n", failed);
  return 0;
}
