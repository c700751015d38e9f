// The animation side of the window over a real Document: the timeline follows the
// document's clip and frame, insert key and auto key go through the undo stack, playback
// moves the document, exports write valid files, a crashed session's autosave comes back.

#include <gtest/gtest.h>

#include <QAction>
#include <QDoubleSpinBox>
#include <QLabel>
#include <QMainWindow>
#include <QMenuBar>
#include <QTest>
#include <QUndoStack>

#include <sys/wait.h>
#include <unistd.h>
#include "actions/export_actions.h"
#include "common/eigen_qt.h"
#include "dialogs/export_dialog.h"
#include "document/display_state.h"
#include "document/document.h"
#include "gltf_validator.h"
#include "posemls/mesh/mesh_io.h"
#include "test_paths.h"
#include "timeline/animation_controller.h"
#include "timeline/playback_controller.h"
#include "timeline/timeline_dock.h"
#include "window/session_recovery.h"

namespace posemls::ui {
namespace {

const QString kExample = QStringLiteral(POSEMLS_SOURCE_DIR "/examples/01_figure_wave/figure_wave.posemls");

struct Window {
  QMainWindow window;
  Document document;
  QStringList errors;
  std::unique_ptr<AnimationController> controller;
  std::unique_ptr<SessionRecovery> session;
  std::unique_ptr<ExportActions> exports;

  /// Autosaves into a fresh scratch folder `scratch`, or into `folder` when given.
  explicit Window(const std::string& scratch, qint64 pid = 0, const QString& folder = {}) {
    window.menuBar()->addMenu("&File")->addAction("&Quit")->setShortcut(QKeySequence::Quit);
    window.menuBar()->addMenu("&Help");
    const ErrorReporter report = [this](const QString& title, const QString& message) { errors << title + ": " + message; };
    controller = std::make_unique<AnimationController>(window, document, report);
    session = std::make_unique<SessionRecovery>(
        window, document, report, RecoveryStore(folder.isEmpty() ? toQString(test::scratchDir(scratch)) : folder, pid));
    exports = std::make_unique<ExportActions>(window, document, report, [this] { session->autosaveNow(); });
    window.show();
  }
  bool waitForWeights() {
    return QTest::qWaitFor([&] { return document.deformer() != nullptr; }, 30000);
  }
  int handle(const char* name) const { return document.rig().find(name); }
};

TEST(AnimationController, TheTimelineFollowsTheDocument) {
  Window w("anim_follow");
  w.document.open(kExample);
  TimelineDock* dock = w.controller->timelineDock();
  EXPECT_EQ(dock->playback()->currentFrame(), w.document.currentFrame());
  dock->playback()->setCurrentFrame(15.0);
  EXPECT_EQ(w.document.currentFrame(), 15.0);
  const Pose expected = sampleClip(w.document.clip(), w.document.rig(), 15.0);
  const int forearm = w.handle("forearm.L");
  ASSERT_GE(forearm, 0);
  EXPECT_TRUE(w.document.pose().locals[std::size_t(forearm)].rotation.isApprox(expected.locals[std::size_t(forearm)].rotation));
  w.document.setCurrentFrame(40.0);
  EXPECT_EQ(dock->playback()->currentFrame(), 40.0);
  // The menus: File > Export, a Playback menu before Help, Help > Keyboard Shortcuts.
  QStringList titles;
  for (QAction* a : w.window.menuBar()->actions()) titles << a->text().remove('&');
  EXPECT_EQ(titles, (QStringList{"File", "Playback", "Help"}));
}

TEST(AnimationController, InsertKeyKeysTheSelectedHandleAsOneUndoStep) {
  Window w("anim_insert_key");
  w.document.open(kExample);
  w.controller->timelineDock()->autoKeyAction()->setChecked(false);
  EXPECT_FALSE(w.document.autoKey());
  const int head = w.handle("head");
  w.document.setSelection({head});
  w.document.setCurrentFrame(33.0);
  Pose pose = w.document.pose();
  pose.locals[std::size_t(head)].rotation = Eigen::Quaternionf(Eigen::AngleAxisf(0.5f, Eigen::Vector3f::UnitY()));
  w.document.setPose(pose, "Rotate");
  const Clip before = w.document.clip();
  w.controller->timelineDock()->insertKeyAction()->trigger();
  const auto& keys = w.document.clip().tracks.at("head").rotation;
  const auto key = std::find_if(keys.begin(), keys.end(), [](const auto& k) { return std::abs(k.frame - 33.0) < 1e-9; });
  ASSERT_NE(key, keys.end());
  EXPECT_TRUE(key->value.isApprox(pose.locals[std::size_t(head)].rotation));
  EXPECT_EQ(w.document.clip().tracks.size(), before.tracks.size()) << "only the selected handle was keyed";
  w.document.undoStack()->undo();
  EXPECT_TRUE(clipsEqual(w.document.clip(), before));
  EXPECT_TRUE(w.errors.isEmpty()) << w.errors.join("\n").toStdString();
}

TEST(AnimationController, PlaybackMovesTheDocumentAndShowsTheFps) {
  Window w("anim_playback");
  w.document.open(kExample);
  ASSERT_TRUE(w.waitForWeights());
  w.document.setCurrentFrame(0.0);
  w.controller->timelineDock()->playback()->play();
  QTest::qWait(700);  // the achieved fps is measured over half a second
  EXPECT_GT(w.document.currentFrame(), 6.0);
  auto* fps = w.window.findChild<QLabel*>("playbackFpsLabel");
  ASSERT_NE(fps, nullptr);
  EXPECT_TRUE(fps->isVisible());
  EXPECT_TRUE(fps->text().contains("fps"));
  w.controller->timelineDock()->playback()->pause();
}

TEST(AnimationController, ExportsThePoseAndTheAnimation) {
  Window w("anim_exports");
  const auto dir = test::scratchDir("anim_exports_out");
  w.document.open(kExample);
  ASSERT_TRUE(w.waitForWeights());
  ASSERT_TRUE(w.exports->exportPoseAsMesh(toQString(dir / "pose.obj")));
  const Mesh pose = loadMesh(dir / "pose.obj");
  ASSERT_EQ(pose.vertexCount(), w.document.display().positions().size());
  EXPECT_LT((pose.positions[100] - w.document.display().positions()[100]).norm(), 1e-5f);

  w.exports->exportGltfAction()->trigger();
  ExportDialog* dialog = w.exports->exportDialog();
  ASSERT_NE(dialog, nullptr) << w.errors.join("\n").toStdString();
  dialog->setPath(toQString(dir / "wave.glb"));
  dialog->startExport();
  ASSERT_TRUE(QTest::qWaitFor([&] { return !dialog->exporting(); }, 60000));
  ASSERT_TRUE(dialog->lastReport()) << dialog->lastError().toStdString();
  EXPECT_VALID_GLTF(dir / "wave.glb");
  EXPECT_TRUE(QFileInfo::exists(w.session->recovery().recoveryPath())) << "an export autosaves";
  dialog->close();
}

TEST(AnimationController, ACrashedSessionsAutosaveIsRecovered) {
  const auto projectDir = test::scratchDir("anim_recovery_project");
  const QString folder = toQString(test::scratchDir("anim_recovery"));
  std::filesystem::copy_file(POSEMLS_SOURCE_DIR "/examples/01_figure_wave/figure_wave.posemls", projectDir / "shot.posemls");
  const pid_t crashed = fork();  // a process id that is no longer running
  if (crashed == 0) _exit(0);
  waitpid(crashed, nullptr, 0);
  Clip edited;
  {
    Window before("", crashed, folder);  // the session that "crashes"
    before.document.open(toQString(projectDir / "shot.posemls"));
    before.controller->timelineDock()->endFrameBox()->setValue(90);  // an unsaved edit
    edited = before.document.clip();
    ASSERT_EQ(edited.endFrame, 90);
    before.session->autosaveNow();
  }  // gone without endSession(): its recovery file stays

  Window after("", 0, folder);
  int asked = 0;
  ASSERT_TRUE(after.session->offerRecovery([&](const RecoveryCandidate& c) {
    ++asked;
    EXPECT_EQ(c.originalPath, toQString(projectDir / "shot.posemls"));
    return true;
  }));
  EXPECT_EQ(asked, 1);
  EXPECT_EQ(after.document.filePath(), toQString(projectDir / "shot (recovered).posemls"));
  EXPECT_TRUE(clipsEqual(after.document.clip(), edited));
  EXPECT_GT(after.document.restMesh().vertexCount(), 1000u) << "the figure is back";
  EXPECT_TRUE(after.session->recovery().orphans().empty()) << "offered once";
  after.session->endSession();
  EXPECT_FALSE(QFileInfo::exists(after.session->recovery().recoveryPath()));
}

}  // namespace
}  // namespace posemls::ui
