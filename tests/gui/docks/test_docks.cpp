// The docks as a person uses them: the Properties dock's fields and deformation panel by
// keyboard, the Outliner's rename and reparent, Edit > Undo History's rows clicked; after
// each, a key to the viewport still reaches it (focus and shortcuts survive the dock).

#include <gtest/gtest.h>

#include <QAction>
#include <QComboBox>
#include <QCursor>
#include <QDoubleSpinBox>
#include <QMenuBar>
#include <QTreeWidget>
#include <QUndoView>

#include "docks/outliner_dock.h"
#include "docks/properties_dock.h"
#include "docks/undo_history_dock.h"
#include "document/display_state.h"
#include "posemls/rig/rotation_angles.h"
#include "posing_fixture.h"
#include "timeline/playback_controller.h"
#include "timeline/timeline_dock.h"
#include "viewport/handle_geometry.h"

namespace posemls::ui {
namespace {

class Docks : public test::WindowFixture {
 protected:
  void SetUp() override {
    WindowFixture::SetUp();
    openExample();
  }
  /// A click on the viewport's background, then Right pressed as a keyboard does (to the
  /// focused widget): the next frame, as a person steps on after using a dock.
  /// Types `text` into `spin` as a person does: focus it, select what is there, type, Enter.
  static void typeInto(QAbstractSpinBox* spin, const char* text) {
    spin->setFocus();
    spin->selectAll();
    QTest::keyClicks(spin, text);
    QTest::keyClick(spin, Qt::Key_Enter);
  }
  void expectTheViewportTakesKeys() {
    const double frame = document().currentFrame();
    QTest::mouseClick(&viewport(), Qt::LeftButton, Qt::NoModifier, QPoint(6, 6));
    QWidget* focused = QApplication::focusWidget();
    ASSERT_NE(focused, nullptr);
    QTest::keyClick(focused, Qt::Key_Right);
    EXPECT_DOUBLE_EQ(document().currentFrame(), std::floor(frame) + 1.0) << "Right reached the viewport after the dock";
  }
};

TEST_F(Docks, ThePropertiesDockEditsLiveAndOneFieldIsOneStep) {
  const int forearm = handle("forearm.L");
  document().setSelection({forearm});
  auto& props = window_.properties();
  const auto before = document().display().positions();
  QDoubleSpinBox* rz = props.rotationSpin(2);
  rz->setFocus();
  for (int i = 0; i < 4; ++i) QTest::keyClick(rz, Qt::Key_Up);  // 4 steps of 5 degrees
  // The fields are angles relative to the rest pose in the bone's frame (XYZ order).
  const Eigen::Matrix3d bone = handleBoneAxes(document().rig().handles[std::size_t(forearm)]).cast<double>();
  const Eigen::Vector3d shown(props.rotationSpin(0)->value(), props.rotationSpin(1)->value(), rz->value());
  const Eigen::Matrix3d expected = bone * rotationFromAngles(shown, RotationOrder::XYZ).toRotationMatrix() * bone.transpose();
  EXPECT_TRUE(document().pose().locals[std::size_t(forearm)].rotation.cast<double>().toRotationMatrix().isApprox(expected, 1e-4));
  EXPECT_GT(maxMove(before, document().display().positions()), 0.01f);
  EXPECT_EQ(document().undoStack()->count(), 1) << "the four steps merge";
  props.alphaSpin()->setValue(1.5);
  EXPECT_FLOAT_EQ(document().options().weights.alpha, 1.5f);
  EXPECT_TRUE(waitForWeights());
  props.modeCombo()->setCurrentIndex(2);
  emit props.modeCombo()->activated(2);
  EXPECT_EQ(document().options().mode, TransformMode::Similarity);
  document().undoStack()->undo();
  document().undoStack()->undo();
  EXPECT_FLOAT_EQ(document().options().weights.alpha, 2.0f);
  expectTheViewportTakesKeys();
}

TEST_F(Docks, TheDeformationPanelSwitchesTheFalloffByKeyboard) {
  auto& props = window_.properties();
  // The example was saved before the surface falloff: it keeps the focal one it was made with.
  EXPECT_EQ(document().options().weights.falloff, Falloff::Focal);
  EXPECT_EQ(props.falloffCombo()->currentIndex(), 1);
  EXPECT_FALSE(props.bandSpin()->isEnabled());
  // The pointer rests over the viewport, as after a drag there: the focused combo box
  // still gets its arrow key (the viewport's key router once took it as "next key").
  QCursor::setPos(viewport().mapToGlobal(viewport().rect().center()));
  props.falloffCombo()->setFocus();
  ASSERT_TRUE(props.falloffCombo()->hasFocus());
  QTest::keyClick(props.falloffCombo(), Qt::Key_Up);  // "From the surface"
  EXPECT_EQ(document().options().weights.falloff, Falloff::Surface);
  EXPECT_TRUE(props.bandSpin()->isEnabled());
  typeInto(props.bandSpin(), "0.5");
  EXPECT_FLOAT_EQ(document().options().weights.band, 0.5f);
  props.frameWeightSpin()->setValue(4.0);
  EXPECT_FLOAT_EQ(document().options().frameWeight, 4.0f);
  // The example predates the point pairs' reach: 0, the paper's pairs; typed in, it counts.
  EXPECT_FLOAT_EQ(props.reachSpin()->value(), 0.0);
  typeInto(props.reachSpin(), "2");
  EXPECT_FLOAT_EQ(document().options().weights.reach, 2.0f);
  EXPECT_TRUE(waitForWeights());
  ASSERT_NE(document().deformer(), nullptr);
  EXPECT_EQ(document().deformer()->options().weights.falloff, Falloff::Surface);
  EXPECT_FLOAT_EQ(document().deformer()->options().weights.band, 0.5f);
  EXPECT_FLOAT_EQ(document().deformer()->options().weights.reach, 2.0f);
  EXPECT_FALSE(document().deformer()->weights().keeps.empty());
  for (int i = 0; i < 4; ++i) document().undoStack()->undo();
  EXPECT_EQ(document().options().weights.falloff, Falloff::Focal);
  EXPECT_EQ(props.falloffCombo()->currentIndex(), 1);
  EXPECT_FLOAT_EQ(document().options().frameWeight, 1.0f);
  EXPECT_FLOAT_EQ(document().options().weights.reach, 0.0f);
  EXPECT_FLOAT_EQ(props.reachSpin()->value(), 0.0);

  // Bone heat (issue 33): Down once from "Focal" (the list: surface, focal, heat), then a cutoff typed in;
  // the weights are recomputed with both, and one undo takes each back.
  props.falloffCombo()->setFocus();
  QTest::keyClick(props.falloffCombo(), Qt::Key_Down);
  EXPECT_EQ(document().options().weights.falloff, Falloff::Heat);
  EXPECT_FALSE(props.bandSpin()->isEnabled()) << "the band is the surface falloff's";
  typeInto(props.cutoffSpin(), "0.025");
  EXPECT_FLOAT_EQ(document().options().weights.cutoff, 0.025f);
  EXPECT_TRUE(waitForWeights());
  ASSERT_NE(document().deformer(), nullptr);
  EXPECT_EQ(document().deformer()->options().weights.falloff, Falloff::Heat);
  EXPECT_FLOAT_EQ(document().deformer()->options().weights.cutoff, 0.025f);
  document().undoStack()->undo();
  document().undoStack()->undo();
  EXPECT_EQ(document().options().weights.falloff, Falloff::Focal);
  EXPECT_FLOAT_EQ(props.cutoffSpin()->value(), 0.0);
  expectTheViewportTakesKeys();
}

TEST_F(Docks, TheOutlinerRenamesAndReparents) {
  const int hand = handle("hand.L");
  auto* tree = window_.outliner().tree();
  QTreeWidgetItem* item = tree->itemOf(hand);
  ASSERT_NE(item, nullptr);
  EXPECT_EQ(OutlinerTree::handleOf(item->parent()), handle("forearm.L"));
  item->setText(0, "paw.L");  // what finishing an F2 edit does
  ASSERT_TRUE(QTest::qWaitFor([&] { return document().rig().find("paw.L") == hand; }, 2000));
  EXPECT_EQ(tree->itemOf(hand)->text(0), "paw.L");
  emit tree->reparentRequested(hand, -1);  // what dropping it on the empty area does
  ASSERT_TRUE(QTest::qWaitFor([&] { return document().rig().handles[std::size_t(hand)].parent == -1; }, 2000));
  EXPECT_EQ(tree->itemOf(hand)->parent(), nullptr);
  document().undoStack()->undo();
  document().undoStack()->undo();
  EXPECT_EQ(document().rig().handles[std::size_t(hand)].name, "hand.L");
  EXPECT_EQ(document().rig().handles[std::size_t(hand)].parent, handle("forearm.L"));
  expectTheViewportTakesKeys();
}

TEST_F(Docks, UndoHistoryListsStepsAndClickingOneGoesBack) {
  openExample();
  ASSERT_TRUE(waitForWeights());
  QAction* open = window_.findChild<QAction*>("undoHistoryAction");
  ASSERT_TRUE(open);
  bool inEditMenu = false;
  for (QAction* menu : window_.menuBar()->actions())
    if (menu->menu() && menu->text().remove(QLatin1Char('&')) == "Edit" && menu->menu()->actions().contains(open))
      inEditMenu = true;
  EXPECT_TRUE(inEditMenu) << "Edit > Undo History";
  open->trigger();
  ASSERT_TRUE(window_.undoHistory().isVisible());
  QUndoView* view = window_.undoHistory().view();

  click(handlePixel(handle("head")));
  window_.animation().timelineDock()->playback()->setCurrentFrame(3);
  QApplication::processEvents();
  const int start = document().undoStack()->count();
  key(Qt::Key_I);  // insert key: one step
  window_.animation().timelineDock()->playback()->setCurrentFrame(7);
  key(Qt::Key_I);  // another
  QApplication::processEvents();
  ASSERT_EQ(document().undoStack()->count(), start + 2);
  EXPECT_EQ(view->model()->rowCount(), start + 3) << "the original state plus one row per step";
  EXPECT_EQ(view->model()->index(start + 2, 0).data().toString(), document().undoStack()->text(start + 1));

  // Click the first key's row: the second is undone, the first kept.
  const QRect row = view->visualRect(view->model()->index(start + 1, 0));
  ASSERT_TRUE(row.isValid());
  QTest::mouseClick(view->viewport(), Qt::LeftButton, Qt::NoModifier, row.center());
  EXPECT_EQ(document().undoStack()->index(), start + 1);
  EXPECT_TRUE(hasKey(document().clip(), {"head", Channel::Translation, 3.0})) << "only after the first step";
  EXPECT_FALSE(hasKey(document().clip(), {"head", Channel::Translation, 7.0}));
  expectTheViewportTakesKeys();
}

}  // namespace
}  // namespace posemls::ui
