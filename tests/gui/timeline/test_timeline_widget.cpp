// The timeline widget driven with the mouse and keys like a user: scrubbing, selecting,
// moving keys, Delete, interpolation, copy and paste, the handle filter; each edit one undo step.

#include <gtest/gtest.h>

#include <QAction>
#include <QMenu>
#include <QSignalSpy>
#include <QTest>
#include <cmath>
#include <optional>
#include <vector>

#include "posemls/animation/animation.h"
#include "timeline/timeline_widget.h"
#include "timeline_fixture.h"

namespace posemls::ui {
namespace {

using test::framesOf;
using test::Timeline;

TEST_F(Timeline, ScrubbingTheRulerShowsWholeFramesAndFractionalWithCtrl) {
  QSignalSpy scrubbed(&widget_, &TimelineWidget::frameScrubbed);
  QTest::mousePress(&widget_, Qt::LeftButton, Qt::NoModifier, ruler(12.3));
  ASSERT_EQ(scrubbed.count(), 1);
  EXPECT_EQ(scrubbed.last().at(0).toDouble(), 12.0);
  moveTo(ruler(17.2));
  EXPECT_EQ(scrubbed.last().at(0).toDouble(), 17.0);
  QTest::mouseRelease(&widget_, Qt::LeftButton, Qt::NoModifier, ruler(17.2));
  EXPECT_EQ(widget_.currentFrame(), 17.0);

  const QPoint fractional = ruler(8.5);
  QTest::mouseClick(&widget_, Qt::LeftButton, Qt::ControlModifier, fractional);
  EXPECT_DOUBLE_EQ(scrubbed.last().at(0).toDouble(), widget_.frameAtX(fractional.x()));
  EXPECT_NE(widget_.currentFrame(), std::round(widget_.currentFrame()));
  EXPECT_EQ(stack().count(), 0) << "scrubbing is not an edit";
}

TEST_F(Timeline, ClickingAMarkerSelectsItsKeys) {
  QSignalSpy changed(&widget_, &TimelineWidget::selectionChanged);
  click(marker("arm", 10));
  EXPECT_EQ(widget_.selectedKeys().size(), 3u) << "translation, rotation and scale";
  EXPECT_EQ(selectedCount("arm", 10), 3u);
  EXPECT_GT(changed.count(), 0);
  click(marker("leg", 5));
  ASSERT_EQ(widget_.selectedKeys().size(), 1u);
  EXPECT_EQ(widget_.selectedKeys()[0], (KeyId{"leg", Channel::Translation, 5}));
  // The summary row's marker holds every shown key at its frame.
  click(marker("", 20));
  EXPECT_EQ(selectedCount("arm", 20), 3u);
  EXPECT_EQ(widget_.selectedKeys().size(), 3u);
  // A click on empty space clears.
  click(at(25, marker("leg", 5).y()));
  EXPECT_TRUE(widget_.selectedKeys().empty());
}

TEST_F(Timeline, ShiftClickAddsAndRemoves) {
  click(marker("arm", 10));
  click(marker("leg", 15), Qt::ShiftModifier);
  EXPECT_EQ(widget_.selectedKeys().size(), 4u);
  EXPECT_EQ(selectedCount("leg", 15), 1u);
  click(marker("arm", 10), Qt::ShiftModifier);  // toggles it off
  ASSERT_EQ(widget_.selectedKeys().size(), 1u);
  EXPECT_EQ(selectedCount("leg", 15), 1u);
}

TEST_F(Timeline, BoxSelectsTheMarkersInsideAndShiftAdds) {
  const int armY = marker("arm", 10).y();
  const int legY = marker("leg", 5).y();
  drag(at(3, armY - 7), at(17, legY + 7));
  EXPECT_EQ(widget_.selectedKeys().size(), 5u);
  EXPECT_EQ(selectedCount("arm", 10), 3u);
  EXPECT_EQ(selectedCount("leg", 5), 1u);
  EXPECT_EQ(selectedCount("leg", 15), 1u);
  EXPECT_EQ(selectedCount("arm", 0) + selectedCount("arm", 20), 0u);
  drag(at(18, armY - 7), at(22, armY + 7), Qt::ShiftModifier);
  EXPECT_EQ(widget_.selectedKeys().size(), 8u);
  EXPECT_EQ(selectedCount("arm", 20), 3u);
  drag(at(18, armY - 7), at(22, armY + 7));  // without Shift: replaces
  EXPECT_EQ(widget_.selectedKeys().size(), 3u);
}

TEST_F(Timeline, DraggingAKeyMovesItByWholeFramesWithAPreviewAndOneUndoStep) {
  const QPoint from = marker("arm", 10);
  QTest::mousePress(&widget_, Qt::LeftButton, Qt::NoModifier, from);
  moveTo(at(12, from.y()));
  moveTo(at(13.4, from.y()));
  // Live: the preview has the key on frame 13, the clip is untouched, no undo step yet.
  ASSERT_FALSE(doc_.previews.empty());
  ASSERT_TRUE(doc_.previews.back().has_value());
  EXPECT_EQ(framesOf(*doc_.previews.back(), "arm", Channel::Rotation), (std::vector<double>{0, 13, 20}));
  EXPECT_TRUE(clipsEqual(clip(), original_));
  EXPECT_EQ(stack().count(), 0);
  EXPECT_TRUE(widget_.markerPosition("arm", 13).has_value()) << "the timeline draws the preview";
  QTest::mouseRelease(&widget_, Qt::LeftButton, Qt::NoModifier, at(13.4, from.y()));

  for (Channel c : {Channel::Translation, Channel::Rotation, Channel::Scale})
    EXPECT_EQ(framesOf(clip(), "arm", c), (std::vector<double>{0, 13, 20})) << channelName(c);
  EXPECT_EQ(clip().tracks.at("arm").translation[1].value, original_.tracks.at("arm").translation[1].value);
  EXPECT_EQ(framesOf(clip(), "leg", Channel::Translation), (std::vector<double>{5, 15})) << "not selected";
  EXPECT_EQ(selectedCount("arm", 13), 3u) << "the moved keys stay selected";
  EXPECT_EQ(stack().count(), 1);
  EXPECT_EQ(stack().undoText(), "Move keys");
  EXPECT_FALSE(doc_.previews.back().has_value()) << "the preview ended";
  expectUndoRedo(Clip(clip()));
}

TEST_F(Timeline, CtrlDragMovesByFractionalFrames) {
  const QPoint from = marker("leg", 5);
  const QPoint to = at(8.37, from.y());
  const double expected = 5 + widget_.frameAtX(to.x()) - widget_.frameAtX(from.x());
  ASSERT_GT(std::abs(expected - std::round(expected)), 1e-3) << "pick another target frame";
  drag(from, to, Qt::ControlModifier);
  const auto frames = framesOf(clip(), "leg", Channel::Translation);
  ASSERT_EQ(frames.size(), 2u);
  EXPECT_NEAR(frames[0], expected, 1e-9);
  EXPECT_EQ(frames[1], 15.0);
  expectUndoRedo(Clip(clip()));
}

TEST_F(Timeline, DraggingASelectionMovesItTogether) {
  click(marker("arm", 10));
  click(marker("leg", 15), Qt::ShiftModifier);
  drag(marker("arm", 10), at(12, marker("arm", 10).y()));
  EXPECT_EQ(framesOf(clip(), "arm", Channel::Scale), (std::vector<double>{0, 12, 20}));
  EXPECT_EQ(framesOf(clip(), "leg", Channel::Translation), (std::vector<double>{5, 17}));
  EXPECT_EQ(widget_.selectedKeys().size(), 4u);
  expectUndoRedo(Clip(clip()));
  // A click (no drag) on one marker of a selection selects only it.
  click(marker("leg", 17));
  EXPECT_EQ(widget_.selectedKeys().size(), 1u);
}

TEST_F(Timeline, EscapeCancelsADrag) {
  const QPoint from = marker("arm", 10);
  QTest::mousePress(&widget_, Qt::LeftButton, Qt::NoModifier, from);
  moveTo(at(14, from.y()));
  ASSERT_TRUE(widget_.markerPosition("arm", 14).has_value());
  QTest::keyClick(&widget_, Qt::Key_Escape);
  QTest::mouseRelease(&widget_, Qt::LeftButton, Qt::NoModifier, at(14, from.y()));
  EXPECT_TRUE(clipsEqual(clip(), original_));
  EXPECT_EQ(stack().count(), 0);
  ASSERT_FALSE(doc_.previews.empty());
  EXPECT_FALSE(doc_.previews.back().has_value()) << "the editor was told the preview ended";
  EXPECT_TRUE(widget_.markerPosition("arm", 10).has_value());
  EXPECT_EQ(selectedCount("arm", 10), 3u);
}

TEST_F(Timeline, DeleteRemovesTheSelectedKeys) {
  click(marker("arm", 10));
  click(marker("leg", 5), Qt::ShiftModifier);
  QTest::keyClick(&widget_, Qt::Key_Delete);
  EXPECT_EQ(framesOf(clip(), "arm", Channel::Rotation), (std::vector<double>{0, 20}));
  EXPECT_EQ(framesOf(clip(), "leg", Channel::Translation), (std::vector<double>{15}));
  EXPECT_TRUE(widget_.selectedKeys().empty());
  EXPECT_EQ(stack().undoText(), "Delete keys");
  expectUndoRedo(Clip(clip()));
  // Deleting a track's last key removes its row.
  widget_.setSelectedKeys({{"leg", Channel::Translation, 15}});
  QTest::keyClick(&widget_, Qt::Key_Delete);
  EXPECT_FALSE(clip().tracks.contains("leg"));
  EXPECT_EQ(widget_.rowCount(), 1);
}

TEST_F(Timeline, ContextMenuSetsTheInterpolation) {
  const QPoint key = marker("arm", 10);
  QTest::mouseClick(&widget_, Qt::RightButton, Qt::NoModifier, key);
  QMenu* menu = widget_.contextMenu();
  ASSERT_TRUE(QTest::qWaitFor([&] { return menu->isVisible(); }, 2000));
  EXPECT_EQ(selectedCount("arm", 10), 3u) << "a right-click selects the marker under it";
  EXPECT_TRUE(widget_.interpolationAction(Interpolation::Bezier)->isChecked()) << "shows the keys' interpolation";
  QAction* constant = widget_.interpolationAction(Interpolation::Constant);
  QTest::mouseClick(menu, Qt::LeftButton, Qt::NoModifier, menu->actionGeometry(constant).center());
  EXPECT_TRUE(QTest::qWaitFor([&] { return !menu->isVisible(); }, 2000));

  const HandleTrack& arm = clip().tracks.at("arm");
  EXPECT_EQ(arm.translation[1].interpolation, Interpolation::Constant);
  EXPECT_EQ(arm.rotation[1].interpolation, Interpolation::Constant);
  EXPECT_EQ(arm.scale[1].interpolation, Interpolation::Constant);
  EXPECT_EQ(arm.translation[0].interpolation, Interpolation::Bezier) << "only the selected keys";
  EXPECT_EQ(stack().undoText(), "Set interpolation");
  expectUndoRedo(Clip(clip()));
  // And the sampled motion follows: constant holds the key at 10 until 20.
  EXPECT_EQ(sampleTrack(clip().tracks.at("arm"), 15).translation, arm.translation[1].value);
}

TEST_F(Timeline, CopyAndPasteKeysAtTheCurrentFrame) {
  click(marker("arm", 10));
  click(marker("leg", 15), Qt::ShiftModifier);
  QTest::keyClick(&widget_, Qt::Key_C, Qt::ControlModifier);
  EXPECT_EQ(stack().count(), 0) << "copying is not an edit";
  widget_.setCurrentFrame(25);
  QTest::keyClick(&widget_, Qt::Key_V, Qt::ControlModifier);
  // The earliest copied key lands on the current frame; the others keep their offsets.
  EXPECT_EQ(framesOf(clip(), "arm", Channel::Translation), (std::vector<double>{0, 10, 20, 25}));
  EXPECT_EQ(framesOf(clip(), "leg", Channel::Translation), (std::vector<double>{5, 15, 30}));
  EXPECT_EQ(clip().tracks.at("arm").rotation[3].value.coeffs(), clip().tracks.at("arm").rotation[1].value.coeffs());
  EXPECT_EQ(selectedCount("arm", 25), 3u) << "the pasted keys are selected";
  EXPECT_EQ(selectedCount("leg", 30), 1u);
  EXPECT_EQ(stack().undoText(), "Paste keys");
  expectUndoRedo(Clip(clip()));
}

TEST_F(Timeline, HandleFilterShowsOnlyTheGivenHandles) {
  click(marker("arm", 10));
  widget_.setHandleFilter({"leg"});
  ASSERT_EQ(widget_.rowCount(), 1);
  EXPECT_EQ(widget_.rowLabel(0), "leg");
  EXPECT_FALSE(widget_.markerPosition("arm", 10).has_value());
  EXPECT_TRUE(widget_.selectedKeys().empty()) << "keys no longer shown are deselected";
  QTest::keyClick(&widget_, Qt::Key_A, Qt::ControlModifier);
  EXPECT_EQ(widget_.selectedKeys().size(), 2u) << "select all takes the shown keys only";
  widget_.setHandleFilter({"arm", "nobody"});
  EXPECT_EQ(widget_.rowCount(), 3) << "a row for a handle without a track too";
  EXPECT_EQ(widget_.rowLabel(2), "nobody");
}

TEST_F(Timeline, UndoOfAnEditMadeElsewhereDropsSelectedKeysThatWentAway) {
  click(marker("arm", 10));
  drag(marker("arm", 10), at(11, marker("arm", 10).y()));
  ASSERT_EQ(selectedCount("arm", 11), 3u);
  stack().undo();  // the keys at 11 are gone
  EXPECT_TRUE(widget_.selectedKeys().empty());
}

TEST_F(Timeline, WithoutAnEditorTheTimelineOnlySelects) {
  widget_.setClipEditor(nullptr);
  click(marker("arm", 10));
  drag(marker("arm", 10), at(14, marker("arm", 10).y()));
  QTest::keyClick(&widget_, Qt::Key_Delete);
  EXPECT_TRUE(clipsEqual(clip(), original_));
  EXPECT_EQ(selectedCount("arm", 10), 3u);
}

}  // namespace
}  // namespace posemls::ui
