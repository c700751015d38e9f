#include "timeline/playback_controller.h"

#include <QAction>
#include <QApplication>
#include <QStyle>
#include <algorithm>
#include <cmath>
#include <exception>

namespace posemls::ui {

namespace {

/// Measures of the achieved frame rate span at least this long.
constexpr qint64 kMeasureMs = 500;

/// The frame `frame` plays as: wrapped by the clip's period (end - start; the end frame
/// is the next cycle's start, as in sampling) when looping.
double loopedFrame(const Clip& clip, double frame) {
  const double period = clip.endFrame - clip.startFrame;
  if (!(period > 0.0)) return clip.startFrame;
  double offset = std::fmod(frame - clip.startFrame, period);
  if (offset < 0.0) offset += period;
  return clip.startFrame + offset;
}

}  // namespace

PlaybackController::PlaybackController(QObject* parent) : QObject(parent) {
  timer_.setSingleShot(true);
  timer_.setTimerType(Qt::PreciseTimer);
  connect(&timer_, &QTimer::timeout, this, &PlaybackController::tick);

  playAction_ = addAction(tr("Play"), QKeySequence(Qt::Key_Space), &PlaybackController::togglePlayback);
  previousFrameAction_ = addAction(tr("Previous frame"), QKeySequence(Qt::Key_Left), &PlaybackController::stepBackward);
  nextFrameAction_ = addAction(tr("Next frame"), QKeySequence(Qt::Key_Right), &PlaybackController::stepForward);
  previousKeyAction_ = addAction(tr("Previous key"), QKeySequence(Qt::Key_Down), &PlaybackController::jumpToPreviousKey);
  nextKeyAction_ = addAction(tr("Next key"), QKeySequence(Qt::Key_Up), &PlaybackController::jumpToNextKey);
  startAction_ = addAction(tr("Jump to start"), QKeySequence(Qt::SHIFT | Qt::Key_Left), &PlaybackController::jumpToStart);
  endAction_ = addAction(tr("Jump to end"), QKeySequence(Qt::SHIFT | Qt::Key_Right), &PlaybackController::jumpToEnd);

  QStyle* style = QApplication::style();
  playAction_->setIcon(style->standardIcon(QStyle::SP_MediaPlay));
  previousFrameAction_->setIcon(style->standardIcon(QStyle::SP_MediaSeekBackward));
  nextFrameAction_->setIcon(style->standardIcon(QStyle::SP_MediaSeekForward));
  startAction_->setIcon(style->standardIcon(QStyle::SP_MediaSkipBackward));
  endAction_->setIcon(style->standardIcon(QStyle::SP_MediaSkipForward));
  previousKeyAction_->setIcon(style->standardIcon(QStyle::SP_ArrowLeft));
  nextKeyAction_->setIcon(style->standardIcon(QStyle::SP_ArrowRight));
  connect(this, &PlaybackController::playingChanged, this, [this, style](bool playing) {
    playAction_->setText(playing ? tr("Pause") : tr("Play"));
    playAction_->setIcon(style->standardIcon(playing ? QStyle::SP_MediaPause : QStyle::SP_MediaPlay));
  });
  for (QAction* action : actions_) action->setEnabled(false);
}

QAction* PlaybackController::addAction(const QString& text, const QKeySequence& shortcut, void (PlaybackController::*slot)()) {
  auto* action = new QAction(text, this);
  action->setShortcut(shortcut);
  action->setToolTip(text + " (" + shortcut.toString(QKeySequence::NativeText) + ")");
  connect(action, &QAction::triggered, this, slot);
  actions_ << action;
  return action;
}

void PlaybackController::setClip(const Clip* clip) {
  if (!clip) pause();
  clip_ = clip;
  for (QAction* action : actions_) action->setEnabled(clip_ != nullptr);
  refresh();
}

void PlaybackController::setHandleFilter(const QStringList& handles) {
  filter_.clear();
  for (const QString& name : handles) filter_.push_back(name.toStdString());
}

void PlaybackController::refresh() {
  if (playing_) restartClock();
}

void PlaybackController::setCurrentFrame(double frame) {
  if (!std::isfinite(frame) || frame == currentFrame_) return;
  showFrame(frame);
  if (playing_) restartClock();  // go on playing from here
}

void PlaybackController::showFrame(double frame) {
  currentFrame_ = frame;
  try {
    emit frameChanged(frame);
  } catch (const std::exception& e) {
    pause();
    emit playbackFailed(tr("Frame %1: %2").arg(frame).arg(QString::fromUtf8(e.what())));
  }
}

void PlaybackController::restartClock() {
  ++clockGeneration_;
  baseFrame_ = currentFrame_;
  lastStep_ = 0;
  clock_.start();
  measureClock_.start();
  measureFrames_ = 0;
  if (playing_) scheduleTick();
}

void PlaybackController::play() {
  if (!clip_ || playing_) return;
  const bool atEnd = !clip_->loop && currentFrame_ >= clip_->endFrame;
  if (atEnd || currentFrame_ < clip_->startFrame || currentFrame_ > clip_->endFrame) showFrame(clip_->startFrame);
  if (!clip_) return;  // a slot of frameChanged cleared the clip
  playing_ = true;
  shownFrames_ = 0;
  droppedFrames_ = 0;
  restartClock();
  emit playingChanged(true);
}

void PlaybackController::pause() {
  if (!playing_) return;
  playing_ = false;
  timer_.stop();
  emit playingChanged(false);
}

void PlaybackController::togglePlayback() {
  if (playing_) pause();
  else
    play();
}

void PlaybackController::scheduleTick() {
  if (!playing_ || !clip_) return;
  // The next frame is due at (lastStep_ + 1) / fps seconds on the clock.
  const double dueNs = double(lastStep_ + 1) / clip_->fps * 1e9;
  const double waitMs = (dueNs - double(clock_.nsecsElapsed())) * 1e-6;
  timer_.start(static_cast<int>(std::clamp(std::ceil(waitMs), 0.0, 1000.0)));
}

void PlaybackController::tick() {
  if (!playing_ || !clip_) return;
  const qint64 step = static_cast<qint64>(std::floor(double(clock_.nsecsElapsed()) * 1e-9 * clip_->fps));
  if (step > lastStep_) {
    droppedFrames_ += static_cast<int>(step - lastStep_ - 1);
    lastStep_ = step;
    double frame = baseFrame_ + double(step);
    bool finished = false;
    if (clip_->loop) {
      if (frame >= clip_->endFrame) frame = loopedFrame(*clip_, frame);
    } else if (frame >= clip_->endFrame) {
      frame = clip_->endFrame;
      finished = true;
    }
    ++shownFrames_;
    ++measureFrames_;
    const int generation = clockGeneration_;
    showFrame(frame);
    if (!playing_ || !clip_) return;             // a slot paused, or the frame failed
    if (generation != clockGeneration_) return;  // a slot moved the frame: the clock restarted
    if (const qint64 ms = measureClock_.elapsed(); ms >= kMeasureMs) {
      achievedFps_ = measureFrames_ * 1000.0 / double(ms);
      measureFrames_ = 0;
      measureClock_.start();
      emit achievedFpsMeasured(achievedFps_);
    }
    if (finished) {
      pause();
      return;
    }
  }
  scheduleTick();
}

void PlaybackController::stepForward() { setCurrentFrame(std::floor(currentFrame_ + kFrameEpsilon) + 1.0); }

void PlaybackController::stepBackward() { setCurrentFrame(std::ceil(currentFrame_ - kFrameEpsilon) - 1.0); }

void PlaybackController::jumpToStart() {
  if (clip_) setCurrentFrame(clip_->startFrame);
}

void PlaybackController::jumpToEnd() {
  if (clip_) setCurrentFrame(clip_->endFrame);
}

void PlaybackController::jumpToNextKey() {
  if (!clip_) return;
  if (const auto frame = nextKeyFrame(*clip_, currentFrame_, filter_)) setCurrentFrame(*frame);
}

void PlaybackController::jumpToPreviousKey() {
  if (!clip_) return;
  if (const auto frame = previousKeyFrame(*clip_, currentFrame_, filter_)) setCurrentFrame(*frame);
}

}  // namespace posemls::ui
