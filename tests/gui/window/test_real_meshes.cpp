// Real character meshes through the window (issue 14): a Z-up, inside-out scan opens
// upright and offers the flip, the up axis is a View setting the project keeps, Shift+B
// places joints inside whatever the winding and hangs a new chain from a bone, and fitting
// a template into a ball reports its failed chains in a panel that selects them.

#include <gtest/gtest.h>

#include <QAction>
#include <QDir>
#include <QLabel>
#include <QListWidget>
#include <QStatusBar>

#include "actions/rig_actions.h"
#include "docks/fit_report_dock.h"
#include "gui_test_support.h"
#include "hard_meshes.h"
#include "posemls/mesh/mesh_io.h"
#include "posemls/mesh/mesh_orientation.h"
#include "posemls/mesh/mesh_queries.h"
#include "posemls/rig/rig_fit.h"
#include "posemls/rig/rig_io.h"
#include "posing_fixture.h"
#include "test_paths.h"
#include "tools/rig_tool.h"

namespace posemls::ui {
namespace {

class RealMeshes : public test::WindowFixture {
 protected:
  /// The shared human as a scan comes: Z-up and mirrored (wound inside-out), as an OBJ.
  QString zUpInsideOutHuman() {
    const auto dir = test::scratchDir("gui_real_meshes");
    const auto path = dir / "scan_zup.obj";
    saveMesh(test::mirroredX(test::turnedUp(loadMesh(test::sharedMesh("human_man.obj")), Eigen::Vector3f::UnitZ())), path);
    return QString::fromStdString(path.string());
  }
  static float extent(const Mesh& mesh, int axis) {
    const BoundingBox box = boundingBox(mesh.positions);
    return box.max[axis] - box.min[axis];
  }
  QPoint pixelOf(const Eigen::Vector3f& p) { return viewport().pixelOf(p).toPoint(); }
  /// Where a biped fitted into the document's mesh puts `bone` (a point inside a limb).
  Eigen::Vector3f boneMiddle(const Rig& fitted, const char* bone) {
    const RigHandle& h = fitted.handles[std::size_t(fitted.find(bone))];
    return 0.5f * (h.head + h.tail);
  }
};

TEST_F(RealMeshes, AZUpInsideOutScanOpensUprightOffersTheFlipAndKeepsTheChoice) {
  QString asked;
  window_.setFlipQuestion([&](const QString& text) {
    asked = text;
    return true;
  });
  const QString path = zUpInsideOutHuman();
  ASSERT_TRUE(window_.openFile(path));
  EXPECT_TRUE(asked.contains("inside-out")) << asked.toStdString();
  EXPECT_EQ(document().meshFrame().upAxis, UpAxis::PosZ) << "detected from the feet";
  EXPECT_TRUE(document().meshFrame().flipWinding);
  EXPECT_GT(extent(document().restMesh(), 1), 2.0f * extent(document().restMesh(), 2)) << "standing on the grid";
  EXPECT_EQ(analyzeOrientation(document().restMesh()).orientation, SurfaceOrientation::Outward);
  EXPECT_TRUE(window_.findChild<QAction*>("upAxis+z")->isChecked());
  EXPECT_TRUE(window_.findChild<QAction*>("flipWindingAction")->isChecked());
  bool labelled = false;
  for (QLabel* label : window_.statusBar()->findChildren<QLabel*>()) labelled |= label->text().contains("+z up");
  EXPECT_TRUE(labelled) << "the status bar names the up axis";

  // Overridden from the View menu: the file's own frame, lying down; then back.
  window_.findChild<QAction*>("upAxis+y")->trigger();
  EXPECT_EQ(document().meshFrame().upAxis, UpAxis::PosY);
  EXPECT_GT(extent(document().restMesh(), 2), 2.0f * extent(document().restMesh(), 1));
  window_.findChild<QAction*>("upAxis+z")->trigger();
  const std::vector<Eigen::Vector3f> upright = document().restMesh().positions;

  // Saved and reopened: the project remembers the up axis and the flip; no question again.
  const QString project = QFileInfo(path).absoluteDir().filePath("scan.posemls");
  ASSERT_TRUE(window_.projectActions().saveTo(project));
  asked.clear();
  ASSERT_TRUE(window_.openFile(project));
  EXPECT_TRUE(asked.isEmpty());
  EXPECT_EQ(document().meshFrame().upAxis, UpAxis::PosZ);
  EXPECT_TRUE(document().meshFrame().flipWinding);
  ASSERT_EQ(document().restMesh().positions.size(), upright.size());
  for (std::size_t v = 0; v < upright.size(); v += 97) EXPECT_LT((document().restMesh().positions[v] - upright[v]).norm(), 1e-5f);
}

TEST_F(RealMeshes, ShiftBPlacesJointsInsideAnInsideOutMeshAndHangsNewChainsFromABone) {
  window_.setFlipQuestion([](const QString&) { return false; });  // kept inside-out
  ASSERT_TRUE(window_.openFile(zUpInsideOutHuman()));
  ASSERT_FALSE(document().meshFrame().flipWinding);
  ASSERT_EQ(analyzeOrientation(document().restMesh()).orientation, SurfaceOrientation::InsideOut);
  const Rig fitted = fitRig(loadRig(test::sourceDir() / "rigs" / "biped.json"), document().restMesh()).rig;
  viewport().showView(ViewPreset::Front);
  QApplication::processEvents();

  // As a person does: use the Outliner dock, then back to the view and press Shift+B.
  QWidget* outliner = window_.findChild<QWidget*>("outlinerDock");
  ASSERT_NE(outliner, nullptr);
  QTest::mouseClick(outliner, Qt::LeftButton, Qt::NoModifier, QPoint(20, 40));
  QTest::mouseClick(&viewport(), Qt::MiddleButton, Qt::NoModifier, QPoint(5, 5));
  viewport().setFocus();
  key(Qt::Key_B, Qt::ShiftModifier);
  ASSERT_EQ(viewport().rigTool().mode(), RigTool::Mode::AddBone);
  const Eigen::Vector3f thigh = boneMiddle(fitted, "thigh.L"), shin = boneMiddle(fitted, "shin.L");
  const Eigen::Vector3f hip = fitted.handles[std::size_t(fitted.find("thigh.L"))].head;
  for (const Eigen::Vector3f& p : {hip, thigh, shin}) click(pixelOf(p));
  key(Qt::Key_Escape);
  ASSERT_EQ(document().rig().handles.size(), 2u);
  const TriangleGrid grid(document().restMesh());  // parity: the winding does not matter
  for (const RigHandle& h : document().rig().handles) {
    EXPECT_TRUE(grid.contains(h.head)) << h.name << " head";
    EXPECT_TRUE(grid.contains(h.tail)) << h.name << " tail";
    EXPECT_LT(h.radius, 0.5f * extent(document().restMesh(), 0)) << "a leg's radius, not the camera's chord";
  }
  EXPECT_LT((document().rig().handles[1].tail - shin).norm(), 0.1f * extent(document().restMesh(), 1));

  // Nothing selected: the next chain hangs from the nearest bone; with one selected, from it.
  // Esc ended the tool: Shift+B starts it again.
  document().setSelection({});
  key(Qt::Key_B, Qt::ShiftModifier);
  ASSERT_EQ(viewport().rigTool().mode(), RigTool::Mode::AddBone);
  const Eigen::Vector3f otherHip = fitted.handles[std::size_t(fitted.find("thigh.R"))].head;
  click(pixelOf(otherHip));
  click(pixelOf(boneMiddle(fitted, "thigh.R")));
  key(Qt::Key_Escape);
  ASSERT_EQ(document().rig().handles.size(), 3u);
  EXPECT_GE(document().rig().handles[2].parent, 0) << "not a loose root";
  document().setSelection({0});
  key(Qt::Key_B, Qt::ShiftModifier);
  click(pixelOf(boneMiddle(fitted, "spine")));
  click(pixelOf(boneMiddle(fitted, "chest")));
  key(Qt::Key_Escape);
  ASSERT_EQ(document().rig().handles.size(), 4u);
  EXPECT_EQ(document().rig().handles[3].parent, 0) << "hangs from the selected bone";
  document().setSelection({});
  key(Qt::Key_B, Qt::ShiftModifier);
  click(pixelOf(boneMiddle(fitted, "upper_arm.L")), Qt::ControlModifier);
  click(pixelOf(boneMiddle(fitted, "forearm.L")));
  key(Qt::Key_Escape);
  ASSERT_EQ(document().rig().handles.size(), 5u);
  EXPECT_EQ(document().rig().handles[4].parent, -1) << "Ctrl+click starts a root";
}

// The status line's open-file warning: none before the first mesh (an empty window once
// read "no faces ... a point cloud?" for 15 s over the project it then opened), one for
// an open mesh, gone when a clean mesh replaces it.
TEST_F(RealMeshes, TheStatusLineWarnsOnlyAboutTheOpenMesh) {
  EXPECT_FALSE(window_.statusBar()->currentMessage().contains("no faces")) << window_.statusBar()->currentMessage().toStdString();
  Mesh open = test::uvSphere(16, 24, 0.5f, Eigen::Vector3f(0, 0.5f, 0));
  open.triangles.resize(open.triangles.size() - 4);  // a hole
  document().setMesh(open, {}, "holed");
  EXPECT_TRUE(window_.statusBar()->currentMessage().startsWith("holed: ")) << window_.statusBar()->currentMessage().toStdString();
  document().setMesh(test::uvSphere(16, 24, 0.5f, Eigen::Vector3f(0, 0.5f, 0)), {}, "ball");
  EXPECT_TRUE(window_.statusBar()->currentMessage().isEmpty()) << window_.statusBar()->currentMessage().toStdString();
}

TEST_F(RealMeshes, FittingIntoABallReportsFailedChainsAndSelectsThem) {
  document().setMesh(test::uvSphere(24, 32, 0.5f, Eigen::Vector3f(0, 0.5f, 0)), {}, "ball");
  ASSERT_TRUE(window_.rigActions().loadTemplate(QStringLiteral(POSEMLS_RIGS_DIR) + "/biped.json"));
  auto* panel = window_.findChild<FitReportDock*>();
  ASSERT_NE(panel, nullptr);
  EXPECT_TRUE(panel->isVisible()) << "failed chains open the panel";
  EXPECT_EQ(panel->list()->count(), int(rigChains(document().rig()).size()));
  EXPECT_TRUE(window_.statusBar()->currentMessage().contains("failed")) << window_.statusBar()->currentMessage().toStdString();
  document().setSelection({});
  const int selected = panel->selectFailed();
  EXPECT_GT(selected, 0);
  EXPECT_EQ(int(document().selection().size()), selected);
}

}  // namespace
}  // namespace posemls::ui
