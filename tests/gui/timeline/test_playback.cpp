// Playback: real time from a clock (the frame shown is the elapsed time times the fps,
// with frames dropped, not slowed down, when showing one is slow), loop and stop at the
// end, the achieved fps, stepping, start/end and previous/next key, and the shortcuts.
// Timing checks compare each frame with the time it was shown at, so a loaded machine
// changes how many frames are shown, not whether the checks hold.

#include <gtest/gtest.h>

#include <QAction>
#include <QElapsedTimer>
#include <QSignalSpy>
#include <QTest>
#include <QThread>
#include <QWidget>
#include <cmath>
#include <vector>

#include "posemls/animation/animation.h"
#include "timeline/playback_controller.h"

namespace posemls::ui {
namespace {

/// 0..300 at 30 fps; "arm" keyed at 0, 12 and 40, "leg" at 20.
Clip testClip() {
  Clip clip;
  clip.name = "walk";
  clip.fps = 30;
  clip.endFrame = 300;
  for (double f : {0.0, 12.0, 40.0}) insertKey(clip, "arm", TranslationKey{f, Eigen::Vector3f::Zero()});
  insertKey(clip, "leg", ScaleKey{20, Eigen::Vector2f(2, 2)});
  return clip;
}

struct Shown {
  double seconds;  ///< since play(), when the frame was shown
  double frame;
};

class Playback : public testing::Test {
 protected:
  void SetUp() override {
    clip_ = testClip();
    controller_.setClip(&clip_);
    connect();
  }

  void connect() {
    QObject::connect(&controller_, &PlaybackController::frameChanged, &controller_, [this](double frame) {
      shown_.push_back({clock_.isValid() ? clock_.nsecsElapsed() * 1e-9 : 0.0, frame});
      if (frameCostMs_ > 0) QThread::msleep(static_cast<unsigned long>(frameCostMs_));
    });
  }

  /// Plays for `seconds` of real time, then pauses.
  void playFor(double seconds) {
    shown_.clear();
    clock_.start();
    controller_.play();
    ASSERT_TRUE(controller_.isPlaying());
    while (clock_.elapsed() < static_cast<qint64>(seconds * 1000) && controller_.isPlaying()) QTest::qWait(10);
    controller_.pause();
  }

  /// Every frame was the one due at the time it was shown: floor(seconds * fps) after
  /// `from`, give or take what happens between computing it and showing it.
  void expectFramesFollowTheClock(double from) {
    for (const Shown& s : shown_) {
      const double due = from + s.seconds * clip_.fps;
      EXPECT_LE(s.frame, due + 0.01) << "at " << s.seconds << " s";
      EXPECT_GE(s.frame, due - 2.0) << "at " << s.seconds << " s";
    }
  }

  Clip clip_;
  PlaybackController controller_;
  QElapsedTimer clock_;
  std::vector<Shown> shown_;
  int frameCostMs_ = 0;
};

TEST_F(Playback, PlaysInRealTimeAtTheClipsFps) {
  QSignalSpy playing(&controller_, &PlaybackController::playingChanged);
  QSignalSpy measured(&controller_, &PlaybackController::achievedFpsMeasured);
  playFor(0.7);
  ASSERT_EQ(playing.count(), 2);
  EXPECT_TRUE(playing.at(0).at(0).toBool());
  EXPECT_FALSE(playing.at(1).at(0).toBool());
  ASSERT_FALSE(shown_.empty());
  expectFramesFollowTheClock(0);
  EXPECT_GE(controller_.currentFrame(), 15.0) << "0.7 s at 30 fps is frame 21";
  EXPECT_LE(controller_.currentFrame(), 0.7 * 30 + 6);
  for (std::size_t i = 1; i < shown_.size(); ++i) EXPECT_GT(shown_[i].frame, shown_[i - 1].frame);
  EXPECT_EQ(controller_.shownFrames() + controller_.droppedFrames(), static_cast<int>(controller_.currentFrame()));
  ASSERT_GE(measured.count(), 1);
  EXPECT_GT(controller_.achievedFps(), 10.0);
  EXPECT_LT(controller_.achievedFps(), 40.0);
}

TEST_F(Playback, DropsFramesRatherThanSlowingDownWhenAFrameIsSlow) {
  frameCostMs_ = 100;  // three frames' time at 30 fps
  QSignalSpy measured(&controller_, &PlaybackController::achievedFpsMeasured);
  playFor(0.6);
  ASSERT_GE(shown_.size(), 2u);
  expectFramesFollowTheClock(0);
  // Slowed down, 0.6 s of 100 ms frames would reach frame 6; in real time it is near 18.
  EXPECT_GE(controller_.currentFrame(), 12.0);
  EXPECT_LE(shown_.size(), 8u);
  EXPECT_GE(controller_.droppedFrames(), controller_.shownFrames()) << "about two of every three dropped";
  ASSERT_GE(measured.count(), 1);
  EXPECT_LT(controller_.achievedFps(), 15.0) << "about 10 frames shown per second";
}

TEST_F(Playback, LoopWrapsToTheStart) {
  clip_.loop = true;
  clip_.startFrame = 2;
  clip_.endFrame = 8;
  controller_.refresh();
  playFor(0.8);  // 24 frames: the 6-frame range four times
  ASSERT_FALSE(shown_.empty());
  int wraps = 0;
  for (std::size_t i = 0; i < shown_.size(); ++i) {
    EXPECT_GE(shown_[i].frame, 2.0);
    EXPECT_LT(shown_[i].frame, 8.0) << "the end frame is the next cycle's start";
    if (i > 0 && shown_[i].frame < shown_[i - 1].frame) ++wraps;
  }
  EXPECT_GE(wraps, 2);
}

TEST_F(Playback, StopsAtTheEndWithoutLoopAndRestartsFromTheStart) {
  clip_.endFrame = 6;
  QSignalSpy playing(&controller_, &PlaybackController::playingChanged);
  controller_.play();
  ASSERT_TRUE(QTest::qWaitFor([&] { return !controller_.isPlaying(); }, 3000));
  EXPECT_EQ(controller_.currentFrame(), 6.0);
  EXPECT_EQ(playing.count(), 2);
  shown_.clear();
  controller_.play();  // from the end: starts over
  ASSERT_FALSE(shown_.empty());
  EXPECT_EQ(shown_.front().frame, 0.0);
  controller_.pause();
}

TEST_F(Playback, MovingTheFrameWhilePlayingGoesOnFromThere) {
  shown_.clear();
  controller_.play();
  QTest::qWait(100);
  controller_.setCurrentFrame(200);
  clock_.start();
  shown_.clear();
  while (clock_.elapsed() < 300) QTest::qWait(10);
  controller_.pause();
  ASSERT_FALSE(shown_.empty());
  expectFramesFollowTheClock(200);
  EXPECT_GE(controller_.currentFrame(), 203.0);
}

TEST_F(Playback, StepsWholeFramesAndJumpsToStartAndEnd) {
  controller_.setCurrentFrame(5);
  controller_.stepForward();
  EXPECT_EQ(controller_.currentFrame(), 6.0);
  controller_.stepBackward();
  controller_.stepBackward();
  EXPECT_EQ(controller_.currentFrame(), 4.0);
  controller_.setCurrentFrame(4.5);
  controller_.stepForward();
  EXPECT_EQ(controller_.currentFrame(), 5.0);
  controller_.setCurrentFrame(4.5);
  controller_.stepBackward();
  EXPECT_EQ(controller_.currentFrame(), 4.0);
  controller_.jumpToEnd();
  EXPECT_EQ(controller_.currentFrame(), 300.0);
  controller_.jumpToStart();
  EXPECT_EQ(controller_.currentFrame(), 0.0);
  EXPECT_FALSE(controller_.isPlaying());
}

TEST_F(Playback, JumpsToThePreviousAndNextKeyOfTheShownHandles) {
  controller_.setCurrentFrame(0);
  std::vector<double> frames;
  for (int i = 0; i < 4; ++i) {
    controller_.jumpToNextKey();
    frames.push_back(controller_.currentFrame());
  }
  EXPECT_EQ(frames, (std::vector<double>{12, 20, 40, 40})) << "stays on the last key";
  controller_.jumpToPreviousKey();
  EXPECT_EQ(controller_.currentFrame(), 20.0);
  controller_.setHandleFilter({"arm"});
  controller_.jumpToPreviousKey();
  EXPECT_EQ(controller_.currentFrame(), 12.0);
  controller_.jumpToNextKey();
  EXPECT_EQ(controller_.currentFrame(), 40.0);
}

TEST_F(Playback, ShortcutsDriveTheTransport) {
  QWidget window;
  window.addActions(controller_.actions());
  window.resize(200, 100);
  window.show();
  ASSERT_TRUE(QTest::qWaitForWindowExposed(&window));
  window.activateWindow();
  ASSERT_TRUE(QTest::qWaitForWindowActive(&window));
  QTest::keyClick(&window, Qt::Key_Right);
  EXPECT_EQ(controller_.currentFrame(), 1.0);
  QTest::keyClick(&window, Qt::Key_Left);
  EXPECT_EQ(controller_.currentFrame(), 0.0);
  QTest::keyClick(&window, Qt::Key_Up);
  EXPECT_EQ(controller_.currentFrame(), 12.0) << "Up: next key";
  QTest::keyClick(&window, Qt::Key_Down);
  EXPECT_EQ(controller_.currentFrame(), 0.0) << "Down: previous key";
  QTest::keyClick(&window, Qt::Key_Right, Qt::ShiftModifier);
  EXPECT_EQ(controller_.currentFrame(), 300.0);
  QTest::keyClick(&window, Qt::Key_Left, Qt::ShiftModifier);
  EXPECT_EQ(controller_.currentFrame(), 0.0);
  QTest::keyClick(&window, Qt::Key_Space);
  EXPECT_TRUE(controller_.isPlaying());
  EXPECT_EQ(controller_.playAction()->text(), "Pause");
  QTest::keyClick(&window, Qt::Key_Space);
  EXPECT_FALSE(controller_.isPlaying());
}

TEST_F(Playback, WithoutAClipNothingPlays) {
  controller_.setClip(nullptr);
  controller_.play();
  EXPECT_FALSE(controller_.isPlaying());
  controller_.jumpToNextKey();
  EXPECT_EQ(controller_.currentFrame(), 0.0);
  for (QAction* action : controller_.actions()) EXPECT_FALSE(action->isEnabled()) << action->text().toStdString();
}

}  // namespace
}  // namespace posemls::ui
