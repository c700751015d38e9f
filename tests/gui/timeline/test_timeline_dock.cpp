// The timeline dock: its range, frame-rate and loop controls as undoable edits of the
// document, scrubbing into the playback controller, insert key and auto key at the current
// frame through the document, its shortcuts.

#include <gtest/gtest.h>

#include <QAction>
#include <QDoubleSpinBox>
#include <QSignalSpy>
#include <QStringList>
#include <QTest>
#include <QToolButton>
#include <QUndoStack>
#include <memory>
#include <vector>

#include "document/document.h"
#include "posemls/animation/animation.h"
#include "posemls/base/errors.h"
#include "posemls/rig/pose.h"
#include "posemls/rig/rig.h"
#include "timeline/clip_editor.h"
#include "timeline/playback_controller.h"
#include "timeline/timeline_dock.h"
#include "timeline/timeline_widget.h"
#include "timeline_fixture.h"

namespace posemls::ui {
namespace {

using Eigen::Vector2f;
using Eigen::Vector3f;
using test::framesOf;
using test::testClip;
using test::testRig;

class DockedTimeline : public testing::Test {
 protected:
  void SetUp() override {
    dock_.setClip(&doc_.clip());
    dock_.setClipEditor(&doc_.editor);
    QObject::connect(&doc_.document, &Document::clipChanged, &dock_, [this] { dock_.refresh(); });
    QObject::connect(dock_.playback(), &PlaybackController::frameChanged, &doc_.document, &Document::setCurrentFrame);
    dock_.resize(1000, 220);
    dock_.show();
    ASSERT_TRUE(QTest::qWaitForWindowExposed(&dock_));
  }

  test::ClipDocument doc_;
  const Clip& clip_ = doc_.clip();
  const Clip original_ = testClip();
  QUndoStack& stack_ = doc_.stack();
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

TEST_F(DockedTimeline, InsertKeyAndAutoKeyGoThroughTheDocument) {
  Document& document = doc_.document;
  dock_.playback()->setCurrentFrame(12);
  ASSERT_EQ(document.currentFrame(), 12.0);
  Pose pose = document.pose();
  pose.locals[0].translation = Vector3f(4, 5, 6);
  document.setAutoKey(false);
  document.setPose(pose, "Move");
  EXPECT_EQ(framesOf(clip_, "arm", Channel::Rotation), (std::vector<double>{0, 10, 20})) << "auto key is off";
  document.insertKeys({"arm"});
  EXPECT_EQ(framesOf(clip_, "arm", Channel::Rotation), (std::vector<double>{0, 10, 12, 20}));
  EXPECT_EQ(clip_.tracks.at("arm").translation[2].value, Vector3f(4, 5, 6));
  EXPECT_EQ(clip_.tracks.at("leg").translation.size(), 2u) << "only the named handle";
  EXPECT_EQ(stack_.undoText(), "Insert key");
  EXPECT_TRUE(dock_.timeline()->markerPosition("arm", 12).has_value()) << "the dock shows the document's clip";
  const int steps = stack_.count();
  EXPECT_THROW(document.insertKeys({"elbow"}), RigError);
  EXPECT_EQ(stack_.count(), steps);

  document.setAutoKey(true);
  Pose moved = document.pose();
  moved.locals[1].scale = Vector2f(2, 2);
  document.setPose(moved, "Scale");
  EXPECT_EQ(framesOf(clip_, "leg", Channel::Scale), (std::vector<double>{12}));
  EXPECT_EQ(framesOf(clip_, "arm", Channel::Scale), (std::vector<double>{0, 10, 12, 20})) << "arm did not change";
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
