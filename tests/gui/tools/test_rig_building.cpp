// Building a rig through the real widgets: a two-bone chain placed by clicks lies inside
// the mesh, point handles land on the surface, joints drag with what is glued to them,
// Ctrl+wheel changes a radius, delete, mirror a chain and fit a template; each one undo step.

#include <gtest/gtest.h>

#include <QAction>
#include <QWheelEvent>

#include "actions/rig_actions.h"
#include "common/eigen_qt.h"
#include "document/display_state.h"
#include "gui_test_support.h"
#include "posemls/mesh/mesh_queries.h"
#include "posing_fixture.h"
#include "tools/rig_tool.h"

namespace posemls::ui {
namespace {

class RigBuilding : public test::WindowFixture {
 protected:
  void SetUp() override {
    WindowFixture::SetUp();
    // A capsule-like ball: quick in every build; the camera looks at it from the front.
    document().setMesh(test::uvSphere(32, 48, 0.6f, Eigen::Vector3f(0, 0.6f, 0)), {}, "ball");
    viewport().showView(ViewPreset::Front);
  }
  QPoint pixelOf(const Eigen::Vector3f& p) { return viewport().pixelOf(p).toPoint(); }
  void wheel(QPoint at, int angle, Qt::KeyboardModifiers modifiers = Qt::ControlModifier) {
    QWheelEvent event(at, viewport().mapToGlobal(at), QPoint(), QPoint(0, angle), Qt::NoButton, modifiers, Qt::NoScrollPhase,
                      false);
    QApplication::sendEvent(&viewport(), &event);
  }
};

TEST_F(RigBuilding, ClicksPlaceAChainOfBonesInsideTheMesh) {
  window_.findChild<QAction*>("addBoneAction")->trigger();
  EXPECT_TRUE(document().editingRig());
  EXPECT_EQ(viewport().rigTool().mode(), RigTool::Mode::AddBone);
  std::vector<Ray> rays;
  for (const Eigen::Vector3f& p :
       {Eigen::Vector3f(0, 0.25f, 0), Eigen::Vector3f(0.1f, 0.6f, 0), Eigen::Vector3f(0.2f, 0.95f, 0)}) {
    click(pixelOf(p));
    rays.push_back(viewport().rayAt(toEigen(QPointF(pixelOf(p)))));
    if (rays.size() == 1) {
      EXPECT_TRUE(document().rig().handles.empty()) << "the first click only places the first joint";
    }
  }
  const Rig& rig = document().rig();
  ASSERT_EQ(rig.handles.size(), 2u);
  EXPECT_EQ(rig.handles[1].parent, 0) << "chained: each the child of the previous";
  EXPECT_EQ(rig.handles[1].head, rig.handles[0].tail);
  const Eigen::Vector3f centre(0, 0.6f, 0);
  const Eigen::Vector3f joints[] = {rig.handles[0].head, rig.handles[0].tail, rig.handles[1].tail};
  for (int i = 0; i < 3; ++i) {
    EXPECT_GT(windingNumber(document().restMesh(), joints[i].cast<double>()), 0.5) << "inside: " << joints[i].transpose();
    const Eigen::Vector3f off = joints[i] - rays[std::size_t(i)].origin;
    EXPECT_LT((off - off.dot(rays[std::size_t(i)].direction) * rays[std::size_t(i)].direction).norm(), 1e-3f)
        << "on the click's ray";
    // Midway between where the ray enters and leaves a sphere: the foot of the perpendicular from its centre.
    EXPECT_NEAR((joints[i] - centre).dot(rays[std::size_t(i)].direction), 0.0f, 0.01f) << joints[i].transpose();
  }
  for (const RigHandle& h : rig.handles) {
    EXPECT_EQ(h.type, HandleType::Ellipsoid);
    EXPECT_GT(h.radius, 0.05f);
    EXPECT_LT(h.radius, 0.6f);
  }
  EXPECT_EQ(document().undoStack()->count(), 2) << "a step per bone";
  key(Qt::Key_Escape);
  EXPECT_FALSE(viewport().rigTool().chainJoint()) << "Esc ends the chain";
  EXPECT_EQ(viewport().rigTool().mode(), RigTool::Mode::Edit) << "and the tool";
  window_.findChild<QAction*>("addBoneAction")->trigger();
  click(pixelOf({-0.2f, 0.6f, 0}));
  EXPECT_EQ(document().rig().handles.size(), 2u) << "a new chain starts with a joint again";
  key(Qt::Key_Escape);
  EXPECT_EQ(viewport().rigTool().mode(), RigTool::Mode::Edit);
  document().undoStack()->undo();
  EXPECT_EQ(document().rig().handles.size(), 1u);
  document().undoStack()->redo();
  EXPECT_EQ(document().rig().handles.size(), 2u);
  EXPECT_TRUE(waitForWeights()) << "weights for the new rig";
}

TEST_F(RigBuilding, EscStopsAddBoneAndTheNextShiftBStartsItAgain) {
  // Issue 34: after Esc a drag on a joint started a new bone, and the next Shift+B turned
  // the tool off (its action stayed checked). As a person: a dock first, then the view,
  // keys to whatever has the focus.
  useADockThenTheView();
  QAction* addBone = window_.findChild<QAction*>("addBoneAction");
  keyToFocused(Qt::Key_B, Qt::ShiftModifier);
  ASSERT_EQ(viewport().rigTool().mode(), RigTool::Mode::AddBone);
  EXPECT_TRUE(addBone->isChecked());
  for (float y : {0.25f, 0.6f, 0.95f}) click(pixelOf({0, y, 0}));
  ASSERT_EQ(document().rig().handles.size(), 2u);
  keyToFocused(Qt::Key_Escape);
  EXPECT_EQ(viewport().rigTool().mode(), RigTool::Mode::Edit) << "Esc ends the tool";
  EXPECT_FALSE(addBone->isChecked()) << "and its action shows it";

  // A drag on a joint now moves the joint: no new bone.
  const Eigen::Vector3f knee = document().rig().handles[0].tail;
  drag(pixelOf(knee), pixelOf(knee + Eigen::Vector3f(0.15f, 0, 0)));
  EXPECT_EQ(document().rig().handles.size(), 2u);
  EXPECT_NEAR(document().rig().handles[0].tail.x() - knee.x(), 0.15f, 0.01f);

  // The next Shift+B starts the tool again, and its clicks add bones.
  keyToFocused(Qt::Key_B, Qt::ShiftModifier);
  EXPECT_EQ(viewport().rigTool().mode(), RigTool::Mode::AddBone);
  EXPECT_TRUE(addBone->isChecked());
  click(pixelOf({0.25f, 0.5f, 0}), Qt::ControlModifier);
  click(pixelOf({0.4f, 0.5f, 0}));
  EXPECT_EQ(document().rig().handles.size(), 3u);
  keyToFocused(Qt::Key_Escape);
  EXPECT_FALSE(addBone->isChecked());
}

TEST_F(RigBuilding, TabTogglesRigEditingShowingTheRestPose) {
  openExample();
  ASSERT_NE(document().display().positions(), document().restMesh().positions) << "the example is posed";
  viewport().setFocus();
  key(Qt::Key_Tab);
  EXPECT_TRUE(document().editingRig());
  EXPECT_EQ(document().display().positions(), document().restMesh().positions) << "the rig is edited at rest";
  EXPECT_TRUE(document().globals()[0].matrix().isIdentity());
  key(Qt::Key_Tab);
  EXPECT_FALSE(document().editingRig());
  EXPECT_NE(document().display().positions(), document().restMesh().positions);
}

TEST_F(RigBuilding, PointHandlesLandOnTheSurface) {
  window_.findChild<QAction*>("addPointAction")->trigger();
  click(pixelOf({0.1f, 0.7f, 0.6f}));
  ASSERT_EQ(document().rig().handles.size(), 1u);
  const RigHandle& point = document().rig().handles[0];
  EXPECT_EQ(point.type, HandleType::Point);
  EXPECT_NEAR((point.head - Eigen::Vector3f(0, 0.6f, 0)).norm(), 0.6f, 0.01f) << "on the sphere";
  EXPECT_GT(point.head.z(), 0.4f) << "the side facing the camera";
  EXPECT_EQ(document().selection(), std::vector<int>{0});
}

TEST_F(RigBuilding, JointsDragWithWhatIsGluedToThemAndCtrlWheelSetsTheRadius) {
  window_.findChild<QAction*>("addBoneAction")->trigger();
  for (float y : {0.25f, 0.6f, 0.95f}) click(pixelOf({0, y, 0}));
  key(Qt::Key_Escape);
  ASSERT_EQ(document().rig().handles.size(), 2u);
  const Eigen::Vector3f knee = document().rig().handles[0].tail;
  const std::size_t steps = std::size_t(document().undoStack()->count());
  drag(pixelOf(knee), pixelOf(knee + Eigen::Vector3f(0.15f, 0, 0)));
  const Rig& rig = document().rig();
  EXPECT_NEAR(rig.handles[0].tail.x() - knee.x(), 0.15f, 0.01f);
  EXPECT_EQ(rig.handles[1].head, rig.handles[0].tail) << "the child's head moved with the tail";
  EXPECT_EQ(std::size_t(document().undoStack()->count()), steps + 1);

  const float radius = rig.handles[1].radius;
  const QPoint middle = pixelOf(0.5f * (rig.handles[1].head + rig.handles[1].tail));
  QTest::mouseMove(&viewport(), middle);
  wheel(middle, 120);
  wheel(middle, 120);
  EXPECT_NEAR(document().rig().handles[1].radius, radius * 1.21f, 1e-4f);
  EXPECT_EQ(std::size_t(document().undoStack()->count()), steps + 2) << "a run of wheel steps is one undo step";
}

TEST_F(RigBuilding, DeleteAndMirrorAChain) {
  Rig rig;
  RigHandle a;
  a.name = "arm.L";
  a.type = HandleType::Ellipsoid;
  a.head = {0.1f, 0.6f, 0};
  a.tail = {0.4f, 0.6f, 0};
  a.radius = 0.08f;
  RigHandle b = a;
  b.name = "hand.L";
  b.head = a.tail;
  b.tail = {0.5f, 0.6f, 0};
  b.parent = 0;
  rig.handles = {a, b};
  document().setRig(rig, "rig");
  document().setSelection({0});
  window_.rigActions().mirrorChain();
  ASSERT_EQ(document().rig().handles.size(), 4u);
  const int mirrored = document().rig().find("hand.R");
  ASSERT_GE(mirrored, 0);
  EXPECT_NEAR(document().rig().handles[std::size_t(mirrored)].tail.x(), -0.5f, 1e-5f);
  document().setSelection({document().rig().find("arm.R")});
  window_.findChild<QAction*>("deleteHandlesAction")->trigger();
  EXPECT_EQ(document().rig().find("arm.R"), -1);
  EXPECT_EQ(document().rig().handles[std::size_t(document().rig().find("hand.R"))].parent, -1) << "its child became a root";
  document().undoStack()->undo();
  EXPECT_GE(document().rig().find("arm.R"), 0);
}

TEST_F(RigBuilding, ATemplateIsFittedIntoTheMesh) {
  openExample();  // the figure: a character the biped template fits
  ASSERT_TRUE(window_.rigActions().loadTemplate(QStringLiteral(POSEMLS_RIGS_DIR) + "/biped.json"));
  const Rig& rig = document().rig();
  EXPECT_GT(rig.handles.size(), 10u);
  int inside = 0;
  for (const RigHandle& h : rig.handles) inside += windingNumber(document().restMesh(), h.head.cast<double>()) > 0.5;
  EXPECT_GT(inside, int(rig.handles.size()) * 8 / 10) << "the joints are fitted into the body";
  EXPECT_EQ(document().undoStack()->count(), 1);
  EXPECT_TRUE(waitForWeights());
  EXPECT_FALSE(window_.rigActions().loadTemplate("/nonexistent/rig.json"));
  ASSERT_EQ(errors_.size(), 1);
  EXPECT_TRUE(errors_[0].contains("rig.json"));
  errors_.clear();
}

}  // namespace
}  // namespace posemls::ui
