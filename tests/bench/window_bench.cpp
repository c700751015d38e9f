// posemls_bench_window: latency as a person feels it in the real window. Opens a project in
// the real MainWindow on X (run under xvfb-run with QT_QPA_PLATFORM=xcb), then makes input
// with the X server's XTEST extension from a thread of its own (a 125 Hz mouse, a person's
// typing), so that events reach the window as a person's do and keep arriving while the
// GUI thread is busy, and times each input to the first frame swapped after it reached the
// application (latency_probe.h). Per mesh size: a drag of the rotate gizmo's ring (with the
// display proxy, and on the full mesh), typing R 3 0 Enter, scrubbing the timeline, and
// playback; prints p50/p95/max latency and frames per second.
//
//   posemls_bench_window [--quick] [--only LABEL]
//
// The goals (issue 34, on a 2-core machine with Mesa's llvmpipe): a proxy drag at 692k
// p95 <= 50 ms; typing and scrubbing at 60k p95 <= 100 ms; playback at the clip's 30 fps
// up to 60k vertices.

#include <QApplication>
#include <QElapsedTimer>
#include <QOpenGLWidget>
#include <QScreen>
#include <QSurfaceFormat>
#include <QTemporaryDir>
#include <algorithm>
#include <atomic>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <functional>
#include <string>
#include <thread>
#include <vector>

#include "common/eigen_qt.h"
#include "document/display_proxy.h"
#include "document/display_state.h"
#include "document/document.h"
#include "document/weights_service.h"
#include "latency_probe.h"
#include "pipeline_scene.h"
#include "posemls/mesh/mesh_io.h"
#include "posemls/project/project.h"
#include "test_paths.h"
#include "timeline/animation_controller.h"
#include "timeline/playback_controller.h"
#include "timeline/timeline_dock.h"
#include "timeline/timeline_widget.h"
#include "tools/pose_tool.h"
#include "viewport/gizmo.h"
#include "viewport/gl_capabilities.h"
#include "viewport/mesh_renderer.h"
#include "viewport/viewport.h"
#include "window/disk_change_prompt.h"
#include "window/main_window.h"
#include "xtest_input.h"

namespace posemls::bench {
namespace {

constexpr long long kMouseIntervalNs = 8'000'000;  // a 125 Hz mouse
constexpr long long kKeyIntervalNs = 150'000'000;  // a person typing

/// Serves events until `done` or `seconds` pass; false on the timeout.
bool serveUntil(const std::function<bool()>& done, double seconds) {
  QElapsedTimer clock;
  clock.start();
  while (!done()) {
    if (double(clock.elapsed()) > seconds * 1000.0) return false;
    QApplication::processEvents(QEventLoop::AllEvents, 5);
  }
  return true;
}

void serveFor(double seconds) {
  serveUntil([] { return false; }, seconds);
}

/// One scripted input: made at `at` nanoseconds after the script starts.
struct Step {
  long long at = 0;
  enum Kind { Move, Press, Release, Key } kind = Move;
  QPoint pixel;     // Move: the screen pixel
  std::string key;  // Key: the keysym
  long index = -1;  // the input's index in the probe's script, -1: not timed
};

/// Makes `steps` on a thread of its own while the GUI thread serves events; then serves
/// until every timed input is shown (or 10 s more).
void run(XTestInput& input, LatencyProbe& probe, const std::vector<Step>& steps, std::size_t timed) {
  std::atomic<bool> done{false};
  std::thread feeder([&] {
    const long long start = steadyNanoseconds();
    for (const Step& step : steps) {
      while (steadyNanoseconds() < start + step.at) std::this_thread::sleep_for(std::chrono::microseconds(200));
      if (step.index >= 0) probe.markSent(std::size_t(step.index));
      switch (step.kind) {
        case Step::Move: input.move(step.pixel.x(), step.pixel.y()); break;
        case Step::Press: input.button(true); break;
        case Step::Release: input.button(false); break;
        case Step::Key: input.tap(step.key); break;
      }
    }
    done = true;
  });
  serveUntil([&] { return done.load(); }, 120);
  feeder.join();
  serveUntil([&] { return probe.shown() >= timed; }, 10);
  serveFor(0.2);
}

struct Result {
  std::string action;
  std::size_t inputs = 0, shown = 0;
  double p50 = 0, p95 = 0, max = 0, fps = 0;
  double frameMs = 0;  // the view's paint to its frame swapped: drawing, composing the window, swapping
};

Result summarise(const std::string& action, const LatencyProbe& probe, std::size_t inputs) {
  Result r{action, inputs, probe.latenciesMs().size()};
  r.frameMs = percentile(probe.frameMs(), 50);
  r.p50 = percentile(probe.latenciesMs(), 50);
  r.p95 = percentile(probe.latenciesMs(), 95);
  r.max = percentile(probe.latenciesMs(), 100);
  const auto& swaps = probe.swaps();
  if (swaps.size() > 1) r.fps = double(swaps.size() - 1) / (double(swaps.back() - swaps.front()) * 1e-9);
  return r;
}

/// A drag by the left button: to pixelAt(0), press, then pixelAt(1 .. moves) (screen
/// pixels; a pixel met before is skipped so that each move is known by its pixel) at the
/// mouse's rate, release. Times each move.
Result drag(XTestInput& input, LatencyProbe& probe, const std::string& action, int moves,
            const std::function<QPoint(int)>& pixelAt) {
  std::vector<Step> steps;
  std::vector<QPoint> pixels;
  long long at = 0;
  steps.push_back({at, Step::Move, pixelAt(0)});
  steps.push_back({at += 100'000'000, Step::Press});
  at += 100'000'000;
  for (int i = 1; i <= moves; ++i) {
    const QPoint pixel = pixelAt(i);
    if (pixel == pixelAt(0) || std::find(pixels.begin(), pixels.end(), pixel) != pixels.end()) continue;
    steps.push_back({at += kMouseIntervalNs, Step::Move, pixel, {}, long(pixels.size())});
    pixels.push_back(pixel);
  }
  steps.push_back({at + 50'000'000, Step::Release});
  probe.expectMotion(pixels);
  run(input, probe, steps, pixels.size());
  return summarise(action, probe, pixels.size());
}

/// A drag round the rotate gizmo's view ring of `handle`: press, `moves` moves 2 degrees
/// apart at the mouse's rate, release.
Result dragRing(ui::MainWindow& window, XTestInput& input, LatencyProbe& probe, int handle, const std::string& action,
                int moves) {
  ui::Viewport& viewport = window.viewport();
  window.document().selectHandle(handle);
  serveFor(0.3);
  const auto frame = viewport.poseTool().gizmoFrame();
  if (!frame) return {action + ": no gizmo"};
  QPointF on;  // a point of the view ring the hit test takes
  for (const ui::GizmoStroke& stroke : ui::gizmoStrokes(viewport.poseTool().gizmoKind(), *frame, viewport.camera())) {
    if (stroke.part != ui::GizmoPart::RingView) continue;
    for (const auto& p : stroke.points) {
      const QPointF at = viewport.pixelOf(p);
      if (viewport.rect().contains(at.toPoint()) &&
          ui::hitGizmo(viewport.poseTool().gizmoKind(), *frame, viewport.camera(), ui::toEigen(at), viewport.viewSize()) ==
              ui::GizmoPart::RingView) {
        on = at;
        break;
      }
    }
    break;
  }
  if (on.isNull()) return {action + ": the ring is not on screen"};
  const QPointF centre = viewport.pixelOf(frame->pivot);
  const double radius = std::hypot(on.x() - centre.x(), on.y() - centre.y());
  const double start = std::atan2(on.y() - centre.y(), on.x() - centre.x());
  const QPoint origin = viewport.mapToGlobal(QPoint(0, 0));
  const auto pixelAt = [&](double angle) {
    return origin + QPoint(int(std::lround(centre.x() + radius * std::cos(angle))),
                           int(std::lround(centre.y() + radius * std::sin(angle))));
  };
  return drag(input, probe, action, moves, [&](int i) { return pixelAt(start - 0.035 * i); });
}

/// Types R 3 0 Enter over the view, `times` times, at a person's pace.
Result typeRotations(ui::MainWindow& window, XTestInput& input, LatencyProbe& probe, int handle, int times) {
  ui::Viewport& viewport = window.viewport();
  window.document().selectHandle(handle);
  viewport.setFocus();
  const QPoint middle = viewport.mapToGlobal(viewport.rect().center() + QPoint(40, 40));
  input.move(middle.x(), middle.y());
  serveFor(0.3);
  std::vector<Step> steps;
  long long at = 0;
  long index = 0;
  for (int t = 0; t < times; ++t) {
    steps.push_back({at += kKeyIntervalNs, Step::Key, {}, "r"});  // starts the rotation: nothing new to see yet
    for (const char* key : {"3", "0", "Return"}) steps.push_back({at += kKeyIntervalNs, Step::Key, {}, key, index++});
  }
  probe.expectKeys(int(index), {Qt::Key_3, Qt::Key_0, Qt::Key_Return});
  run(input, probe, steps, std::size_t(index));
  return summarise("type R 3 0 Enter", probe, std::size_t(index));
}

/// Drags along the timeline from its first to its last frame at the mouse's rate.
Result scrub(ui::MainWindow& window, XTestInput& input, LatencyProbe& probe, int moves) {
  ui::TimelineWidget* timeline = window.animation().timelineDock()->timeline();
  const int y = 12;  // on the frame ruler (TimelineLayout::kRulerHeight)
  const QPoint from = timeline->mapToGlobal(QPoint(timeline->width() / 8, y));
  const QPoint to = timeline->mapToGlobal(QPoint(timeline->width() * 7 / 8, y));
  return drag(input, probe, "scrub the timeline", moves, [&](int i) { return from + (to - from) * i / moves; });
}

/// Space over the view, `seconds` of playback, Space again: frames per second on screen.
Result play(ui::MainWindow& window, XTestInput& input, LatencyProbe& probe, double seconds, const std::string& action) {
  window.viewport().setFocus();
  serveFor(0.2);
  ui::PlaybackController* playback = window.animation().timelineDock()->playback();
  probe.expectKeys(1, {Qt::Key_Space});
  run(input, probe, {{0, Step::Key, {}, "space", 0}}, 1);
  const bool playing = playback->isPlaying();
  const std::size_t before = probe.swaps().size();
  serveFor(seconds);
  Result r = summarise(action, probe, 1);
  const auto& swaps = probe.swaps();
  r.fps = swaps.size() > before + 1 ? double(swaps.size() - before - 1) / (double(swaps.back() - swaps[before]) * 1e-9) : 0.0;
  input.tap("space");
  serveFor(0.3);
  if (!playing) r.action += " (did not start)";
  r.action += " (" + std::to_string(playback->shownFrames()) + " shown, " + std::to_string(playback->droppedFrames()) +
              " dropped)";
  return r;
}

/// Prints the row; false when no input of it was shown (the input or the probe is broken).
bool printRow(const std::string& mesh, std::size_t vertices, const Result& r) {
  std::printf("| %s | %zu | %s | %zu/%zu | %.1f | %.1f | %.1f | %.1f | %.1f |\n", mesh.c_str(), vertices, r.action.c_str(),
              r.shown, r.inputs, r.p50, r.p95, r.max, r.fps, r.frameMs);
  std::fflush(stdout);
  return r.shown > 0;
}

struct SceneSpec {
  std::string label;
  const char* mesh;
  int subdivisions;
  bool fullDrag;  // also drag and play with the proxy off
  bool typing;    // type, scrub and play at full resolution
};

/// The armadillo_pose example's rig and clip (looping) over `mesh`, written as a project
/// into `folder`; returns its path.
std::filesystem::path writeProject(const Mesh& mesh, const std::filesystem::path& folder) {
  const auto example = test::sourceDir() / "examples" / "02_armadillo_pose" / "armadillo_pose.posemls";
  const Project base = loadProject(example);
  const auto meshFile = folder / "mesh.ply", projectFile = folder / "scene.posemls";
  saveMesh(mesh, meshFile);
  Project project = newProject(meshFile, base.rig, projectFile, UpAxis::PosY, false);
  project.clips = base.clips;
  project.activeClip = base.activeClip;
  for (Clip& clip : project.clips) clip.loop = true;
  project.deformation = base.deformation;
  saveProject(project, projectFile);
  return projectFile;
}

/// Opens the scene's project (written into `folder`, which outlives the window's use of
/// it) and measures it.
bool runScene(ui::MainWindow& window, XTestInput& input, const SceneSpec& spec, const std::filesystem::path& folder) {
  const Mesh mesh = subdivide(loadMesh(test::sharedMesh(spec.mesh)), spec.subdivisions);
  const std::size_t vertices = mesh.vertexCount();
  std::filesystem::create_directories(folder);
  const auto project = writeProject(mesh, folder);
  if (!window.openFile(ui::toQString(project))) return false;
  ui::Document& document = window.document();
  document.display().setProxySetting(-1);
  if (!serveUntil([&] { return document.deformer() && !document.weights().computing(); }, 900) ||
      !serveUntil([&] { return !document.display().displayProxy().building(); }, 900)) {
    std::printf("| %s | %zu | the weights or the proxy did not finish | | | | | | |\n", spec.label.c_str(), vertices);
    return false;
  }
  auto* canvas = window.viewport().findChild<QOpenGLWidget*>();
  if (!canvas) {
    std::fprintf(stderr, "posemls_bench_window: the viewport has no QOpenGLWidget (run with QT_QPA_PLATFORM=xcb)\n");
    return false;
  }
  LatencyProbe probe(*canvas);
  const int handle = std::max(0, document.rig().find("forearm.L"));
  const bool proxy = document.display().displayProxy().ready();
  bool shown = printRow(spec.label, vertices,
                        dragRing(window, input, probe, handle, proxy ? "drag the ring, proxy" : "drag the ring (no proxy)", 120));
  if (spec.fullDrag && proxy) {
    document.display().setProxySetting(0);
    shown &= printRow(spec.label, vertices, dragRing(window, input, probe, handle, "drag the ring, full mesh", 120));
    document.display().setProxySetting(-1);
  }
  if (spec.typing) {
    shown &= printRow(spec.label, vertices, typeRotations(window, input, probe, handle, 3));
    shown &= printRow(spec.label, vertices, scrub(window, input, probe, 120));
    shown &= printRow(spec.label, vertices, play(window, input, probe, 3.0, proxy ? "playback, proxy" : "playback (no proxy)"));
    if (spec.fullDrag && proxy) {
      document.display().setProxySetting(0);
      shown &= printRow(spec.label, vertices, play(window, input, probe, 3.0, "playback, full mesh"));
      document.display().setProxySetting(-1);
    }
  }
  return shown;
}

}  // namespace
}  // namespace posemls::bench

int main(int argc, char** argv) {
  using namespace posemls::bench;
  bool quick = false;
  std::string only;
  for (int i = 1; i < argc; ++i) {
    if (!std::strcmp(argv[i], "--quick")) quick = true;
    else if (!std::strcmp(argv[i], "--only") && i + 1 < argc)
      only = argv[++i];
    else {
      std::fprintf(stderr, "usage: posemls_bench_window [--quick] [--only LABEL]\n");
      return 2;
    }
  }
  // As the application starts (app/gui/main.cpp): the views' format, then the samples the
  // automatic antialiasing chooses for this renderer.
  QSurfaceFormat::setDefaultFormat(posemls::ui::MeshRenderer::surfaceFormat());
  QApplication app(argc, argv);
  const int samples = posemls::ui::applyRendererChoicesAtStart();
  if (QGuiApplication::platformName() != QLatin1String("xcb")) {
    std::fprintf(stderr, "posemls_bench_window: needs X (QT_QPA_PLATFORM=xcb under xvfb-run), not '%s'\n",
                 qPrintable(QGuiApplication::platformName()));
    return 2;
  }
  try {
    XTestInput input;
    posemls::ui::MainWindow window;
    window.setErrorReporter([](const QString& title, const QString& message) {
      std::fprintf(stderr, "posemls_bench_window: %s: %s\n", qPrintable(title), qPrintable(message));
    });
    window.setSaveQuestion([](const QString&) { return QMessageBox::Discard; });
    window.setDiskChangeQuestion([](const QString& text) {
      std::fprintf(stderr, "posemls_bench_window: unexpected disk-change question: %s\n", qPrintable(text));
      return posemls::ui::DiskChangeAnswer::KeepMine;
    });
    QTemporaryDir folder;
    window.resize(1280, 860);
    window.move(0, 0);
    window.show();
    window.activateWindow();
    serveFor(0.5);
    const QSize screen = window.screen()->size();
    std::printf("window %d x %d on a %d x %d screen, viewport %d x %d, %d samples\n\n", window.width(), window.height(),
                screen.width(), screen.height(), window.viewport().width(), window.viewport().height(), samples);
    std::printf("| mesh | vertices | action | inputs shown | p50 ms | p95 ms | max ms | frames/s | frame ms |\n"
        "|---|---|---|---|---|---|---|---|---|\n");
    const std::vector<SceneSpec> scenes =
        quick ? std::vector<SceneSpec>{{"armadillo 14k", "armadillo_14k.obj", 0, false, true}}
              : std::vector<SceneSpec>{{"armadillo 14k", "armadillo_14k.obj", 0, false, true},
                                       {"armadillo 43k", "armadillo.obj", 0, true, true},
                                       {"armadillo 14k x1", "armadillo_14k.obj", 1, true, true},
                                       {"armadillo x2", "armadillo.obj", 2, true, false},
                                       {"armadillo x3", "armadillo.obj", 3, false, false}};
    int failures = 0;
    for (std::size_t i = 0; i < scenes.size(); ++i)
      if (scenes[i].label.find(only) != std::string::npos &&
          !runScene(window, input, scenes[i], posemls::ui::toPath(folder.path()) / std::to_string(i)))
        ++failures;
    return failures == 0 ? 0 : 1;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "posemls_bench_window: %s\n", e.what());
    return 1;
  }
}
