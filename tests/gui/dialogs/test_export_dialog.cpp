// File > Export glTF's dialog: exports on a worker thread while the window keeps
// responding, the file validates and plays back the clip, cancel leaves no file, the
// choices are remembered.

#include <gtest/gtest.h>

#include <QComboBox>
#include <QProgressBar>
#include <QPushButton>
#include <QSignalSpy>
#include <QTest>

#include "common/eigen_qt.h"
#include "dialogs/export_dialog.h"
#include "figure_scene.h"
#include "gltf_playback.h"
#include "gltf_validator.h"
#include "posemls/animation/pose_evaluation.h"
#include "posemls/figure/figure.h"
#include "posemls/project/project.h"
#include "posemls/rig/rig_io.h"
#include "test_clips.h"
#include "test_paths.h"

namespace posemls::ui {
namespace {

const test::FigureScene& scene() { return test::smallFigureScene(); }

/// Counts the events the window services while the dialog exports: a chain of queued
/// calls, each posting the next while the export runs. Work on the GUI thread would let
/// none through until it ended; work on a worker lets them through all along. No clock:
/// a loaded machine slows both sides alike (a wall-clock bound here once failed under
/// ctest -j2 with other work running).
class EventLoopProbe {
 public:
  /// Start once the export has started.
  explicit EventLoopProbe(ExportDialog& dialog) : dialog_(dialog) { post(); }
  int serviced() const { return serviced_; }

 private:
  void post() {
    QMetaObject::invokeMethod(
        &dialog_,
        [this] {
          if (!dialog_.exporting()) return;
          ++serviced_;
          post();
        },
        Qt::QueuedConnection);
  }
  ExportDialog& dialog_;
  int serviced_ = 0;
};

/// Waits for the dialog's export to end.
void waitForExport(ExportDialog& dialog, int timeoutMs = 60000) {
  const bool ended = QTest::qWaitFor([&] { return !dialog.exporting(); }, timeoutMs);
  EXPECT_TRUE(ended) << "the export did not end";
}

TEST(ExportDialog, ExportsAValidFileThatPlaysBackTheClip) {
  const test::FigureScene& s = scene();
  const Clip clip = test::swingClip(s.rig, 31, 21);
  const auto file = test::scratchDir("gui_export_dialog") / "figure.glb";
  ExportDialog dialog(s.mesh, *s.deformer, s.rig, {clip}, toQString(file));
  dialog.setPath(toQString(file));
  GltfExportOptions options;
  options.handles = true;
  dialog.setOptions(options);
  EXPECT_TRUE(dialog.sizeEstimate().contains("per target")) << dialog.sizeEstimate().toStdString();
  QSignalSpy exported(&dialog, &ExportDialog::exported);
  dialog.show();
  QTest::mouseClick(dialog.exportButton(), Qt::LeftButton);
  ASSERT_TRUE(dialog.exporting()) << "the export ran inside the click: the window froze for all of it";
  EventLoopProbe probe(dialog);
  waitForExport(dialog);
  ASSERT_EQ(exported.count(), 1) << dialog.lastError().toStdString();
  ASSERT_TRUE(dialog.lastReport());
  EXPECT_EQ(dialog.lastReport()->frames, 31u);
  EXPECT_EQ(dialog.progressBar()->value(), dialog.progressBar()->maximum());
  EXPECT_GE(probe.serviced(), 3) << "the window serviced no events while baking";
  EXPECT_VALID_GLTF(file);
  const auto playback = test::loadMorphPlayback(test::loadGltfModel(file));
  std::vector<Eigen::Vector3f> expected(s.mesh.vertexCount());
  evaluateFrame(*s.deformer, s.rig, clip, 12.0, expected);
  const auto box = boundingBox(s.mesh.positions);
  EXPECT_LE(test::maxDistance(playback.positionsAt(12.0 / 30.0), expected), 1.001e-3 * (box.max - box.min).norm());
}

TEST(ExportDialog, CancelStopsALongBakeAndWritesNothing) {
  const test::FigureScene& s = scene();
  const Clip clip = test::swingClip(s.rig, 3000, 22);  // long enough to still run when cancelled
  const auto file = test::scratchDir("gui_export_cancel") / "long.glb";
  ExportDialog dialog(s.mesh, *s.deformer, s.rig, {clip}, toQString(file));
  dialog.setPath(toQString(file));
  QSignalSpy failed(&dialog, &ExportDialog::exportFailed);
  QSignalSpy progressed(dialog.progressBar(), &QProgressBar::valueChanged);
  dialog.startExport();
  ASSERT_TRUE(dialog.exporting());
  EventLoopProbe probe(dialog);
  EXPECT_FALSE(dialog.exportButton()->isEnabled());
  EXPECT_TRUE(dialog.cancelButton()->isEnabled());
  ASSERT_TRUE(QTest::qWaitFor([&] { return dialog.progressBar()->value() > 0; }, 30000)) << "no progress shown";
  QTest::mouseClick(dialog.cancelButton(), Qt::LeftButton);
  waitForExport(dialog);
  EXPECT_GE(probe.serviced(), 3) << "the window serviced no events while baking";
  ASSERT_EQ(failed.count(), 1);
  EXPECT_TRUE(dialog.lastError().contains("cancelled"));
  EXPECT_FALSE(dialog.lastReport());
  EXPECT_FALSE(std::filesystem::exists(file));
  EXPECT_TRUE(dialog.exportButton()->isEnabled());
}

TEST(ExportDialog, FailuresAreReportedWithCoresMessage) {
  const test::FigureScene& s = scene();
  const Clip clip = test::swingClip(s.rig, 5, 23);
  const auto dir = test::scratchDir("gui_export_failure");
  ExportDialog dialog(s.mesh, *s.deformer, s.rig, {clip}, toQString(dir / "x.fbx"));
  dialog.setPath(toQString(dir / "x.fbx"));
  dialog.startExport();
  waitForExport(dialog);
  EXPECT_TRUE(dialog.lastError().contains("expected .glb or .gltf")) << dialog.lastError().toStdString();
}

TEST(ExportDialog, RemembersTheLastChoices) {
  const test::FigureScene& s = scene();
  const Clip clip = test::swingClip(s.rig, 9, 24);
  const auto dir = test::scratchDir("gui_export_settings");
  {
    ExportDialog dialog(s.mesh, *s.deformer, s.rig, {clip}, toQString(dir / "first.gltf"));
    dialog.setPath(toQString(dir / "first.gltf"));
    GltfExportOptions options;
    options.targets = TargetEncoding::PerFrame;
    options.frameStep = 2;
    options.normals = false;
    options.maxTargets = 100;
    dialog.setOptions(options);
    EXPECT_TRUE(dialog.sizeEstimate().contains("5 frames")) << dialog.sizeEstimate().toStdString();
    dialog.startExport();
    waitForExport(dialog);
    ASSERT_TRUE(dialog.lastReport()) << dialog.lastError().toStdString();
  }
  ExportDialog again(s.mesh, *s.deformer, s.rig, {clip}, toQString(dir / "second.glb"));
  const GltfExportOptions remembered = again.options();
  EXPECT_EQ(remembered.targets, TargetEncoding::PerFrame);
  EXPECT_EQ(remembered.frameStep, 2);
  EXPECT_FALSE(remembered.normals);
  EXPECT_EQ(remembered.maxTargets, 100u);
  EXPECT_EQ(again.path(), toQString(dir / "second.gltf")) << "the remembered folder and format, the scene's name";
}

}  // namespace
}  // namespace posemls::ui
