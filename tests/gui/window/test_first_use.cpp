// The window as a new user finds it (issue 34), each as a person does it: a dock used
// first, then keys to whatever has the focus. Mirror Chain names a hand-drawn chain's
// side and mirrors across the character's plane; Save As proposes the mesh's folder; the
// status line names a mesh's pieces before anything else; the Graph Editor and Undo
// History open without pushing the window past its screen, and a saved layout from before
// does not bring that back. (Shift+B's Esc: tools/test_rig_building.cpp.)

#include <gtest/gtest.h>

#include <QAction>
#include <QDockWidget>
#include <QScreen>
#include <QSettings>
#include <QStatusBar>

#include "actions/project_actions.h"
#include "gui_test_support.h"
#include "posemls/mesh/mesh_io.h"
#include "posemls/rig/rig_fit.h"
#include "posemls/rig/rig_io.h"
#include "posing_fixture.h"
#include "test_paths.h"

namespace posemls::ui {
namespace {

class FirstUse : public test::WindowFixture {
 protected:
  /// Three balls side by side, one of them cut open: pieces and a hole.
  QString piecesFile(const std::filesystem::path& dir) {
    Mesh mesh;
    for (int k = 0; k < 3; ++k) {
      const Mesh ball = test::uvSphere(12, 16, 0.3f, Eigen::Vector3f(0.8f * float(k), 0.5f, 0));
      const auto first = std::uint32_t(mesh.positions.size());
      mesh.positions.insert(mesh.positions.end(), ball.positions.begin(), ball.positions.end());
      for (std::size_t t = k == 2 ? 4 : 0; t < ball.triangles.size(); ++t)
        mesh.triangles.push_back({ball.triangles[t][0] + first, ball.triangles[t][1] + first, ball.triangles[t][2] + first});
    }
    const auto path = dir / "three_balls.obj";
    saveMesh(mesh, path);
    return toQString(path);
  }
};

TEST_F(FirstUse, MirrorChainNamesAHandDrawnChainsSideAndMirrorsAcrossTheCharacter) {
  // The shared human moved 5 cm along x: its symmetry plane is x = 0.05, not the file's 0.
  const auto source = test::sharedMesh("human_man.obj");
  if (!std::filesystem::exists(source)) GTEST_SKIP() << "needs " << source;
  Mesh human = loadMesh(source);
  for (Eigen::Vector3f& p : human.positions) p.x() += 0.05f;
  const auto path = test::scratchDir("gui_first_use_mirror") / "human_off_centre.obj";
  saveMesh(human, path);
  ASSERT_TRUE(window_.openFile(toQString(path)));
  const Rig fitted = fitRig(loadRig(test::sourceDir() / "rigs" / "biped.json"), document().restMesh()).rig;
  // A chain as a user draws it: the left arm's two bones, named without a side, in a rig
  // that never set its plane.
  Rig drawn;
  for (const char* name : {"upper_arm.L", "forearm.L"}) {
    RigHandle h = fitted.handles[std::size_t(fitted.find(name))];
    h.name = std::string(name).substr(0, std::string(name).size() - 2);
    h.parent = drawn.handles.empty() ? -1 : 0;
    drawn.handles.push_back(h);
  }
  document().setRig(drawn, "draw an arm");
  document().setSelection({0});
  const int steps = document().undoStack()->count();
  useADockThenTheView();
  window_.findChild<QAction*>("mirrorChainAction")->trigger();
  EXPECT_TRUE(errors_.isEmpty()) << errors_.join("\n").toStdString();
  const Rig& rig = document().rig();
  ASSERT_EQ(rig.handles.size(), 4u);
  EXPECT_GE(rig.find("upper_arm.L"), 0) << "named by the side it lies on";
  const int mirrored = rig.find("upper_arm.R");
  ASSERT_GE(mirrored, 0);
  const RigHandle& right = fitted.handles[std::size_t(fitted.find("upper_arm.R"))];
  EXPECT_NEAR(rig.handles[std::size_t(mirrored)].head.x(), right.head.x(), 0.01f) << "across x = 0.05, on the right arm";
  EXPECT_GT(rig.handles[std::size_t(mirrored)].head.x(), 0.05f - 0.5f * (right.head - fitted.handles[0].head).norm());
  EXPECT_EQ(document().undoStack()->count(), steps + 1);
  keyToFocused(Qt::Key_Z, Qt::ControlModifier);  // one step back: the drawn chain as it was
  EXPECT_EQ(document().rig().handles.size(), 2u);
  EXPECT_EQ(document().rig().handles[0].name, "upper_arm");

  // A chain on the plane has no other side: said, and no undo step.
  Rig spine;
  spine.handles.push_back(fitted.handles[std::size_t(fitted.find("spine"))]);
  spine.handles[0].parent = -1;
  document().setRig(spine, "a spine");
  document().setSelection({0});
  const int before = document().undoStack()->count();
  window_.findChild<QAction*>("mirrorChainAction")->trigger();
  ASSERT_EQ(errors_.size(), 1);
  EXPECT_TRUE(errors_.front().contains("lie on the symmetry plane")) << errors_.front().toStdString();
  errors_.clear();
  EXPECT_EQ(document().undoStack()->count(), before);
}

TEST_F(FirstUse, SaveAsProposesTheMeshsFolder) {
  const auto dir = test::scratchDir("gui_first_use_save");
  ASSERT_TRUE(window_.openFile(piecesFile(dir)));
  QString suggested;
  window_.projectActions().setPathChooser([&](const QString& suggestion) {
    suggested = suggestion;
    return QString();  // the user cancels
  });
  useADockThenTheView();
  keyToFocused(Qt::Key_S, Qt::ControlModifier | Qt::ShiftModifier);
  ASSERT_FALSE(suggested.isEmpty()) << "Ctrl+Shift+S asked for a path";
  EXPECT_EQ(QFileInfo(suggested).absolutePath(), QFileInfo(toQString(dir)).absoluteFilePath());
  EXPECT_EQ(QFileInfo(suggested).fileName(), QStringLiteral("three_balls.posemls"));
}

TEST_F(FirstUse, TheStatusLineNamesTheMeshsPiecesFirst) {
  ASSERT_TRUE(window_.openFile(piecesFile(test::scratchDir("gui_first_use_pieces"))));
  const QString line = window_.statusBar()->currentMessage();
  EXPECT_TRUE(line.startsWith("three_balls.obj: 3 separate pieces; ")) << line.toStdString();
  EXPECT_TRUE(line.contains("boundary edges")) << "and the next finding: " << line.toStdString();
}

TEST_F(FirstUse, GraphEditorAndUndoHistoryKeepTheWindowOnItsScreen) {
  openExample();
  const QRect available = window_.screen()->availableGeometry();
  window_.resize(available.width() - 40, std::min(window_.height(), available.height() - 40));
  QApplication::processEvents();
  // The offscreen platform's screen (800 px) is narrower than the window's own minimum: there
  // the window may keep the width it had, never more.
  const int allowed = std::max(window_.frameGeometry().width(), available.width());
  const int minimum = window_.minimumSizeHint().width();
  const auto settle = [] {
    QApplication::processEvents();
    QTest::qWait(20);  // the window re-checks its size after a dock shows
    QApplication::processEvents();
  };
  useADockThenTheView();
  for (const char* name : {"graphEditorAction", "undoHistoryAction"}) {
    QAction* toggle = window_.findChild<QAction*>(name);
    ASSERT_NE(toggle, nullptr) << name;
    toggle->trigger();
    settle();
    EXPECT_TRUE(toggle->isChecked()) << name;
    EXPECT_LE(window_.frameGeometry().width(), allowed) << name << " widened the window";
    EXPECT_LE(window_.minimumSizeHint().width(), std::max(minimum, available.width())) << name << " needs a wider window";
  }
  // The keys still reach the view: Space plays, Space stops.
  useADockThenTheView();
  keyToFocused(Qt::Key_Space);
  keyToFocused(Qt::Key_Space);
  settle();
  EXPECT_LE(window_.frameGeometry().width(), allowed);

  // A window saved wider than its screen (as the old layout saved it) opens inside it, or
  // at its own minimum where that is wider.
  window_.resize(available.width() + 300, window_.height());
  QApplication::processEvents();
  QSettings().setValue(QStringLiteral("mainWindow/geometry"), window_.saveGeometry());
  MainWindow other;
  other.show();
  ASSERT_TRUE(QTest::qWaitForWindowExposed(&other));
  QApplication::processEvents();
  EXPECT_LE(other.width(), std::max(available.width(), other.minimumSizeHint().width()));
  EXPECT_LT(other.width(), available.width() + 300);
}

}  // namespace
}  // namespace posemls::ui
