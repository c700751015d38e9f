#pragma once
// Transport: the current frame, real-time playback at the clip's frame rate, stepping and
// jumping, with the shortcut actions. Playback computes the frame from a QElapsedTimer,
// so when showing a frame takes longer than a frame lasts, frames are dropped and the
// animation keeps its speed.

#include <QElapsedTimer>
#include <QList>
#include <QObject>
#include <QStringList>
#include <QTimer>

#include "posemls/animation/animation.h"

class QAction;

namespace posemls::ui {

class PlaybackController : public QObject {
  Q_OBJECT

 public:
  explicit PlaybackController(QObject* parent = nullptr);

  /// Plays `clip` (not owned; nullptr: none, which pauses). Call refresh() when the clip
  /// it points to changes.
  void setClip(const Clip* clip);
  /// The clip played (nullptr: none).
  const Clip* clip() const { return clip_; }
  /// The handles whose keys previous/next key jump between; empty: every track.
  void setHandleFilter(const QStringList& handles);

  /// The frame shown now.
  double currentFrame() const { return currentFrame_; }
  /// Whether playback is running.
  bool isPlaying() const { return playing_; }
  /// The frame rate measured over the last half second or so of playback (frames shown
  /// per second of real time); 0 before the first measurement.
  double achievedFps() const { return achievedFps_; }
  /// Frames shown since play() started.
  int shownFrames() const { return shownFrames_; }
  /// Frames skipped since play() started, because showing the previous ones took too long.
  int droppedFrames() const { return droppedFrames_; }

  /// Play/pause (Space), previous/next frame (Left/Right), previous/next key (Down/Up, as
  /// Blender), start/end (Shift+Left/Right), in that order. Window shortcuts: add them to
  /// the main window (e.g. a Playback menu) to make them active.
  QList<QAction*> actions() const { return actions_; }
  QAction* playAction() const { return playAction_; }
  QAction* previousFrameAction() const { return previousFrameAction_; }
  QAction* nextFrameAction() const { return nextFrameAction_; }
  QAction* previousKeyAction() const { return previousKeyAction_; }
  QAction* nextKeyAction() const { return nextKeyAction_; }
  QAction* startAction() const { return startAction_; }
  QAction* endAction() const { return endAction_; }

 public slots:
  /// Shows `frame` (a non-finite frame is ignored); while playing, playback goes on from it.
  void setCurrentFrame(double frame);
  /// The clip changed (fps, range, keys): while playing, the clock restarts from the
  /// current frame so a new fps takes effect without a jump.
  void refresh();
  /// Starts playback from the current frame, or from the start frame when the current
  /// frame is outside the range or (without loop) at its end. Nothing without a clip.
  void play();
  /// Stops playback on the frame shown.
  void pause();
  /// play() or pause().
  void togglePlayback();
  /// The next whole frame.
  void stepForward();
  /// The previous whole frame.
  void stepBackward();
  /// The clip's start frame.
  void jumpToStart();
  /// The clip's end frame.
  void jumpToEnd();
  /// The nearest later key of the filtered handles (nothing if there is none).
  void jumpToNextKey();
  /// The nearest earlier key of the filtered handles (nothing if there is none).
  void jumpToPreviousKey();

 signals:
  /// The current frame changed (playback, a step, a jump, setCurrentFrame): evaluate and
  /// show the pose at `frame`. Connected slots run before the next frame is computed.
  void frameChanged(double frame);
  /// Playback started or stopped (also at the end of a clip that does not loop).
  void playingChanged(bool playing);
  /// A new measure of the achieved frame rate, about twice a second while playing.
  void achievedFpsMeasured(double fps);
  /// Showing a frame failed (a connected slot threw); playback stopped.
  void playbackFailed(const QString& message);

 private:
  void tick();
  void scheduleTick();
  void restartClock();
  void showFrame(double frame);
  QAction* addAction(const QString& text, const QKeySequence& shortcut, void (PlaybackController::*slot)());

  const Clip* clip_ = nullptr;
  std::vector<std::string> filter_;
  double currentFrame_ = 0.0;
  bool playing_ = false;

  QTimer timer_;
  QElapsedTimer clock_;      ///< since playback (re)started from baseFrame_
  double baseFrame_ = 0.0;   ///< the frame at clock_'s zero
  qint64 lastStep_ = 0;      ///< frames after baseFrame_ last shown
  int clockGeneration_ = 0;  ///< counts restartClock() calls
  QElapsedTimer measureClock_;
  int measureFrames_ = 0;
  double achievedFps_ = 0.0;
  int shownFrames_ = 0;
  int droppedFrames_ = 0;

  QList<QAction*> actions_;
  QAction* playAction_ = nullptr;
  QAction* previousFrameAction_ = nullptr;
  QAction* nextFrameAction_ = nullptr;
  QAction* previousKeyAction_ = nullptr;
  QAction* nextKeyAction_ = nullptr;
  QAction* startAction_ = nullptr;
  QAction* endAction_ = nullptr;
};

}  // namespace posemls::ui
