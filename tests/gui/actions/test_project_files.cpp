// Projects through the window: Save As and reopen give the same scene, the title shows
// unsaved changes, closing asks (through the injectable question) and honours Cancel.

#include <gtest/gtest.h>

#include <QAction>

#include "actions/project_actions.h"
#include "common/eigen_qt.h"
#include "document/display_state.h"
#include "document/weights_service.h"
#include "gui_test_support.h"
#include "posing_fixture.h"

namespace posemls::ui {
namespace {

class ProjectFiles : public test::WindowFixture {};

TEST_F(ProjectFiles, SaveAsAndReopenGiveTheSameScene) {
  openExample();
  EXPECT_FALSE(window_.isWindowModified());
  const int head = handle("head");
  Pose pose = document().pose();
  pose.locals[std::size_t(head)].rotation =
      Eigen::Quaternionf(Eigen::AngleAxisf(0.4f, Eigen::Vector3f::UnitY())) * pose.locals[std::size_t(head)].rotation;
  document().setPose(pose, "turn the head");
  EXPECT_TRUE(window_.isWindowModified());
  EXPECT_TRUE(window_.windowTitle().contains("[*]"));
  const auto dir = test::scratchDir("gui_project_files");
  const QString path = toQString(dir / "wave.posemls");
  window_.projectActions().setPathChooser([&](const QString&) { return path; });
  ASSERT_TRUE(window_.projectActions().saveAs());
  EXPECT_FALSE(window_.isWindowModified());
  EXPECT_EQ(document().filePath(), path);
  EXPECT_TRUE(window_.recentFiles().value(0).endsWith("wave.posemls"));
  const auto positions = document().display().positions();
  const Pose saved = document().pose();

  MainWindow other;
  other.setErrorReporter([this](const QString& t, const QString& m) { errors_ << t + ": " + m; });
  ASSERT_TRUE(other.openFile(path));
  EXPECT_EQ(other.document().rig().handles.size(), document().rig().handles.size());
  EXPECT_DOUBLE_EQ(other.document().currentFrame(), document().currentFrame());
  ASSERT_EQ(other.document().pose().locals.size(), saved.locals.size());
  for (std::size_t i = 0; i < saved.locals.size(); ++i) {
    EXPECT_TRUE(other.document().pose().locals[i].rotation.isApprox(saved.locals[i].rotation, 1e-6f)) << i;
  }
  float moved = maxMove(positions, other.document().display().positions());
  EXPECT_LT(moved, 1e-5f) << "the same posed mesh";
  EXPECT_NEAR(other.viewport().camera().distance(), viewport().camera().distance(), 1e-3f) << "the view is restored";
}

TEST_F(ProjectFiles, ClosingWithChangesAsksAndCancelKeepsTheWindow) {
  openExample();
  QStringList asked;
  QMessageBox::StandardButton answer = QMessageBox::Cancel;
  window_.setSaveQuestion([&](const QString& text) {
    asked << text;
    return answer;
  });
  EXPECT_TRUE(window_.close()) << "nothing to save: no question";
  EXPECT_TRUE(asked.isEmpty());
  window_.show();
  Pose pose = document().pose();
  pose.locals[0].translation.y() += 0.05f;
  document().setPose(pose, "nudge");
  EXPECT_FALSE(window_.close());
  ASSERT_EQ(asked.size(), 1);
  EXPECT_TRUE(asked[0].contains("figure_wave.posemls")) << asked[0].toStdString();
  EXPECT_TRUE(window_.isVisible());
  answer = QMessageBox::Discard;
  EXPECT_TRUE(window_.close());
  EXPECT_EQ(asked.size(), 2);
}

TEST_F(ProjectFiles, SavingAMeshMadeInCodeReportsWhy) {
  document().setMesh(test::uvSphere(8, 12), {}, "ball");
  window_.projectActions().setPathChooser(
      [](const QString&) { return toQString(test::scratchDir("gui_project_files_code") / "ball.posemls"); });
  EXPECT_FALSE(window_.projectActions().save());
  ASSERT_EQ(errors_.size(), 1);
  EXPECT_TRUE(errors_[0].contains("no file")) << errors_[0].toStdString();
  errors_.clear();
}

TEST_F(ProjectFiles, ImportingAMeshKeepsTheRig) {
  openExample();
  const auto handles = document().rig().handles.size();
  const QString mesh = test::writeTextFile(test::scratchDir("gui_project_import") / "tri.obj", test::triangleObj());
  ASSERT_TRUE(window_.projectActions().importMesh(mesh));
  EXPECT_EQ(document().restMesh().vertexCount(), 3u);
  EXPECT_EQ(document().rig().handles.size(), handles);
  EXPECT_TRUE(window_.isWindowModified());
  EXPECT_TRUE(QTest::qWaitFor([&] { return !document().weights().computing(); }, 30000));
}

}  // namespace
}  // namespace posemls::ui
