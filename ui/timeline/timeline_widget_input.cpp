// TimelineWidget's mouse and keys: scrubbing the ruler, click and box selection, the key
// drag (press, threshold, snapped live preview, release or Escape), shortcuts and scrolling.
#include "timeline/timeline_widget.h"

#include <QApplication>
#include <QContextMenuEvent>
#include <QKeyEvent>
#include <QMouseEvent>
#include <QWheelEvent>
#include <algorithm>
#include <cmath>
#include <exception>
#include <utility>

#include "timeline/clip_editor.h"

namespace posemls::ui {

namespace {

/// The keys the timeline takes from the window while it has focus.
bool isTimelineKey(const QKeyEvent* event, bool dragging) {
  return event->matches(QKeySequence::Delete) || event->key() == Qt::Key_Backspace || event->matches(QKeySequence::Copy) ||
         event->matches(QKeySequence::Paste) || event->matches(QKeySequence::SelectAll) ||
         (dragging && event->key() == Qt::Key_Escape);
}

}  // namespace

// ---- mouse ------------------------------------------------------------------------------

void TimelineWidget::scrubTo(QPoint pos, Qt::KeyboardModifiers modifiers) {
  double frame = frameAtX(pos.x());
  if (!(modifiers & Qt::ControlModifier)) frame = std::round(frame);
  if (!std::isfinite(frame)) return;
  currentFrame_ = frame;
  update();
  emit frameScrubbed(frame);
}

void TimelineWidget::mousePressEvent(QMouseEvent* event) {
  if (mode_ != Mode::None && (event->buttons() & Qt::LeftButton) && event->button() != Qt::LeftButton)
    return;                               // another button during a left-button gesture
  if (mode_ == Mode::Drag) cancelDrag();  // its release was lost (a popup took it)
  mode_ = Mode::None;
  const QPoint pos = event->position().toPoint();
  if (event->button() == Qt::RightButton) {
    showContextMenu(pos);
    return;
  }
  if (event->button() != Qt::LeftButton) return;
  pressPos_ = pos;
  pressModifiers_ = event->modifiers();
  selectOnlyOnRelease_ = false;
  if (rulerRect().contains(pos)) {
    mode_ = Mode::Scrub;
    scrubTo(pos, event->modifiers());
    return;
  }
  if (!keyAreaRect().contains(pos)) return;
  const bool shift = event->modifiers() & Qt::ShiftModifier;
  if (const auto hit = markerAt(pos)) {
    const bool wasSelected = anySelected(hit->marker);
    if (shift && wasSelected) {
      deselect(hit->marker.keys);
      return;
    }
    if (shift || !wasSelected) select(hit->marker.keys, shift);
    else
      selectOnlyOnRelease_ = true;  // unless this click starts a drag of the whole selection
    mode_ = Mode::PendingDrag;
    anchorFrame_ = hit->marker.frame;
    pressMarkerKeys_ = hit->marker.keys;
    return;
  }
  mode_ = Mode::Box;
  box_ = QRect(pos, pos);
  boxBase_ = shift ? selection_ : std::vector<KeyId>{};
  if (!shift && !selection_.empty()) select({}, false);
}

void TimelineWidget::mouseMoveEvent(QMouseEvent* event) {
  const QPoint pos = event->position().toPoint();
  switch (mode_) {
    case Mode::Scrub: scrubTo(pos, event->modifiers()); break;
    case Mode::PendingDrag:
      if ((pos - pressPos_).manhattanLength() >= QApplication::startDragDistance() && clip_ && editor_) {
        mode_ = Mode::Drag;
        selectOnlyOnRelease_ = false;
        dragOrigin_ = selection_;
        dragOffset_ = 0.0;
        preview_ = *clip_;
        updateDrag(pos, event->modifiers() | pressModifiers_);
      }
      break;
    case Mode::Drag: updateDrag(pos, event->modifiers()); break;
    case Mode::Box: updateBox(pos); break;
    case Mode::None: break;
  }
}

void TimelineWidget::mouseReleaseEvent(QMouseEvent* event) {
  if (event->button() != Qt::LeftButton) return;
  const QPoint pos = event->position().toPoint();
  switch (mode_) {
    case Mode::Scrub: mode_ = Mode::None; break;
    case Mode::PendingDrag:
      mode_ = Mode::None;
      if (selectOnlyOnRelease_) select(pressMarkerKeys_, false);
      selectOnlyOnRelease_ = false;
      break;
    case Mode::Drag: finishDrag(pos, event->modifiers()); break;
    case Mode::Box:
      updateBox(pos);
      mode_ = Mode::None;
      box_ = QRect();
      updateActions();
      update();
      emit selectionChanged();
      break;
    case Mode::None: break;
  }
}

void TimelineWidget::updateDrag(QPoint pos, Qt::KeyboardModifiers modifiers) {
  if (mode_ != Mode::Drag || !clip_) return;
  double offset = frameAtX(pos.x()) - frameAtX(pressPos_.x());
  // Snapping puts the grabbed marker on a whole frame; Ctrl moves by the exact amount.
  if (!(modifiers & Qt::ControlModifier)) offset = std::round(anchorFrame_ + offset) - anchorFrame_;
  if (offset == dragOffset_) return;
  try {
    Clip preview = *clip_;
    std::vector<KeyId> moved = moveKeys(preview, dragOrigin_, offset);
    preview_ = std::move(preview);
    selection_ = std::move(moved);
    dragOffset_ = offset;
    if (editor_) editor_->previewClipEdit(preview_);
  } catch (const std::exception& e) {
    reportError(tr("Move keys"), e);
    cancelDrag();
    return;
  }
  update();
}

void TimelineWidget::finishDrag(QPoint pos, Qt::KeyboardModifiers modifiers) {
  updateDrag(pos, modifiers);
  if (mode_ != Mode::Drag) return;  // the update failed and cancelled
  if (dragOffset_ == 0.0) {
    cancelDrag();
    return;
  }
  mode_ = Mode::None;  // before the edit: applying it refreshes the timeline
  const Clip after = preview_;
  applyEdit(after, tr("Move keys"));
  emit selectionChanged();
}

void TimelineWidget::cancelDrag() {
  if (mode_ != Mode::Drag) return;
  mode_ = Mode::None;
  selection_ = dragOrigin_;
  dragOffset_ = 0.0;
  if (editor_) {
    try {
      editor_->cancelClipEdit();
    } catch (const std::exception& e) {
      reportError(tr("Move keys"), e);
    }
  }
  updateActions();
  update();
  emit selectionChanged();
}

void TimelineWidget::updateBox(QPoint pos) {
  box_ = QRect(pressPos_, pos).normalized();
  selection_ = boxBase_;
  if (const Clip* clip = shownClip())
    for (const KeyId& key : layout_.keysInBox(*clip, box_, width()))
      if (!isSelected(key)) selection_.push_back(key);
  update();
}

// ---- keys, wheel, menu key, resize ------------------------------------------------------

bool TimelineWidget::event(QEvent* event) {
  if (event->type() == QEvent::ShortcutOverride && isTimelineKey(static_cast<QKeyEvent*>(event), mode_ == Mode::Drag)) {
    event->accept();
    return true;
  }
  return QWidget::event(event);
}

void TimelineWidget::keyPressEvent(QKeyEvent* event) {
  if (mode_ == Mode::Drag && event->key() == Qt::Key_Escape) {
    cancelDrag();
  } else if (event->matches(QKeySequence::Delete) || event->key() == Qt::Key_Backspace) {
    deleteSelectedKeys();
  } else if (event->matches(QKeySequence::Copy)) {
    copySelectedKeys();
  } else if (event->matches(QKeySequence::Paste)) {
    pasteKeys();
  } else if (event->matches(QKeySequence::SelectAll)) {
    selectAllKeys();
  } else {
    QWidget::keyPressEvent(event);
    return;
  }
  event->accept();
}

void TimelineWidget::wheelEvent(QWheelEvent* event) {
  layout_.scrollBy(-(event->angleDelta().y() * TimelineLayout::kRowHeight / 120), height());
  update();
  event->accept();
}

void TimelineWidget::contextMenuEvent(QContextMenuEvent* event) {
  // A right-button press already opened the menu; only the keyboard's menu key comes here.
  if (event->reason() != QContextMenuEvent::Mouse) showContextMenu(event->pos());
  event->accept();
}

void TimelineWidget::resizeEvent(QResizeEvent* event) {
  QWidget::resizeEvent(event);
  rebuildRows();  // clamps the scroll
}

}  // namespace posemls::ui
