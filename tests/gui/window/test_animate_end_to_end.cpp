// Issue 8's end to end: what a person does to animate the example, through the real
// window: select the forearm, key it at frame 0, go to frame 30, rotate it with the gizmo,
// key it, scrub to 15 (it is half-way, per the bezier ease), play, export a GLB through the
// dialog (validator and round trip), undo everything. Then auto key, recovery after a
// crash, and a project whose mesh went missing.

#include <gtest/gtest.h>

#include <QAction>
#include <QPushButton>
#include <QUndoStack>

#include <sys/wait.h>
#include <unistd.h>
#include "dialogs/export_dialog.h"
#include "document/display_state.h"
#include "gltf_playback.h"
#include "gltf_validator.h"
#include "posemls/animation/pose_evaluation.h"
#include "posemls/mesh/mesh_io.h"
#include "posing_fixture.h"
#include "test_paths.h"
#include "timeline/animation_controller.h"
#include "timeline/playback_controller.h"
#include "timeline/timeline_dock.h"
#include "timeline/timeline_widget.h"

namespace posemls::ui {
namespace {

class Animate : public test::WindowFixture {
 protected:
  void SetUp() override {
    WindowFixture::SetUp();
    openExample();
    ASSERT_TRUE(waitForWeights());
  }
  TimelineDock& dock() { return *window_.animation().timelineDock(); }
  float degreesOf(int index) {
    return Eigen::AngleAxisf(document().pose().locals[std::size_t(index)].rotation).angle() * 57.2957795f;
  }
  void scrubTo(double frame) {
    TimelineWidget* timeline = dock().timeline();
    const QPoint at(int(std::lround(timeline->xForFrame(frame))), timeline->rulerRect().center().y());
    QTest::mouseClick(timeline, Qt::LeftButton, Qt::NoModifier, at);
  }
};

TEST_F(Animate, KeyRotateScrubPlayExportAndUndoEverything) {
  const Clip startClip = document().clip();
  const auto startPositions = document().display().positions();
  const double startFrame = document().currentFrame();
  dock().autoKeyAction()->setChecked(false);  // keys only where the user asks
  const int forearm = handle("forearm.R");
  ASSERT_FALSE(document().clip().tracks.count("forearm.R")) << "the example leaves the right forearm unkeyed";

  click(handlePixel(forearm));
  ASSERT_EQ(document().selection(), std::vector<int>{forearm});
  EXPECT_EQ(dock().timeline()->handleFilter(), QStringList{"forearm.R"}) << "the timeline shows the selection's keys";

  scrubTo(0.0);
  EXPECT_EQ(document().currentFrame(), 0.0);
  key(Qt::Key_I);
  ASSERT_TRUE(document().clip().tracks.count("forearm.R")) << "I keys the selected handle";

  scrubTo(30.0);
  EXPECT_EQ(document().currentFrame(), 30.0);
  window_.findChild<QAction*>("rotateGizmoAction")->trigger();
  dragViewRing(1.0472f);
  const float turned = degreesOf(forearm);
  EXPECT_NEAR(turned, 60.0f, 5.0f);
  key(Qt::Key_I);
  const auto& rotation = document().clip().tracks.at("forearm.R").rotation;
  ASSERT_EQ(rotation.size(), 2u);
  EXPECT_EQ(rotation[1].frame, 30.0);

  scrubTo(15.0);
  EXPECT_EQ(document().currentFrame(), 15.0);
  // Two bezier keys with flat ends ease along the slerp path: at the middle, half the angle.
  EXPECT_NEAR(degreesOf(forearm), turned / 2.0f, 0.5f);

  key(Qt::Key_Space);
  EXPECT_TRUE(dock().playback()->isPlaying());
  QTest::qWait(300);
  key(Qt::Key_Space);
  EXPECT_FALSE(dock().playback()->isPlaying());
  EXPECT_GT(document().currentFrame(), 15.0) << "playback advanced the frames";

  const auto file = test::scratchDir("gui_e2e_export") / "wave.glb";
  window_.exports().exportGltfAction()->trigger();
  ExportDialog* dialog = window_.exports().exportDialog();
  ASSERT_NE(dialog, nullptr);
  dialog->setPath(toQString(file));
  QTest::mouseClick(dialog->exportButton(), Qt::LeftButton);
  ASSERT_TRUE(QTest::qWaitFor([&] { return !dialog->exporting(); }, 60000));
  ASSERT_TRUE(dialog->lastReport()) << dialog->lastError().toStdString();
  EXPECT_VALID_GLTF(file);
  const auto playback = test::loadMorphPlayback(test::loadGltfModel(file));
  std::vector<Eigen::Vector3f> expected(document().restMesh().vertexCount());
  const auto box = boundingBox(document().restMesh().positions);
  for (double frame : {0.0, 15.0, 30.0, 47.0}) {
    evaluateFrame(*document().deformer(), document().rig(), document().clip(), frame, expected);
    EXPECT_LE(test::maxDistance(playback.positionsAt(frame / document().clip().fps), expected),
              1.001e-3 * (box.max - box.min).norm())
        << "frame " << frame;
  }
  dialog->close();

  while (document().undoStack()->canUndo()) document().undoStack()->undo();
  EXPECT_TRUE(clipsEqual(document().clip(), startClip)) << "undo restores the clip";
  document().setCurrentFrame(startFrame);
  EXPECT_EQ(document().display().positions(), startPositions) << "and the shape";
  EXPECT_TRUE(document().undoStack()->isClean());
}

TEST_F(Animate, AutoKeyKeysEveryPoseChangeOnTheCurrentFrame) {
  ASSERT_TRUE(dock().autoKeyAction()->isChecked()) << "on by default";
  const int head = handle("head");
  click(handlePixel(head));
  scrubTo(40.0);
  const std::size_t keysBefore = document().clip().tracks.at("head").rotation.size();
  key(Qt::Key_R);
  key(Qt::Key_Z);
  QTest::keyClicks(&viewport(), "25");
  key(Qt::Key_Return);
  const auto& keys = document().clip().tracks.at("head").rotation;
  EXPECT_EQ(keys.size(), keysBefore + 1);
  EXPECT_TRUE(std::any_of(keys.begin(), keys.end(), [](const auto& k) { return k.frame == 40.0; }));
  document().undoStack()->undo();
  EXPECT_EQ(document().clip().tracks.at("head").rotation.size(), keysBefore) << "one undo step removes pose and key";

  dock().autoKeyAction()->setChecked(false);
  EXPECT_FALSE(document().autoKey());
  key(Qt::Key_R);
  key(Qt::Key_Z);
  QTest::keyClicks(&viewport(), "25");
  key(Qt::Key_Return);
  EXPECT_EQ(document().clip().tracks.at("head").rotation.size(), keysBefore) << "auto key off: the pose only";
}

TEST(AnimateRecovery, AStartAfterACrashOffersTheAutosaveBack) {
  const auto projectDir = test::scratchDir("gui_e2e_recovery");
  std::filesystem::copy_file(POSEMLS_EXAMPLE_PROJECT, projectDir / "wave.posemls");
  const pid_t crashed = fork();  // the crashed session: a process that is gone
  if (crashed == 0) _exit(0);
  waitpid(crashed, nullptr, 0);
  Project project = loadProject(projectDir / "wave.posemls");
  project.clip().endFrame = 75;  // the unsaved change the crash would have lost
  RecoveryStore(RecoveryStore().folder(), crashed).write(project, toQString(projectDir / "wave.posemls"));

  MainWindow window;
  QStringList errors;
  window.setErrorReporter([&](const QString& t, const QString& m) { errors << t + ": " + m; });
  window.setSaveQuestion([](const QString&) { return QMessageBox::Discard; });
  int asked = 0;
  window.setRecoveryQuestion([&](const RecoveryCandidate&) { return ++asked > 0; });
  window.openStartupFile(QString());
  EXPECT_EQ(asked, 1);
  EXPECT_TRUE(errors.isEmpty()) << errors.join("\n").toStdString();
  EXPECT_EQ(window.document().filePath(), toQString(projectDir / "wave (recovered).posemls"));
  EXPECT_EQ(window.document().clip().endFrame, 75);
  window.close();
  EXPECT_FALSE(QFileInfo::exists(window.recovery().recovery().recoveryPath())) << "a clean exit leaves none";
}

TEST(AnimateMissingMesh, TheUserLocatesAMeshThatMoved) {
  const auto dir = test::scratchDir("gui_e2e_missing_mesh");
  Mesh bar = loadMesh(POSEMLS_SOURCE_DIR "/tests/data/meshes/cube_quads.obj");
  saveMesh(bar, dir / "cube.obj");
  saveProject(newProject(dir / "cube.obj", Rig{}, dir / "box.posemls"), dir / "box.posemls");
  std::filesystem::create_directories(dir / "moved");
  std::filesystem::rename(dir / "cube.obj", dir / "moved" / "cube.obj");

  MainWindow window;
  QStringList errors;
  window.setErrorReporter([&](const QString& t, const QString& m) { errors << t + ": " + m; });
  window.setSaveQuestion([](const QString&) { return QMessageBox::Discard; });
  QString told;
  window.setMeshProblemQuestion([&](const ProjectMeshCheck& check) {
    told = QString::fromStdString(check.message);
    return MeshProblemAnswer{MeshProblemAnswer::Choice::Cancel, {}};
  });
  EXPECT_FALSE(window.openFile(toQString(dir / "box.posemls"))) << "cancelled";
  EXPECT_TRUE(told.contains("cube.obj") && told.contains("not there")) << told.toStdString();
  window.setMeshProblemQuestion([&](const ProjectMeshCheck&) {
    return MeshProblemAnswer{MeshProblemAnswer::Choice::Locate, toQString(dir / "moved" / "cube.obj")};
  });
  ASSERT_TRUE(window.openFile(toQString(dir / "box.posemls"))) << errors.join("\n").toStdString();
  EXPECT_EQ(window.document().restMesh().vertexCount(), bar.vertexCount());
  EXPECT_FALSE(window.document().undoStack()->isClean()) << "the relinked project is unsaved";
  EXPECT_EQ(window.document().meshPath(), toQString(dir / "moved" / "cube.obj"));
}

}  // namespace
}  // namespace posemls::ui
