// Posing through the real widgets: click a handle in the viewport, rotate it by dragging
// a gizmo ring, modal G / R / S with constraints, typed numbers and cancel, undo and redo
// restoring exact states and the Pose menu (the docks: tests/gui/docks/).

#include <gtest/gtest.h>

#include <QAction>
#include <QComboBox>
#include <QCursor>
#include <QDoubleSpinBox>
#include <QLabel>
#include <QLineEdit>
#include <QRegularExpression>
#include <QTreeWidget>

#include "actions/pose_actions.h"
#include "actions/rig_actions.h"
#include "common/eigen_qt.h"
#include "docks/outliner_dock.h"
#include "docks/properties_dock.h"
#include "document/display_state.h"
#include "document/weights_service.h"
#include "posemls/rig/rotation_angles.h"
#include "posing_fixture.h"
#include "tools/pose_tool.h"
#include "viewport/gizmo.h"
#include "viewport/handle_geometry.h"

namespace posemls::ui {
namespace {

class Posing : public test::WindowFixture {
 protected:
  void SetUp() override {
    WindowFixture::SetUp();
    openExample();
  }
  float angleOf(int index) { return Eigen::AngleAxisf(document().pose().locals[std::size_t(index)].rotation).angle(); }
};

TEST_F(Posing, ClickingAHandleSelectsItAndShiftClickAdds) {
  const int forearm = handle("forearm.L");
  const int thigh = handle("thigh.R");
  click(handlePixel(forearm));
  EXPECT_EQ(document().selection(), std::vector<int>{forearm});
  click(handlePixel(thigh), Qt::ShiftModifier);
  EXPECT_EQ(document().selection(), (std::vector<int>{forearm, thigh}));
  EXPECT_EQ(document().activeHandle(), thigh);
  auto* tree = window_.outliner().tree();
  ASSERT_NE(tree->currentItem(), nullptr);
  EXPECT_EQ(OutlinerTree::handleOf(tree->currentItem()), thigh) << "the outliner follows";
  EXPECT_EQ(tree->selectedItems().size(), 2);
  EXPECT_EQ(window_.properties().nameEdit()->text(), "thigh.R");
  click(QPoint(5, 5));  // empty background
  EXPECT_TRUE(document().selection().empty());
}

TEST_F(Posing, DraggingAGizmoRingRotatesTheHandleAndTheMeshFollows) {
  const int upper = handle("upper_arm.R");
  click(handlePixel(upper));
  ASSERT_EQ(document().activeHandle(), upper);
  window_.findChild<QAction*>("rotateGizmoAction")->trigger();
  const auto before = document().display().positions();
  const Pose poseBefore = document().pose();
  const float angleBefore = angleOf(upper);
  dragViewRing(1.0472f);  // about 60 degrees
  EXPECT_NEAR(std::abs(angleOf(upper) - angleBefore), 1.0472f, 0.08f) << "turned about 60 degrees";
  EXPECT_GT(maxMove(before, document().display().positions()), 0.05f) << "the arm's vertices moved";
  EXPECT_EQ(document().undoStack()->count(), 1) << "one drag, one undo step";
  EXPECT_TRUE(window_.isWindowModified());

  const auto after = document().display().positions();
  const Pose poseAfter = document().pose();
  document().undoStack()->undo();
  EXPECT_EQ(document().display().positions(), before) << "undo restores the exact shape";
  EXPECT_TRUE(document().pose().locals[std::size_t(upper)].rotation.coeffs() ==
              poseBefore.locals[std::size_t(upper)].rotation.coeffs());
  document().undoStack()->redo();
  EXPECT_EQ(document().display().positions(), after);
  EXPECT_TRUE(document().pose().locals[std::size_t(upper)].rotation.coeffs() ==
              poseAfter.locals[std::size_t(upper)].rotation.coeffs());
}

TEST_F(Posing, TheTwistRingTurnsTheBoneAboutItsOwnAxis) {
  const int shin = handle("shin.L");
  click(handlePixel(shin));
  ASSERT_EQ(document().activeHandle(), shin);
  window_.findChild<QAction*>("rotateGizmoAction")->trigger();
  window_.findChild<QAction*>("localSpaceAction")->trigger();
  const RigHandle& h = document().rig().handles[std::size_t(shin)];
  const Eigen::Vector3f tailBefore = document().globals()[std::size_t(shin)] * h.tail;
  const QPoint from = gizmoPoint(GizmoPart::RingY);  // Y along the bone, as in Blender
  drag(from, from + QPoint(25, 18));
  const Eigen::Vector3f tailAfter = document().globals()[std::size_t(shin)] * h.tail;
  EXPECT_GT(angleOf(shin), 0.01f) << "it turned";
  EXPECT_LT((tailAfter - tailBefore).norm(), 1e-4f) << "about its own axis: the tail stays";
}

TEST_F(Posing, TheMoveGizmoMovesAlongItsAxisAndTheScaleGizmoAlongTheBone) {
  const int thigh = handle("thigh.L");
  click(handlePixel(thigh));
  window_.findChild<QAction*>("moveGizmoAction")->trigger();
  window_.findChild<QAction*>("parentSpaceAction")->trigger();
  const auto frame = viewport().poseTool().gizmoFrame();
  ASSERT_TRUE(frame);
  const Eigen::Vector3f axis = frame->axes.col(1);
  const QPoint from = gizmoPoint(GizmoPart::AxisY);
  const QPoint tip = viewport().pixelOf(frame->pivot + frame->size * axis).toPoint();
  const QPoint base = viewport().pixelOf(frame->pivot).toPoint();
  drag(from, from + (tip - base) / 3);
  const auto moved = viewport().poseTool().gizmoFrame();
  ASSERT_TRUE(moved);
  const Eigen::Vector3f delta = moved->pivot - frame->pivot;
  EXPECT_GT(delta.norm(), 0.1f * frame->size) << "it moved";
  EXPECT_LT((delta - delta.dot(axis) * axis).norm(), 1e-3f * frame->size + 1e-5f) << "along the axis only";
  EXPECT_GT(delta.dot(axis), 0.0f);

  window_.findChild<QAction*>("scaleGizmoAction")->trigger();
  const Eigen::Vector2f scaleBefore = document().pose().locals[std::size_t(thigh)].scale;
  const auto scaleFrame = viewport().poseTool().gizmoFrame();
  const QPoint handleEnd = gizmoPoint(GizmoPart::ScaleAxial);
  const QPoint centre = viewport().pixelOf(scaleFrame->pivot).toPoint();
  drag(handleEnd, handleEnd + (handleEnd - centre) / 2);
  const Eigen::Vector2f scale = document().pose().locals[std::size_t(thigh)].scale;
  EXPECT_GT(scale.x(), scaleBefore.x() * 1.2f) << "longer along the bone";
  EXPECT_FLOAT_EQ(scale.y(), scaleBefore.y()) << "not across";
  EXPECT_EQ(document().undoStack()->count(), 2);
}

TEST_F(Posing, ModalRotateTakesAConstraintAndTypedDegrees) {
  const int head = handle("head");
  click(handlePixel(head));
  const Eigen::Quaternionf before = document().pose().locals[std::size_t(head)].rotation;
  key(Qt::Key_R);
  key(Qt::Key_Z);
  QTest::keyClicks(&viewport(), "30");
  key(Qt::Key_Return);
  const Eigen::Quaternionf turn = document().pose().locals[std::size_t(head)].rotation * before.inverse();
  EXPECT_NEAR(Eigen::AngleAxisf(turn).angle(), 30.0f * 3.14159265f / 180.0f, 1e-3f);
  EXPECT_EQ(document().undoStack()->count(), 1);
  // Esc cancels: the pose is back and no step is added.
  const Pose pose = document().pose();
  key(Qt::Key_G);
  QTest::mouseMove(&viewport(), handlePixel(head) + QPoint(40, 10));
  QTest::mouseMove(&viewport(), handlePixel(head) + QPoint(60, 20));
  key(Qt::Key_Escape);
  EXPECT_TRUE(document().pose().locals[std::size_t(head)].translation == pose.locals[std::size_t(head)].translation);
  EXPECT_EQ(document().undoStack()->count(), 1);
}

TEST_F(Posing, UndoInTheMiddleOfADragEndsIt) {
  const int head = handle("head");
  click(handlePixel(head));
  const Pose original = document().pose();
  key(Qt::Key_R);
  QTest::keyClicks(&viewport(), "20");
  key(Qt::Key_Return);
  key(Qt::Key_G);
  QTest::mouseMove(&viewport(), handlePixel(head) + QPoint(30, 0));
  QTest::mouseMove(&viewport(), handlePixel(head) + QPoint(50, 10));
  ASSERT_TRUE(viewport().poseTool().busy());
  key(Qt::Key_Z, Qt::ControlModifier);
  EXPECT_FALSE(viewport().poseTool().busy()) << "the undo ended the move";
  EXPECT_EQ(document().pose().locals[std::size_t(head)].rotation.coeffs(), original.locals[std::size_t(head)].rotation.coeffs());
  EXPECT_EQ(document().pose().locals[std::size_t(head)].translation, original.locals[std::size_t(head)].translation);
  QTest::mouseMove(&viewport(), handlePixel(head) + QPoint(70, 10));
  EXPECT_EQ(document().pose().locals[std::size_t(head)].translation, original.locals[std::size_t(head)].translation);
}

TEST_F(Posing, ModalMoveAlongAnAxisByATypedDistance) {
  const int spine = handle("spine");
  click(handlePixel(spine));
  window_.findChild<QAction*>("parentSpaceAction")->trigger();
  const Eigen::Vector3f before = document().pose().locals[std::size_t(spine)].translation;
  key(Qt::Key_G);
  key(Qt::Key_Y);
  QTest::keyClicks(&viewport(), "0.1");
  key(Qt::Key_Enter);
  EXPECT_TRUE((document().pose().locals[std::size_t(spine)].translation - before).isApprox(Eigen::Vector3f(0, 0.1f, 0), 1e-5f))
      << (document().pose().locals[std::size_t(spine)].translation - before).transpose();
  // A right click cancels a modal scale.
  const Eigen::Vector2f scale = document().pose().locals[std::size_t(spine)].scale;
  key(Qt::Key_S);
  QTest::mouseMove(&viewport(), handlePixel(spine) + QPoint(80, 0));
  QTest::mouseClick(&viewport(), Qt::RightButton, Qt::NoModifier, handlePixel(spine) + QPoint(80, 0));
  EXPECT_EQ(document().pose().locals[std::size_t(spine)].scale, scale);
}

TEST_F(Posing, ThePoseMenuResetsCopiesPastesAndMirrors) {
  const int left = handle("upper_arm.L"), right = handle("upper_arm.R");
  ASSERT_FALSE(document().pose().locals[std::size_t(left)].isIdentity()) << "the example waves its left arm";
  document().setSelection({left});
  auto& pose = window_.poseActions();
  pose.mirror();
  EXPECT_FALSE(document().pose().locals[std::size_t(right)].isIdentity()) << "the right arm took the left's pose";
  document().undoStack()->undo();
  pose.copy();
  pose.resetSelected();
  EXPECT_TRUE(document().pose().locals[std::size_t(left)].isIdentity());
  pose.paste();
  EXPECT_FALSE(document().pose().locals[std::size_t(left)].isIdentity());
  pose.resetAll();
  for (const auto& local : document().pose().locals) EXPECT_TRUE(local.isIdentity());
  EXPECT_EQ(document().undoStack()->count(), 3) << "reset, paste, reset all (the undone mirror was dropped)";
}

TEST_F(Posing, FrameSelectedAimsAtTheHandle) {
  const int hand = handle("hand.L");
  document().setSelection({hand});
  const float before = viewport().camera().distance();
  QTest::keyClick(&viewport(), Qt::Key_F);
  EXPECT_LT(viewport().camera().distance(), 0.6f * before);
  const Eigen::Vector3f pivot = document().globals()[std::size_t(hand)] * document().rig().handles[std::size_t(hand)].head;
  EXPECT_LT((viewport().camera().target() - pivot).norm(), 0.2f);
}

TEST_F(Posing, TheStatusBarShowsTheWeightsProgressAndTheDeformTime) {
  auto* status = window_.findChild<QWidget*>("weightsStatus");
  ASSERT_NE(status, nullptr);
  EXPECT_FALSE(status->isVisible());
  window_.properties().alphaSpin()->setValue(1.0);
  EXPECT_TRUE(status->isVisible() || !document().weights().computing()) << "shown while the weights are computed";
  ASSERT_TRUE(waitForWeights());
  EXPECT_FALSE(status->isVisible());
  auto* label = window_.findChild<QLabel*>("deformTimeLabel");
  ASSERT_NE(label, nullptr);
  EXPECT_TRUE(label->text().contains(QRegularExpression("[0-9] ms"))) << label->text().toStdString();
}

TEST_F(Posing, TheInfluenceViewColoursTheMeshByTheSelectedHandle) {
  document().setSelection({handle("upper_arm.L")});
  const QImage plain = viewport().grabFramebuffer();
  viewport().setInfluenceVisible(true);
  const QImage heat = viewport().grabFramebuffer();
  ASSERT_FALSE(plain.isNull());
  const auto saturated = [](const QImage& image) {
    int n = 0;
    for (int y = 0; y < image.height(); y += 2) {
      for (int x = 0; x < image.width(); x += 2) {
        const QColor c = image.pixelColor(x, y);
        n += std::max({c.red(), c.green(), c.blue()}) - std::min({c.red(), c.green(), c.blue()}) > 60;
      }
    }
    return n;
  };
  EXPECT_GT(saturated(heat), saturated(plain) + 2000) << "the heat map colours the figure";
  viewport().setInfluenceVisible(false);
}

}  // namespace
}  // namespace posemls::ui
