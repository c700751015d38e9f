// The timeline, driven with the mouse and keys like a user: scrubbing, selecting
// (click, shift-click, box), moving keys (whole frames, fractional with Ctrl, live preview,
// Escape), Delete, interpolation from the context menu, copy and paste; every edit one
// undo step whose undo and redo restore the clips exactly. Also the dock's range controls,
// insert key and auto key, and the undo command's merging.

#include <gtest/gtest.h>

#include <QAction>
#include <QApplication>
#include <QDoubleSpinBox>
#include <QMenu>
#include <QMouseEvent>
#include <QSignalSpy>
#include <QTest>
#include <QToolButton>
#include <QUndoStack>
#include <cmath>
#include <memory>
#include <optional>

#include "clip_editor.h"
#include "playback_controller.h"
#include "posemls/animation.h"
#include "posemls/errors.h"
#include "timeline_clip_command.h"
#include "timeline_dock.h"
#include "timeline_keying.h"
#include "timeline_widget.h"

namespace posemls::ui {
namespace {

using Eigen::Quaternionf;
using Eigen::Vector2f;
using Eigen::Vector3f;

/// "arm" keyed on all three channels at 0, 10, 20; "leg" keyed on translation at 5, 15.
Clip testClip() {
  Clip clip;
  clip.name = "wave";
  clip.endFrame = 30;
  for (double f : {0.0, 10.0, 20.0}) {
    const float v = static_cast<float>(f);
    insertKey(clip, "arm", TranslationKey{f, Vector3f(v, 1, 2)});
    insertKey(clip, "arm", RotationKey{f, Quaternionf(Eigen::AngleAxisf(0.05f * v, Vector3f::UnitZ()))});
    insertKey(clip, "arm", ScaleKey{f, Vector2f(1 + 0.1f * v, 1)});
  }
  for (double f : {5.0, 15.0}) insertKey(clip, "leg", TranslationKey{f, Vector3f(0, static_cast<float>(f), 0)});
  return clip;
}

/// A rig of two points, "arm" and "leg".
Rig testRig() {
  Rig rig;
  rig.name = "test";
  Handle arm;
  arm.name = "arm";
  Handle leg = arm;
  leg.name = "leg";
  leg.head = leg.tail = Vector3f(1, 0, 0);
  rig.handles = {arm, leg};
  return rig;
}

std::vector<double> framesOf(const Clip& clip, const std::string& handle, Channel channel) {
  std::vector<double> out;
  for (const KeyId& key : allKeys(clip))
    if (key.handle == handle && key.channel == channel) out.push_back(key.frame);
  return out;
}

/// The timeline on a clip it edits through a QUndoStack, as the document will.
class Timeline : public testing::Test {
 protected:
  void SetUp() override {
    clip_ = testClip();
    editor_ = std::make_unique<UndoStackClipEditor>(
        &stack_, [this] { return &clip_; },
        [this](const Clip& clip) {
          clip_ = clip;
          widget_.refresh();
        },
        [this](const Clip* preview) { previews_.push_back(preview ? std::optional<Clip>(*preview) : std::nullopt); });
    widget_.setClip(&clip_);
    widget_.setClipEditor(editor_.get());
    widget_.resize(800, 160);
    widget_.show();
    ASSERT_TRUE(QTest::qWaitForWindowExposed(&widget_));
    widget_.activateWindow();
    ASSERT_TRUE(QTest::qWaitForWindowActive(&widget_));
    ASSERT_EQ(widget_.rowCount(), 3);  // summary, arm, leg
  }

  QPoint marker(const char* handle, double frame) {
    const auto at = widget_.markerPosition(handle, frame);
    EXPECT_TRUE(at.has_value()) << "no marker of '" << handle << "' at " << frame;
    return at.value_or(QPoint());
  }
  QPoint ruler(double frame) const {
    return QPoint(qRound(widget_.xForFrame(frame)), widget_.rulerRect().center().y());
  }
  QPoint at(double frame, int y) const { return QPoint(qRound(widget_.xForFrame(frame)), y); }

  /// A mouse move with the left button held and `modifiers` (QTest::mouseMove has none).
  void moveTo(QPoint pos, Qt::KeyboardModifiers modifiers = Qt::NoModifier) {
    QMouseEvent event(QEvent::MouseMove, QPointF(pos), widget_.mapToGlobal(QPointF(pos)), Qt::NoButton,
                      Qt::LeftButton, modifiers);
    QApplication::sendEvent(&widget_, &event);
  }
  void drag(QPoint from, QPoint to, Qt::KeyboardModifiers modifiers = Qt::NoModifier) {
    QTest::mousePress(&widget_, Qt::LeftButton, modifiers, from);
    for (int i = 1; i <= 4; ++i) moveTo(from + (to - from) * i / 4, modifiers);
    QTest::mouseRelease(&widget_, Qt::LeftButton, modifiers, to);
  }
  void click(QPoint pos, Qt::KeyboardModifiers modifiers = Qt::NoModifier) {
    QTest::mouseClick(&widget_, Qt::LeftButton, modifiers, pos);
  }

  /// Undo then redo of the one step on the stack restore `original_` then `after`.
  void expectUndoRedo(const Clip& after) {
    ASSERT_EQ(stack_.count(), 1);
    stack_.undo();
    EXPECT_TRUE(clipsEqual(clip_, original_)) << "undo restores the clip";
    stack_.redo();
    EXPECT_TRUE(clipsEqual(clip_, after)) << "redo restores the edit";
  }

  std::size_t selectedCount(const std::string& handle, double frame) const {
    return static_cast<std::size_t>(
        std::count_if(widget_.selectedKeys().begin(), widget_.selectedKeys().end(), [&](const KeyId& key) {
          return key.handle == handle && std::abs(key.frame - frame) < 1e-9;
        }));
  }

  Clip clip_;
  const Clip original_ = testClip();
  QUndoStack stack_;
  std::vector<std::optional<Clip>> previews_;
  std::unique_ptr<UndoStackClipEditor> editor_;
  TimelineWidget widget_;
};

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
  EXPECT_EQ(stack_.count(), 0) << "scrubbing is not an edit";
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
  ASSERT_FALSE(previews_.empty());
  ASSERT_TRUE(previews_.back().has_value());
  EXPECT_EQ(framesOf(*previews_.back(), "arm", Channel::Rotation), (std::vector<double>{0, 13, 20}));
  EXPECT_TRUE(clipsEqual(clip_, original_));
  EXPECT_EQ(stack_.count(), 0);
  EXPECT_TRUE(widget_.markerPosition("arm", 13).has_value()) << "the timeline draws the preview";
  QTest::mouseRelease(&widget_, Qt::LeftButton, Qt::NoModifier, at(13.4, from.y()));

  for (Channel c : {Channel::Translation, Channel::Rotation, Channel::Scale})
    EXPECT_EQ(framesOf(clip_, "arm", c), (std::vector<double>{0, 13, 20})) << channelName(c);
  EXPECT_EQ(clip_.tracks.at("arm").translation[1].value, original_.tracks.at("arm").translation[1].value);
  EXPECT_EQ(framesOf(clip_, "leg", Channel::Translation), (std::vector<double>{5, 15})) << "not selected";
  EXPECT_EQ(selectedCount("arm", 13), 3u) << "the moved keys stay selected";
  EXPECT_EQ(stack_.count(), 1);
  EXPECT_EQ(stack_.undoText(), "Move keys");
  EXPECT_FALSE(previews_.back().has_value()) << "the preview ended";
  expectUndoRedo(Clip(clip_));
}

TEST_F(Timeline, CtrlDragMovesByFractionalFrames) {
  const QPoint from = marker("leg", 5);
  const QPoint to = at(8.37, from.y());
  const double expected = 5 + widget_.frameAtX(to.x()) - widget_.frameAtX(from.x());
  ASSERT_GT(std::abs(expected - std::round(expected)), 1e-3) << "pick another target frame";
  drag(from, to, Qt::ControlModifier);
  const auto frames = framesOf(clip_, "leg", Channel::Translation);
  ASSERT_EQ(frames.size(), 2u);
  EXPECT_NEAR(frames[0], expected, 1e-9);
  EXPECT_EQ(frames[1], 15.0);
  expectUndoRedo(Clip(clip_));
}

TEST_F(Timeline, DraggingASelectionMovesItTogether) {
  click(marker("arm", 10));
  click(marker("leg", 15), Qt::ShiftModifier);
  drag(marker("arm", 10), at(12, marker("arm", 10).y()));
  EXPECT_EQ(framesOf(clip_, "arm", Channel::Scale), (std::vector<double>{0, 12, 20}));
  EXPECT_EQ(framesOf(clip_, "leg", Channel::Translation), (std::vector<double>{5, 17}));
  EXPECT_EQ(widget_.selectedKeys().size(), 4u);
  expectUndoRedo(Clip(clip_));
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
  EXPECT_TRUE(clipsEqual(clip_, original_));
  EXPECT_EQ(stack_.count(), 0);
  ASSERT_FALSE(previews_.empty());
  EXPECT_FALSE(previews_.back().has_value()) << "the editor was told the preview ended";
  EXPECT_TRUE(widget_.markerPosition("arm", 10).has_value());
  EXPECT_EQ(selectedCount("arm", 10), 3u);
}

TEST_F(Timeline, DeleteRemovesTheSelectedKeys) {
  click(marker("arm", 10));
  click(marker("leg", 5), Qt::ShiftModifier);
  QTest::keyClick(&widget_, Qt::Key_Delete);
  EXPECT_EQ(framesOf(clip_, "arm", Channel::Rotation), (std::vector<double>{0, 20}));
  EXPECT_EQ(framesOf(clip_, "leg", Channel::Translation), (std::vector<double>{15}));
  EXPECT_TRUE(widget_.selectedKeys().empty());
  EXPECT_EQ(stack_.undoText(), "Delete keys");
  expectUndoRedo(Clip(clip_));
  // Deleting a track's last key removes its row.
  widget_.setSelectedKeys({{"leg", Channel::Translation, 15}});
  QTest::keyClick(&widget_, Qt::Key_Delete);
  EXPECT_FALSE(clip_.tracks.contains("leg"));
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

  const HandleTrack& arm = clip_.tracks.at("arm");
  EXPECT_EQ(arm.translation[1].interpolation, Interpolation::Constant);
  EXPECT_EQ(arm.rotation[1].interpolation, Interpolation::Constant);
  EXPECT_EQ(arm.scale[1].interpolation, Interpolation::Constant);
  EXPECT_EQ(arm.translation[0].interpolation, Interpolation::Bezier) << "only the selected keys";
  EXPECT_EQ(stack_.undoText(), "Set interpolation");
  expectUndoRedo(Clip(clip_));
  // And the sampled motion follows: constant holds the key at 10 until 20.
  EXPECT_EQ(sampleTrack(clip_.tracks.at("arm"), 15).translation, arm.translation[1].value);
}

TEST_F(Timeline, CopyAndPasteKeysAtTheCurrentFrame) {
  click(marker("arm", 10));
  click(marker("leg", 15), Qt::ShiftModifier);
  QTest::keyClick(&widget_, Qt::Key_C, Qt::ControlModifier);
  EXPECT_EQ(stack_.count(), 0) << "copying is not an edit";
  widget_.setCurrentFrame(25);
  QTest::keyClick(&widget_, Qt::Key_V, Qt::ControlModifier);
  // The earliest copied key lands on the current frame; the others keep their offsets.
  EXPECT_EQ(framesOf(clip_, "arm", Channel::Translation), (std::vector<double>{0, 10, 20, 25}));
  EXPECT_EQ(framesOf(clip_, "leg", Channel::Translation), (std::vector<double>{5, 15, 30}));
  EXPECT_EQ(clip_.tracks.at("arm").rotation[3].value.coeffs(), clip_.tracks.at("arm").rotation[1].value.coeffs());
  EXPECT_EQ(selectedCount("arm", 25), 3u) << "the pasted keys are selected";
  EXPECT_EQ(selectedCount("leg", 30), 1u);
  EXPECT_EQ(stack_.undoText(), "Paste keys");
  expectUndoRedo(Clip(clip_));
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
  stack_.undo();  // the keys at 11 are gone
  EXPECT_TRUE(widget_.selectedKeys().empty());
}

TEST_F(Timeline, WithoutAnEditorTheTimelineOnlySelects) {
  widget_.setClipEditor(nullptr);
  click(marker("arm", 10));
  drag(marker("arm", 10), at(14, marker("arm", 10).y()));
  QTest::keyClick(&widget_, Qt::Key_Delete);
  EXPECT_TRUE(clipsEqual(clip_, original_));
  EXPECT_EQ(selectedCount("arm", 10), 3u);
}

// ---- the undo command -----------------------------------------------------------------------

TEST_F(Timeline, MergesMergeableEditsOfTheSameTextAndDropsNoOps) {
  Clip clip = testClip();
  const Clip a = clip;
  Clip b = a;
  b.fps = 24;
  Clip c = a;
  c.fps = 25;
  const auto apply = [&clip](const Clip& to) { clip = to; };
  QUndoStack stack;
  stack.push(new TimelineClipCommand(a, b, apply, "Set frame rate", true));
  stack.push(new TimelineClipCommand(b, c, apply, "Set frame rate", true));
  EXPECT_EQ(stack.count(), 1) << "successive steps merge";
  EXPECT_TRUE(clipsEqual(clip, c));
  stack.undo();
  EXPECT_TRUE(clipsEqual(clip, a));
  stack.redo();
  EXPECT_TRUE(clipsEqual(clip, c));
  stack.push(new TimelineClipCommand(c, a, apply, "Set frame rate", true));
  EXPECT_EQ(stack.count(), 0) << "back where it started: the merged step is dropped";
  EXPECT_TRUE(clipsEqual(clip, a));

  stack.push(new TimelineClipCommand(a, b, apply, "Set frame rate", true));
  stack.push(new TimelineClipCommand(b, c, apply, "Set start frame", true));
  stack.push(new TimelineClipCommand(c, b, apply, "Move keys"));
  stack.push(new TimelineClipCommand(b, c, apply, "Move keys"));
  EXPECT_EQ(stack.count(), 4) << "other texts and non-mergeable edits stay apart";
  while (stack.canUndo()) stack.undo();
  EXPECT_TRUE(clipsEqual(clip, a));
}

TEST_F(Timeline, UndoStackEditorPushesOnlyRealChanges) {
  Clip clip = testClip();
  QUndoStack stack;
  UndoStackClipEditor editor(&stack, [&] { return &clip; }, [&](const Clip& to) { clip = to; });
  editor.applyClipEdit(clip, "Nothing", false);
  EXPECT_EQ(stack.count(), 0);
  Clip after = clip;
  after.loop = true;
  editor.applyClipEdit(after, "Loop playback", false);
  EXPECT_EQ(stack.count(), 1);
  EXPECT_TRUE(clip.loop);
}

// ---- keying helpers -------------------------------------------------------------------------

TEST_F(Timeline, InsertKeyAndAutoKeyFromAPose) {
  const Rig rig = testRig();
  const Clip clip = testClip();
  Pose before = Pose::rest(rig.handles.size());
  Pose after = before;
  after.locals[1].translation = Vector3f(0, 3, 0);
  after.locals[1].rotation = Quaternionf(Eigen::AngleAxisf(0.5f, Vector3f::UnitX()));

  EXPECT_EQ(changedHandles(rig, before, after), QStringList{"leg"});
  EXPECT_FALSE(autoKeyedClip(clip, rig, before, before, 7).has_value());
  const auto keyed = autoKeyedClip(clip, rig, before, after, 7);
  ASSERT_TRUE(keyed.has_value());
  EXPECT_EQ(framesOf(*keyed, "leg", Channel::Translation), (std::vector<double>{5, 7, 15}));
  EXPECT_EQ(framesOf(*keyed, "leg", Channel::Rotation), (std::vector<double>{7}));
  EXPECT_EQ(framesOf(*keyed, "arm", Channel::Translation), framesOf(clip, "arm", Channel::Translation));
  EXPECT_TRUE(sampleClip(*keyed, rig, 7).locals[1].rotation.isApprox(after.locals[1].rotation));

  const Clip all = clipWithPoseKeys(clip, rig, after, 12, {});
  EXPECT_EQ(framesOf(all, "arm", Channel::Scale), (std::vector<double>{0, 10, 12, 20}));
  EXPECT_EQ(framesOf(all, "leg", Channel::Scale), (std::vector<double>{12}));
  EXPECT_THROW(clipWithPoseKeys(clip, rig, after, 12, {"elbow"}), RigError);
  EXPECT_THROW(changedHandles(rig, before, Pose::rest(5)), SolveError);
}

// ---- the dock ---------------------------------------------------------------------------------

class DockedTimeline : public testing::Test {
 protected:
  void SetUp() override {
    clip_ = testClip();
    editor_ = std::make_unique<UndoStackClipEditor>(&stack_, [this] { return &clip_; }, [this](const Clip& clip) {
      clip_ = clip;
      dock_.refresh();
    });
    dock_.setClip(&clip_);
    dock_.setClipEditor(editor_.get());
    dock_.resize(1000, 220);
    dock_.show();
    ASSERT_TRUE(QTest::qWaitForWindowExposed(&dock_));
  }

  Clip clip_;
  const Clip original_ = testClip();
  QUndoStack stack_;
  std::unique_ptr<UndoStackClipEditor> editor_;
  TimelineDock dock_;
};

TEST_F(DockedTimeline, RangeFpsAndLoopControlsAreUndoableEdits) {
  EXPECT_EQ(dock_.fpsBox()->value(), 30.0);
  EXPECT_EQ(dock_.endFrameBox()->value(), 30.0);
  dock_.fpsBox()->setValue(24);
  dock_.fpsBox()->setValue(25);
  EXPECT_EQ(clip_.fps, 25.0);
  EXPECT_EQ(framesOf(clip_, "arm", Channel::Translation), (std::vector<double>{0, 10, 20})) << "keys keep frames";
  EXPECT_EQ(stack_.count(), 1) << "spin-box steps merge";
  dock_.endFrameBox()->setValue(48);
  EXPECT_EQ(clip_.endFrame, 48.0);
  dock_.startFrameBox()->setValue(60);  // past the end: the end follows
  EXPECT_EQ(clip_.startFrame, 60.0);
  EXPECT_EQ(clip_.endFrame, 60.0);
  QTest::mouseClick(dock_.loopButton(), Qt::LeftButton);
  EXPECT_TRUE(clip_.loop);
  EXPECT_EQ(stack_.count(), 4);
  while (stack_.canUndo()) stack_.undo();
  EXPECT_TRUE(clipsEqual(clip_, original_));
  EXPECT_EQ(dock_.fpsBox()->value(), 30.0) << "the controls follow undo";
  EXPECT_FALSE(dock_.loopButton()->isChecked());
}

TEST_F(DockedTimeline, ScrubbingMovesThePlaybackFrame) {
  TimelineWidget* timeline = dock_.timeline();
  QSignalSpy frames(dock_.playback(), &PlaybackController::frameChanged);
  const QPoint at(qRound(timeline->xForFrame(9)), timeline->rulerRect().center().y());
  QTest::mouseClick(timeline, Qt::LeftButton, Qt::NoModifier, at);
  EXPECT_EQ(dock_.playback()->currentFrame(), 9.0);
  EXPECT_EQ(frames.count(), 1);
  EXPECT_EQ(dock_.currentFrameBox()->value(), 9.0);
  dock_.currentFrameBox()->setValue(4);
  EXPECT_EQ(dock_.playback()->currentFrame(), 4.0);
  EXPECT_EQ(timeline->currentFrame(), 4.0);
}

TEST_F(DockedTimeline, InsertKeyAndAutoKeyAtTheCurrentFrame) {
  const Rig rig = testRig();
  Pose pose = Pose::rest(rig.handles.size());
  pose.locals[0].translation = Vector3f(4, 5, 6);
  dock_.playback()->setCurrentFrame(12);
  ASSERT_TRUE(dock_.insertPoseKeys(rig, pose, {"arm"}));
  EXPECT_EQ(framesOf(clip_, "arm", Channel::Rotation), (std::vector<double>{0, 10, 12, 20}));
  EXPECT_EQ(clip_.tracks.at("arm").translation[2].value, Vector3f(4, 5, 6));
  EXPECT_FALSE(clip_.tracks.at("leg").translation.size() != 2) << "only the named handle";
  EXPECT_EQ(stack_.undoText(), "Insert key");
  EXPECT_TRUE(dock_.timeline()->markerPosition("arm", 12).has_value());

  QSignalSpy failed(&dock_, &TimelineDock::editFailed);
  EXPECT_FALSE(dock_.insertPoseKeys(rig, pose, {"elbow"}));
  ASSERT_EQ(failed.count(), 1);
  EXPECT_TRUE(failed.last().at(0).toString().contains("elbow")) << failed.last().at(0).toString().toStdString();
  EXPECT_EQ(stack_.count(), 1);

  Pose moved = pose;
  moved.locals[1].scale = Vector2f(2, 2);
  EXPECT_FALSE(dock_.autoKeyPose(rig, pose, moved)) << "auto key is off";
  dock_.autoKeyAction()->setChecked(true);
  ASSERT_TRUE(dock_.autoKeyPose(rig, pose, moved));
  EXPECT_EQ(framesOf(clip_, "leg", Channel::Scale), (std::vector<double>{12}));
  EXPECT_EQ(framesOf(clip_, "arm", Channel::Scale), (std::vector<double>{0, 10, 12, 20})) << "arm did not change";
  EXPECT_EQ(stack_.undoText(), "Auto key");
  while (stack_.canUndo()) stack_.undo();
  EXPECT_TRUE(clipsEqual(clip_, original_));
}

TEST_F(DockedTimeline, ShortcutActionsHaveTheIssuesKeys) {
  QStringList shortcuts;
  for (QAction* action : dock_.shortcutActions()) shortcuts << action->shortcut().toString();
  for (const char* key : {"Space", "Left", "Right", "Up", "Down", "Shift+Left", "Shift+Right", "I"})
    EXPECT_TRUE(shortcuts.contains(key)) << key;
}

}  // namespace
}  // namespace posemls::ui
