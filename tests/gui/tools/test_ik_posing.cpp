// IK through the real widgets: a chain made from the Rig menu on the selected foot, its
// target dragged in the viewport (one undo step, keyed), the hips moved with G, and the
// foot planted on its target while the timeline is scrubbed with the arrow keys.

#include <gtest/gtest.h>

#include <QAction>
#include <QMenu>

#include "posemls/animation/pose_evaluation.h"
#include "posing_fixture.h"
#include "tools/ik_controls.h"

namespace posemls::ui {
namespace {

class IkPosing : public test::WindowFixture {
 protected:
  void SetUp() override {
    WindowFixture::SetUp();
    openExample();
    ASSERT_TRUE(waitForWeights());
  }
  Eigen::Vector3f pivotShown(int index) {
    return document().globals()[std::size_t(index)] * document().rig().handles[std::size_t(index)].pivot();
  }
  Eigen::Vector3f targetShown() {
    for (const IkMarker& m : ikMarkers(document()))
      if (!m.ref.pole) return m.position;
    ADD_FAILURE() << "no target marker";
    return {};
  }
};

TEST_F(IkPosing, ChainFromTheRigMenuTargetDraggedFootPlantedWhileScrubbing) {
  const int foot = handle("foot.L"), spine = handle("spine");
  click(handlePixel(foot));
  ASSERT_EQ(document().activeHandle(), foot);
  const int steps = document().undoStack()->count();

  // Rig > Add IK Chain, clicked in the open menu.
  QMenu* menu = window_.rigMenu();
  QAction* add = window_.findChild<QAction*>("addIkChainAction");
  ASSERT_TRUE(add && menu->actions().contains(add));
  ASSERT_TRUE(add->isEnabled());
  menu->popup(window_.mapToGlobal(QPoint(40, 40)));
  ASSERT_TRUE(QTest::qWaitForWindowExposed(menu));
  QTest::mouseClick(menu, Qt::LeftButton, Qt::NoModifier, menu->actionGeometry(add).center());
  QApplication::processEvents();
  ASSERT_EQ(document().rig().ikChains.size(), 1u);
  EXPECT_EQ(document().rig().ikChains[0].end, "foot.L");
  EXPECT_EQ(document().undoStack()->count(), steps + 1);
  ASSERT_TRUE(waitForWeights());

  // The target sits on the ankle; drag it 40 pixels up and to the side.
  const Eigen::Vector3f start = targetShown();
  EXPECT_LT((pivotShown(foot) - start).norm(), 1e-3f);
  const QPoint at = viewport().pixelOf(start).toPoint();
  drag(at, at + QPoint(25, -40));
  const Eigen::Vector3f moved = targetShown();
  EXPECT_GT((moved - start).norm(), 0.03f) << "the target followed the mouse";
  EXPECT_LT((pivotShown(foot) - moved).norm(), 1e-4f) << "the ankle is on the target";
  EXPECT_EQ(document().undoStack()->count(), steps + 2) << "one drag, one step";
  EXPECT_TRUE(document().clip().tracks.count("foot.L.ik")) << "the target is keyed";

  // Key the hips where they are 8 frames back (I), then sink them with G at this frame
  // (auto key), in the parent's (world) axes.
  const double frame = document().currentFrame();
  click(QPoint(4, 4));  // the background: the foot's gizmo would otherwise take the click
  ASSERT_TRUE(document().selection().empty());
  click(handlePixel(spine));
  ASSERT_EQ(document().activeHandle(), spine);
  for (int i = 0; i < 8; ++i) key(Qt::Key_Left);
  ASSERT_NEAR(document().currentFrame(), frame - 8, 1e-9);
  key(Qt::Key_I);
  for (int i = 0; i < 8; ++i) key(Qt::Key_Right);
  ASSERT_NEAR(document().currentFrame(), frame, 1e-9);
  viewport().poseTool().setSpace(TransformSpace::Parent);
  const Eigen::Vector3f hipsBefore = pivotShown(spine);
  key(Qt::Key_G);
  key(Qt::Key_Y);
  QTest::keyClicks(&viewport(), "-0.08");
  key(Qt::Key_Return);
  EXPECT_LT(pivotShown(spine).y(), hipsBefore.y() - 0.05f);
  EXPECT_LT((pivotShown(foot) - moved).norm(), 1e-4f) << "the foot stayed while the hips sank";

  // Scrub with the arrow keys: the hips move frame to frame, the foot does not.
  float hipTravel = 0.0f;
  Eigen::Vector3f previousHips = pivotShown(spine);
  for (int i = 0; i < 8; ++i) {
    key(Qt::Key_Left);
    QApplication::processEvents();
    EXPECT_NEAR(document().currentFrame(), frame - i - 1, 1e-9);
    EXPECT_LT((pivotShown(foot) - targetShown()).norm(), 1e-4f) << "frame " << document().currentFrame();
    EXPECT_LT((targetShown() - moved).norm(), 1e-4f) << "a world-space target does not move with the hips";
    hipTravel += (pivotShown(spine) - previousHips).norm();
    previousHips = pivotShown(spine);
  }
  EXPECT_GT(hipTravel, 1e-3f) << "the hips moved while scrubbing";
  // What the GUI shows is what core evaluates for the CLI and the export.
  const Pose core = evaluatePose(document().clip(), document().rig(), document().currentFrame());
  EXPECT_LT((globalTransforms(document().rig(), core)[std::size_t(foot)] * document().rig().handles[std::size_t(foot)].pivot() -
             pivotShown(foot))
                .norm(),
            1e-6f);

  // Undo back past the drag (the hips' two steps, then the drag): the target is back.
  while (document().undoStack()->index() > steps + 1) document().undoStack()->undo();
  EXPECT_LT((targetShown() - start).norm(), 1e-4f);
}

}  // namespace
}  // namespace posemls::ui
