#pragma once
// The timeline dock: transport buttons, the current frame, the clip's range, fps and
// loop, insert key and auto-key, above the TimelineWidget; with the PlaybackController
// that plays it. Clip edits (range, fps, loop, keys) go through the ClipEditor.

#include <QDockWidget>
#include <QList>
#include <QStringList>

#include "posemls/animation/animation.h"

class QAction;
class QComboBox;
class QDoubleSpinBox;
class QLabel;
class QToolButton;

namespace posemls::ui {

class ClipEditor;
class PlaybackController;
class TimelineWidget;

class TimelineDock : public QDockWidget {
  Q_OBJECT

 public:
  explicit TimelineDock(QWidget* parent = nullptr);

  /// The key timeline inside.
  TimelineWidget* timeline() const { return timeline_; }
  /// The transport (owned by the dock): connect its frameChanged() to evaluate the pose.
  PlaybackController* playback() const { return playback_; }

  /// Shows and plays `clip` (not owned; nullptr: none). Call refresh() when it changes.
  void setClip(const Clip* clip);
  /// The editor that receives every clip edit (not owned; nullptr: read only).
  void setClipEditor(ClipEditor* editor);
  /// The handles whose keys are shown and jumped between (the selected ones); empty: all.
  void setHandleFilter(const QStringList& handles);

  /// Insert key (I): triggers only; the window keys the pose (Document::insertKeys).
  QAction* insertKeyAction() const { return insertKeyAction_; }
  /// Auto key (checkable): the window ties it to Document::setAutoKey.
  QAction* autoKeyAction() const { return autoKeyAction_; }
  /// The playback actions then insert key and auto key, for the main window's menus
  /// (their shortcuts work once the window holds them).
  QList<QAction*> shortcutActions() const;

  /// The project's clips by name, `active` the one shown (the clip list: an imported
  /// file's animations, motion captures added).
  void setClipNames(const QStringList& names, int active);
  QComboBox* clipBox() const { return clipBox_; }

  /// The range controls, for tests.
  QDoubleSpinBox* startFrameBox() const { return startBox_; }
  QDoubleSpinBox* endFrameBox() const { return endBox_; }
  QDoubleSpinBox* fpsBox() const { return fpsBox_; }
  QDoubleSpinBox* currentFrameBox() const { return frameBox_; }
  QToolButton* loopButton() const { return loopButton_; }

 public slots:
  /// The clip changed: the timeline, the transport and the controls follow it.
  void refresh();

 signals:
  /// A timeline edit or a frame failed; `message` says why (the clip is unchanged).
  void editFailed(const QString& message);
  /// The user chose clip `index` in the clip list.
  void clipChosen(int index);

 private:
  void editClip(const QString& undoText, bool mergeable, const std::function<void(Clip&)>& change);

  const Clip* clip_ = nullptr;
  ClipEditor* editor_ = nullptr;
  TimelineWidget* timeline_ = nullptr;
  PlaybackController* playback_ = nullptr;
  QComboBox* clipBox_ = nullptr;
  QDoubleSpinBox* frameBox_ = nullptr;
  QDoubleSpinBox* startBox_ = nullptr;
  QDoubleSpinBox* endBox_ = nullptr;
  QDoubleSpinBox* fpsBox_ = nullptr;
  QToolButton* loopButton_ = nullptr;
  QLabel* fpsLabel_ = nullptr;
  QAction* insertKeyAction_ = nullptr;
  QAction* autoKeyAction_ = nullptr;
};

}  // namespace posemls::ui
