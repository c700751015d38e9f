#pragma once
// The timeline: a painted frame ruler with the current frame, and rows of key markers
// (diamonds) for the shown handles. Scrubs, selects, moves, deletes, copies and pastes
// keys and sets their interpolation. It shows a clip it does not own and asks a
// ClipEditor for every edit, so each edit is one undo step wherever the clip lives.
// Its geometry is a TimelineLayout; it is defined in timeline_widget.cpp (state, selection,
// edits, menu), timeline_widget_input.cpp (mouse and keys) and timeline_widget_paint.cpp.

#include <QPoint>
#include <QRect>
#include <QString>
#include <QStringList>
#include <QWidget>
#include <optional>
#include <string>
#include <vector>

#include "posemls/animation/animation.h"
#include "timeline/timeline_layout.h"

class QAction;
class QActionGroup;
class QMenu;

namespace posemls::ui {

class ClipEditor;

class TimelineWidget : public QWidget {
  Q_OBJECT

 public:
  explicit TimelineWidget(QWidget* parent = nullptr);
  ~TimelineWidget() override;

  /// Shows `clip` (not owned; nullptr: none) and clears the selection. Call refresh()
  /// whenever the clip it points to changes.
  void setClip(const Clip* clip);
  /// The clip shown (nullptr: none).
  const Clip* clip() const { return clip_; }
  /// The editor that receives the edits (not owned; nullptr: the timeline only selects).
  void setClipEditor(ClipEditor* editor);

  /// Shows one row per named handle (with or without a track); empty: one row per track
  /// of the clip. With more than one row, a "Summary" row on top holds every shown key.
  /// Selected keys of handles no longer shown are deselected.
  void setHandleFilter(const QStringList& handles);
  /// The handles set by setHandleFilter().
  QStringList handleFilter() const { return filter_; }

  /// The frame the ruler marks as current.
  double currentFrame() const { return currentFrame_; }

  /// The selected keys, in the order they were selected.
  const std::vector<KeyId>& selectedKeys() const { return selection_; }
  /// Selects `keys` (ids naming no key are dropped); emits selectionChanged().
  void setSelectedKeys(std::vector<KeyId> keys);

  /// Interpolation of the selected keys. Pushes one edit "Set interpolation"; does nothing
  /// without a selection, a clip or an editor.
  void setSelectedInterpolation(Interpolation interpolation);

  // ---- geometry (for hit testing, and for tests that click) ---------------------------
  /// The x (widget pixels) of `frame`.
  double xForFrame(double frame) const;
  /// The frame at x (widget pixels), not snapped.
  double frameAtX(double x) const;
  /// The ruler strip (click or drag there to scrub).
  QRect rulerRect() const;
  /// The number of marker rows (the summary row included).
  int rowCount() const { return layout_.rowCount(); }
  /// The label of row `row` (a handle name, or "Summary").
  QString rowLabel(int row) const;
  /// The centre of the marker at `frame` in the row of `handle` (the summary row for an
  /// empty name), or nullopt if that row or marker is not shown.
  std::optional<QPoint> markerPosition(const QString& handle, double frame) const;

  /// The right-click menu (interpolation, copy, paste, delete, select all). It pops up
  /// with QMenu::popup(), so it does not block.
  QMenu* contextMenu() const { return menu_; }
  /// The menu's interpolation actions: constant, linear, bezier.
  QAction* interpolationAction(Interpolation interpolation) const;

  QSize sizeHint() const override;
  QSize minimumSizeHint() const override;

 public slots:
  /// The clip changed (an edit, undo, redo): drops selected keys that no longer exist,
  /// ends a drag in progress, and repaints.
  void refresh();
  /// Marks `frame` as current (the playback controller's frameChanged()).
  void setCurrentFrame(double frame);
  /// Deletes the selected keys as one edit "Delete keys".
  void deleteSelectedKeys();
  /// Copies the selected keys to the timeline's key clipboard.
  void copySelectedKeys();
  /// Pastes the copied keys with the earliest on the current frame, as one edit "Paste
  /// keys", and selects them.
  void pasteKeys();
  /// Selects every shown key.
  void selectAllKeys();

 signals:
  /// The user clicked or dragged on the ruler: show `frame` (whole frames; fractional
  /// with Ctrl).
  void frameScrubbed(double frame);
  /// The selected keys changed.
  void selectionChanged();
  /// An edit failed in core (the clip is unchanged); `message` says why.
  void editFailed(const QString& message);

 protected:
  bool event(QEvent* event) override;
  void paintEvent(QPaintEvent* event) override;
  void resizeEvent(QResizeEvent* event) override;
  void mousePressEvent(QMouseEvent* event) override;
  void mouseMoveEvent(QMouseEvent* event) override;
  void mouseReleaseEvent(QMouseEvent* event) override;
  void keyPressEvent(QKeyEvent* event) override;
  void wheelEvent(QWheelEvent* event) override;
  void contextMenuEvent(QContextMenuEvent* event) override;

 private:
  enum class Mode { None, Scrub, PendingDrag, Drag, Box };

  const Clip* shownClip() const;
  void rebuildRows();
  void updateView();
  void pruneSelection();
  QRect keyAreaRect() const;
  std::optional<TimelineHit> markerAt(QPoint pos) const;
  bool isSelected(const KeyId& key) const;
  bool anySelected(const TimelineMarker& marker) const;
  void select(const std::vector<KeyId>& keys, bool add);
  void deselect(const std::vector<KeyId>& keys);
  void applyEdit(const Clip& after, const QString& undoText);
  void showContextMenu(QPoint pos);
  void updateActions();
  void reportError(const QString& what, const std::exception& e);

  // timeline_widget_input.cpp: the mouse gestures
  void scrubTo(QPoint pos, Qt::KeyboardModifiers modifiers);
  void updateDrag(QPoint pos, Qt::KeyboardModifiers modifiers);
  void finishDrag(QPoint pos, Qt::KeyboardModifiers modifiers);
  void cancelDrag();
  void updateBox(QPoint pos);

  // timeline_widget_paint.cpp
  void paintRuler(QPainter& painter) const;
  void paintRows(QPainter& painter) const;

  const Clip* clip_ = nullptr;
  ClipEditor* editor_ = nullptr;
  QStringList filter_;
  TimelineLayout layout_;  ///< the rows, the visible frames and the scroll
  std::vector<KeyId> selection_;
  KeyClipboard clipboard_;
  double currentFrame_ = 0.0;

  Mode mode_ = Mode::None;
  QPoint pressPos_;
  Qt::KeyboardModifiers pressModifiers_;
  double anchorFrame_ = 0.0;            ///< the frame of the marker a drag started on
  std::vector<KeyId> pressMarkerKeys_;  ///< its keys
  bool selectOnlyOnRelease_ = false;    ///< a click on a selected marker: select only it, unless it drags
  std::vector<KeyId> dragOrigin_;       ///< the selection when the drag started
  double dragOffset_ = 0.0;
  Clip preview_;                ///< the clip as the drag would leave it
  std::vector<KeyId> boxBase_;  ///< the selection a box selection adds to
  QRect box_;

  QMenu* menu_ = nullptr;
  QActionGroup* interpolationGroup_ = nullptr;
  QAction* constantAction_ = nullptr;
  QAction* linearAction_ = nullptr;
  QAction* bezierAction_ = nullptr;
  QAction* copyAction_ = nullptr;
  QAction* pasteAction_ = nullptr;
  QAction* deleteAction_ = nullptr;
  QAction* selectAllAction_ = nullptr;
};

}  // namespace posemls::ui
