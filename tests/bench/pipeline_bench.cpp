// posemls_bench_pipeline: where a pose update's time goes in the real GUI pipeline. Opens a
// mesh in the real Document and Viewport (offscreen: the viewport's own framebuffer path),
// computes its weights on the worker as the window does, then drives pose changes as a
// gizmo drag does (one handle turning a little per update) and as playback does (the clip's
// frames in turn), and prints per update: deform, normals, GPU upload, draw, everything
// else, total; the display proxy's and the full mesh's side by side, measured alternately
// in one run. Also the time from opening to posable, the longest event-loop stall, and
// the resident memory.
//
//   posemls_bench_pipeline [--quick] [--updates N]
// Runs under xvfb-run with QT_QPA_PLATFORM=offscreen (Qt's offscreen platform needs GLX).

#include <QApplication>
#include <QElapsedTimer>
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <functional>
#include <numeric>
#include <string>
#include <vector>

#include "common/eigen_qt.h"
#include "common/progress_wait.h"
#include "document/display_proxy.h"
#include "document/display_state.h"
#include "document/document.h"
#include "document/scene_loading.h"
#include "pipeline_scene.h"
#include "posemls/mesh/mesh_io.h"
#include "posemls/project/project.h"
#include "posemls/rig/rig_io.h"
#include "test_paths.h"
#include "viewport/gl_capabilities.h"
#include "viewport/mesh_renderer.h"
#include "viewport/viewport.h"

namespace posemls::bench {
namespace {

struct Scene {
  std::string label;
  Mesh mesh;
  Rig rig;
  Clip clip;
  int proxySetting = -1;  ///< the View setting: -1 automatic
};

struct Update {
  double deform = 0, normals = 0, upload = 0, draw = 0, total = 0;
  std::size_t vertices = 0;
};

struct Row {
  std::string label, what;
  std::size_t vertices;
  Update median;
};

double median(std::vector<double> v) {
  if (v.empty()) return 0.0;
  std::sort(v.begin(), v.end());
  return v[v.size() / 2];
}

Update medianOf(const std::vector<Update>& updates) {
  auto pick = [&](double Update::*field) {
    std::vector<double> v;
    for (const Update& u : updates) v.push_back(u.*field);
    return median(v);
  };
  Update m{pick(&Update::deform), pick(&Update::normals), pick(&Update::upload),
           pick(&Update::draw),   pick(&Update::total),   updates.empty() ? 0 : updates.front().vertices};
  return m;
}

/// Waits (serving events) until `done` or `seconds` pass; false on the timeout.
template <class Done>
bool waitFor(Done done, double seconds) {
  QElapsedTimer clock;
  clock.start();
  while (!done()) {
    if (clock.elapsed() > seconds * 1000.0) return false;
    QApplication::processEvents(QEventLoop::AllEvents, 5);
  }
  return true;
}

/// One update: `change` (a pose or a frame), then a frame drawn as the window would.
Update measure(ui::Document& document, ui::Viewport& viewport, const std::function<void()>& change) {
  QElapsedTimer clock;
  clock.start();
  change();
  (void)viewport.grabFramebuffer();
  Update u;
  u.total = double(clock.nsecsElapsed()) * 1e-6;
  u.deform = document.display().lastUpdateTimings().deformMs;
  u.normals = document.display().lastUpdateTimings().normalsMs;
  u.vertices = document.display().lastUpdateTimings().vertices;
  u.upload = viewport.lastFrameTimings().uploadMs;
  u.draw = viewport.lastFrameTimings().drawMs;
  return u;
}

void printRow(const Row& r) {
  const Update& m = r.median;
  const double other = std::max(0.0, m.total - m.deform - m.normals - m.upload - m.draw);
  std::printf("| %s | %s | %zu | %.2f | %.2f | %.2f | %.2f | %.2f | %.2f | %.1f |\n", r.label.c_str(), r.what.c_str(), m.vertices,
              m.deform, m.normals, m.upload, m.draw, other, m.total, m.total > 0 ? 1000.0 / m.total : 0.0);
  std::fflush(stdout);
}

void runScene(Scene scene, int updates) {
  StallMeter stalls;
  ui::Document document;
  ui::Viewport viewport(document);
  viewport.resize(960, 720);
  viewport.setFinishFrames(true);
  document.display().setProxySetting(scene.proxySetting);

  // Opened from a file as the window opens one: read on a worker, installed on the GUI thread.
  const auto file = std::filesystem::temp_directory_path() / "posemls_bench_pipeline.ply";
  saveMesh(scene.mesh, file);
  const std::size_t vertices = scene.mesh.vertexCount();
  scene.mesh = Mesh{};
  QElapsedTimer open;
  open.start();
  stalls.reset();
  ui::LoadedScene loaded;
  ui::runWithProgress(nullptr, "opening",
                      [&](const ProgressCallback& progress) { loaded = ui::readMeshScene(ui::toQString(file), progress); });
  document.installScene(std::move(loaded));
  std::filesystem::remove(file);
  const double meshStall = stalls.longestMs();
  const double openedPeak = peakResidentMiB();
  document.setRig(scene.rig, "rig");
  document.replaceClip(scene.clip, "clip");
  stalls.reset();
  if (!waitFor([&] { return document.deformer() != nullptr; }, 600)) {
    std::printf("%s: the weights did not finish\n", scene.label.c_str());
    return;
  }
  const double posableMs = double(open.elapsed());
  const double weightsStall = stalls.longestMs();
  const double posablePeak = peakResidentMiB();
  (void)viewport.grabFramebuffer();
  waitFor([&] { return !document.display().displayProxy().building(); }, 600);
  const double proxyMs = double(open.elapsed());
  const double proxyPeak = peakResidentMiB();
  const std::size_t proxyVertices =
      document.display().displayProxy().ready() ? document.display().displayProxy().mesh().mesh.vertexCount() : 0;

  // A drag: the left upper arm (or the first handle) turns 2 degrees per update about x.
  int handle = std::max(0, document.rig().find("upper_arm.L"));
  Pose pose = document.pose();
  std::vector<Update> full, proxy, playFull, playProxy;
  double dragStall = 0;
  const auto turn = [&](int step) {
    pose.locals[std::size_t(handle)].rotation =
        Eigen::Quaternionf(Eigen::AngleAxisf(0.035f * float(step % 20), Eigen::Vector3f::UnitX()));
    document.previewPose(pose);
  };
  for (int i = 0; i < updates; ++i) {  // alternating, so the load hits both alike
    full.push_back(measure(document, viewport, [&] { turn(2 * i); }));
    document.display().beginInteraction();
    stalls.reset();
    proxy.push_back(measure(document, viewport, [&] { turn(2 * i + 1); }));
    QApplication::processEvents();
    dragStall = std::max(dragStall, stalls.longestMs());
    document.display().endInteraction();
  }
  const double span = std::max(1.0, scene.clip.endFrame - scene.clip.startFrame);
  for (int i = 0; i < updates; ++i) {
    const double frame = scene.clip.startFrame + std::fmod(double(i) * 1.37, span);
    playFull.push_back(measure(document, viewport, [&] { document.setCurrentFrame(frame); }));
    document.display().beginInteraction();
    playProxy.push_back(measure(document, viewport, [&] { document.setCurrentFrame(frame + 0.5); }));
    document.display().endInteraction();
  }
  (void)document.display().positions();
  for (const Row& row :
       {Row{scene.label, "drag, full", vertices, medianOf(full)}, Row{scene.label, "drag, proxy", vertices, medianOf(proxy)},
        Row{scene.label, "playback, full", vertices, medianOf(playFull)},
        Row{scene.label, "playback, proxy", vertices, medianOf(playProxy)}})
    printRow(row);
  const Update f = medianOf(full);
  std::printf(
      "|   %s: %zu vertices, proxy %zu; posable after %.0f ms, proxy after %.0f ms; longest stall: "
      "opening %.0f ms, weights %.0f ms, a proxy drag update %.0f ms; full-resolution CPU side "
      "(deform + normals + upload) %.2fx deform; resident %.0f MiB (peak %.0f MiB: %.0f once opened, %.0f once "
      "posable, %.0f once the proxy is built) |\n",
      scene.label.c_str(), vertices, proxyVertices, posableMs, proxyMs, meshStall, weightsStall, dragStall,
      f.deform > 0 ? (f.deform + f.normals + f.upload) / f.deform : 0.0, residentMiB(), peakResidentMiB(), openedPeak,
      posablePeak, proxyPeak);
  std::fflush(stdout);
}

Scene armadilloScene(const std::string& label, const char* meshName, int subdivisions) {
  const Project project = loadProject(test::sourceDir() / "examples/02_armadillo_pose/armadillo_pose.posemls");
  return {label, subdivide(loadMesh(test::sharedMesh(meshName)), subdivisions), project.rig, project.clip()};
}

}  // namespace
}  // namespace posemls::bench

int main(int argc, char** argv) {
  using namespace posemls;
  using namespace posemls::bench;
  bool quick = false;
  int updates = 15;
  std::string only;  // run the scenes whose label contains this
  for (int i = 1; i < argc; ++i) {
    if (!std::strcmp(argv[i], "--quick")) quick = true;
    else if (!std::strcmp(argv[i], "--updates") && i + 1 < argc)
      updates = std::max(1, std::atoi(argv[++i]));
    else if (!std::strcmp(argv[i], "--only") && i + 1 < argc)
      only = argv[++i];
    else {
      std::fprintf(stderr, "usage: posemls_bench_pipeline [--quick] [--updates N] [--only LABEL]\n");
      return 2;
    }
  }
  QApplication app(argc, argv);
  // As the application starts: no multisampling on a software rasteriser unless asked.
  const QString renderer = ui::probeGlRenderer();
  const int samples = ui::antialiasingSamples(ui::Antialiasing::Automatic, renderer);
  ui::MeshRenderer::setSamples(samples);
  std::printf("OpenGL renderer: %s; multisampling: %d samples (the application's automatic choice)\n\n",
              renderer.toStdString().c_str(), samples);
  std::printf(
      "| mesh | update | vertices | deform ms | normals ms | upload ms | draw ms | other ms | total ms | per s |\n"
      "|---|---|---|---|---|---|---|---|---|---|\n");
  try {
    if (quick) {
      Scene small = armadilloScene("armadillo 14k, subdivided once", "armadillo_14k.obj", 1);
      small.proxySetting = 8000;  // exercise the proxy on a small mesh
      runScene(std::move(small), 3);
      return 0;
    }
    const auto wanted = [&](const std::string& label) { return label.find(only) != std::string::npos; };
    if (wanted("figure")) {
      const Project figure = loadProject(test::sourceDir() / "examples/01_figure_wave/figure_wave.posemls");
      runScene({"figure", loadProjectMesh(figure, test::sourceDir() / "examples/01_figure_wave/figure_wave.posemls"), figure.rig,
                figure.clip()},
               updates);
    }
    if (wanted("armadillo")) runScene(armadilloScene("armadillo", "armadillo.obj", 0), updates);
    if (wanted("armadillo x2 subdivided")) runScene(armadilloScene("armadillo x2 subdivided", "armadillo.obj", 2), updates);
    if (wanted("armadillo x3 subdivided"))
      runScene(armadilloScene("armadillo x3 subdivided", "armadillo.obj", 3), std::max(3, updates / 3));
  } catch (const std::exception& e) {
    std::fprintf(stderr, "posemls_bench_pipeline: %s\n", e.what());
    return 1;
  }
  return 0;
}
