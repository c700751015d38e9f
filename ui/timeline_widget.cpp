#include "timeline_widget.h"

#include <QAction>
#include <QActionGroup>
#include <QApplication>
#include <QContextMenuEvent>
#include <QKeyEvent>
#include <QMenu>
#include <QMouseEvent>
#include <QPainter>
#include <QPainterPath>
#include <QWheelEvent>
#include <algorithm>
#include <cmath>
#include <exception>
#include <utility>

#include "clip_editor.h"

namespace posemls::ui {

namespace {

constexpr int kLabelWidth = 96;   // the handle names' column
constexpr int kRulerHeight = 24;  // the frame ruler strip on top
constexpr int kRowHeight = 20;    // one row of markers
constexpr int kAxisInset = 10;    // from the label column to the first frame's x
constexpr int kRightMargin = 14;  // from the last frame's x to the right edge
constexpr int kMarkerHalf = 5;    // half the diagonal of a diamond
constexpr int kHitRadius = 7;     // how near a click must be to a diamond's centre

const QColor kSelectedFill(255, 165, 30);
const QColor kMarkerFill(220, 220, 220);
const QColor kMarkerOutline(30, 30, 30);
const QColor kCurrentFrame(70, 130, 230);

/// The interpolation of the key `id` names, or nullopt.
std::optional<Interpolation> interpolationOf(const Clip& clip, const KeyId& id) {
  const auto it = clip.tracks.find(id.handle);
  if (it == clip.tracks.end()) return std::nullopt;
  std::optional<Interpolation> out;
  const auto find = [&](const auto& keys) {
    for (const auto& k : keys)
      if (std::abs(k.frame - id.frame) <= kFrameEpsilon) out = k.interpolation;
  };
  switch (id.channel) {
    case Channel::Translation:
      find(it->second.translation);
      break;
    case Channel::Rotation:
      find(it->second.rotation);
      break;
    case Channel::Scale:
      find(it->second.scale);
      break;
  }
  return out;
}

bool sameKey(const KeyId& a, const KeyId& b) {
  return a.channel == b.channel && a.handle == b.handle && std::abs(a.frame - b.frame) <= kFrameEpsilon;
}

/// "12" for a whole frame, "12.25" otherwise.
QString frameText(double frame) {
  const double whole = std::round(frame);
  if (std::abs(frame - whole) < 1e-6) return QString::number(static_cast<qint64>(whole));
  return QString::number(frame, 'f', 2);
}

/// The ids of the clipboard's keys once pasted with `offset`.
std::vector<KeyId> pastedIds(const KeyClipboard& clipboard, double offset) {
  std::vector<KeyId> out;
  for (const auto& [name, track] : clipboard.tracks) {
    for (const auto& k : track.translation) out.push_back({name, Channel::Translation, k.frame + offset});
    for (const auto& k : track.rotation) out.push_back({name, Channel::Rotation, k.frame + offset});
    for (const auto& k : track.scale) out.push_back({name, Channel::Scale, k.frame + offset});
  }
  return out;
}

}  // namespace

TimelineWidget::TimelineWidget(QWidget* parent) : QWidget(parent) {
  setFocusPolicy(Qt::StrongFocus);
  setMouseTracking(false);
  setAttribute(Qt::WA_OpaquePaintEvent);

  menu_ = new QMenu(this);
  menu_->setObjectName("timelineContextMenu");
  menu_->addSection(tr("Interpolation"));
  interpolationGroup_ = new QActionGroup(this);
  interpolationGroup_->setExclusionPolicy(QActionGroup::ExclusionPolicy::ExclusiveOptional);
  const auto addInterpolation = [this](const QString& text, Interpolation interpolation) {
    QAction* action = menu_->addAction(text);
    action->setCheckable(true);
    interpolationGroup_->addAction(action);
    connect(action, &QAction::triggered, this, [this, interpolation] { setSelectedInterpolation(interpolation); });
    return action;
  };
  constantAction_ = addInterpolation(tr("Constant"), Interpolation::Constant);
  linearAction_ = addInterpolation(tr("Linear"), Interpolation::Linear);
  bezierAction_ = addInterpolation(tr("Bezier"), Interpolation::Bezier);
  menu_->addSeparator();
  // The shortcuts are shown in the menu; keyPressEvent handles them while the timeline
  // has focus (WidgetShortcut on the menu keeps them from clashing with the window's).
  const auto addCommand = [this](const QString& text, QKeySequence shortcut, void (TimelineWidget::*slot)()) {
    QAction* action = menu_->addAction(text);
    action->setShortcut(shortcut);
    action->setShortcutContext(Qt::WidgetShortcut);
    connect(action, &QAction::triggered, this, slot);
    return action;
  };
  copyAction_ = addCommand(tr("Copy keys"), QKeySequence::Copy, &TimelineWidget::copySelectedKeys);
  pasteAction_ = addCommand(tr("Paste keys"), QKeySequence::Paste, &TimelineWidget::pasteKeys);
  deleteAction_ = addCommand(tr("Delete keys"), QKeySequence::Delete, &TimelineWidget::deleteSelectedKeys);
  menu_->addSeparator();
  selectAllAction_ = addCommand(tr("Select all keys"), QKeySequence::SelectAll, &TimelineWidget::selectAllKeys);
  updateActions();
}

TimelineWidget::~TimelineWidget() = default;

// ---- state ------------------------------------------------------------------------------

void TimelineWidget::setClip(const Clip* clip) {
  if (mode_ == Mode::Drag) cancelDrag();
  mode_ = Mode::None;
  clip_ = clip;
  const bool hadSelection = !selection_.empty();
  selection_.clear();
  refresh();
  if (hadSelection) emit selectionChanged();
}

void TimelineWidget::setClipEditor(ClipEditor* editor) {
  if (mode_ == Mode::Drag) cancelDrag();
  editor_ = editor;
  updateActions();
}

void TimelineWidget::setHandleFilter(const QStringList& handles) {
  filter_ = handles;
  refresh();
}

void TimelineWidget::setSelectedKeys(std::vector<KeyId> keys) {
  selection_ = std::move(keys);
  pruneSelection();
  updateActions();
  update();
  emit selectionChanged();
}

void TimelineWidget::refresh() {
  if (mode_ == Mode::Drag) cancelDrag();
  rebuildRows();
  const std::size_t before = selection_.size();
  pruneSelection();
  updateView();
  updateActions();
  update();
  if (selection_.size() != before) emit selectionChanged();
}

void TimelineWidget::setCurrentFrame(double frame) {
  if (!std::isfinite(frame) || frame == currentFrame_) return;
  currentFrame_ = frame;
  update();
}

const Clip* TimelineWidget::shownClip() const { return mode_ == Mode::Drag ? &preview_ : clip_; }

void TimelineWidget::rebuildRows() {
  rows_.clear();
  std::vector<std::string> names;
  if (!filter_.isEmpty()) {
    for (const QString& name : filter_) names.push_back(name.toStdString());
  } else if (clip_) {
    for (const auto& [name, track] : clip_->tracks) names.push_back(name);
  }
  if (names.size() > 1) rows_.push_back({tr("Summary"), names, true});
  for (const std::string& name : names) rows_.push_back({QString::fromStdString(name), {name}, false});
  const int contentHeight = rowCount() * kRowHeight;
  scrollY_ = std::clamp(scrollY_, 0, std::max(0, contentHeight - (height() - kRulerHeight)));
}

void TimelineWidget::updateView() {
  if (mode_ == Mode::Drag) return;  // a drag keeps the mapping it started with
  double first = clip_ ? clip_->startFrame : 0.0;
  double last = clip_ ? clip_->endFrame : 60.0;
  if (clip_)
    for (const KeyId& key : allKeys(*clip_)) {
      first = std::min(first, key.frame);
      last = std::max(last, key.frame);
    }
  const double span = std::max(last - first, 1.0);
  const double pad = std::max(1.0, 0.03 * span);
  viewFirst_ = first - pad;
  viewLast_ = last + pad;
}

void TimelineWidget::pruneSelection() {
  if (!clip_) {
    selection_.clear();
    return;
  }
  const auto shown = [this](const std::string& handle) {
    return std::any_of(rows_.begin(), rows_.end(), [&](const Row& row) {
      return !row.summary && row.handles.front() == handle;
    });
  };
  std::erase_if(selection_, [&](const KeyId& key) { return !hasKey(*clip_, key) || !shown(key.handle); });
}

std::vector<TimelineWidget::Marker> TimelineWidget::markersOf(const Clip& clip, const Row& row) const {
  std::vector<KeyId> keys;
  for (const std::string& name : row.handles) {
    const auto it = clip.tracks.find(name);
    if (it == clip.tracks.end()) continue;
    for (const auto& k : it->second.translation) keys.push_back({name, Channel::Translation, k.frame});
    for (const auto& k : it->second.rotation) keys.push_back({name, Channel::Rotation, k.frame});
    for (const auto& k : it->second.scale) keys.push_back({name, Channel::Scale, k.frame});
  }
  std::stable_sort(keys.begin(), keys.end(), [](const KeyId& a, const KeyId& b) { return a.frame < b.frame; });
  std::vector<Marker> markers;
  for (const KeyId& key : keys) {
    if (markers.empty() || key.frame - markers.back().frame > kFrameEpsilon) markers.push_back({key.frame, {}});
    markers.back().keys.push_back(key);
  }
  return markers;
}

// ---- geometry ---------------------------------------------------------------------------

double TimelineWidget::xForFrame(double frame) const {
  const double left = kLabelWidth + kAxisInset;
  const double right = std::max(left + 1.0, double(width() - kRightMargin));
  return left + (frame - viewFirst_) / (viewLast_ - viewFirst_) * (right - left);
}

double TimelineWidget::frameAtX(double x) const {
  const double left = kLabelWidth + kAxisInset;
  const double right = std::max(left + 1.0, double(width() - kRightMargin));
  return viewFirst_ + (x - left) / (right - left) * (viewLast_ - viewFirst_);
}

QRect TimelineWidget::rulerRect() const { return QRect(kLabelWidth, 0, width() - kLabelWidth, kRulerHeight); }

QRect TimelineWidget::keyAreaRect() const {
  return QRect(kLabelWidth, kRulerHeight, width() - kLabelWidth, height() - kRulerHeight);
}

QString TimelineWidget::rowLabel(int row) const {
  return row >= 0 && row < rowCount() ? rows_[static_cast<std::size_t>(row)].label : QString();
}

int TimelineWidget::rowTop(int row) const { return kRulerHeight + row * kRowHeight - scrollY_; }

int TimelineWidget::rowAt(int y) const {
  if (y < kRulerHeight) return -1;
  const int row = (y - kRulerHeight + scrollY_) / kRowHeight;
  return row < rowCount() ? row : -1;
}

std::optional<QPoint> TimelineWidget::markerPosition(const QString& handle, double frame) const {
  const Clip* clip = shownClip();
  if (!clip) return std::nullopt;
  const std::string name = handle.toStdString();
  for (int r = 0; r < rowCount(); ++r) {
    const Row& row = rows_[static_cast<std::size_t>(r)];
    if (handle.isEmpty() ? !row.summary : (row.summary || row.handles.front() != name)) continue;
    const int y = rowTop(r) + kRowHeight / 2;
    if (y < kRulerHeight || y >= height()) return std::nullopt;
    for (const Marker& m : markersOf(*clip, row))
      if (std::abs(m.frame - frame) <= 1e-4) return QPoint(qRound(xForFrame(m.frame)), y);
    return std::nullopt;
  }
  return std::nullopt;
}

std::optional<TimelineWidget::Hit> TimelineWidget::markerAt(QPoint pos) const {
  const Clip* clip = shownClip();
  const int row = rowAt(pos.y());
  if (!clip || row < 0 || pos.x() < kLabelWidth) return std::nullopt;
  std::optional<Hit> best;
  double bestDistance = kHitRadius + 0.5;
  for (Marker& m : markersOf(*clip, rows_[static_cast<std::size_t>(row)])) {
    const double distance = std::abs(xForFrame(m.frame) - pos.x());
    if (distance < bestDistance) {
      bestDistance = distance;
      best = Hit{row, std::move(m)};
    }
  }
  return best;
}

QSize TimelineWidget::sizeHint() const { return QSize(640, kRulerHeight + 5 * kRowHeight); }

QSize TimelineWidget::minimumSizeHint() const { return QSize(kLabelWidth + 120, kRulerHeight + kRowHeight); }

// ---- selection --------------------------------------------------------------------------

bool TimelineWidget::isSelected(const KeyId& key) const {
  return std::any_of(selection_.begin(), selection_.end(), [&](const KeyId& s) { return sameKey(s, key); });
}

bool TimelineWidget::anySelected(const Marker& marker) const {
  return std::any_of(marker.keys.begin(), marker.keys.end(), [this](const KeyId& k) { return isSelected(k); });
}

void TimelineWidget::select(const std::vector<KeyId>& keys, bool add) {
  if (!add) selection_.clear();
  for (const KeyId& key : keys)
    if (!isSelected(key)) selection_.push_back(key);
  updateActions();
  update();
  emit selectionChanged();
}

void TimelineWidget::deselect(const std::vector<KeyId>& keys) {
  std::erase_if(selection_, [&](const KeyId& s) {
    return std::any_of(keys.begin(), keys.end(), [&](const KeyId& k) { return sameKey(s, k); });
  });
  updateActions();
  update();
  emit selectionChanged();
}

void TimelineWidget::selectAllKeys() {
  const Clip* clip = shownClip();
  if (!clip || mode_ == Mode::Drag) return;
  std::vector<KeyId> keys;
  for (const Row& row : rows_)
    if (!row.summary)
      for (const Marker& m : markersOf(*clip, row)) keys.insert(keys.end(), m.keys.begin(), m.keys.end());
  select(keys, false);
}

// ---- edits ------------------------------------------------------------------------------

void TimelineWidget::reportError(const QString& what, const std::exception& e) {
  emit editFailed(what + ": " + QString::fromUtf8(e.what()));
}

void TimelineWidget::applyEdit(const Clip& after, const QString& undoText) {
  if (!editor_) return;
  try {
    editor_->applyClipEdit(after, undoText, false);
  } catch (const std::exception& e) {
    reportError(undoText, e);
  }
  refresh();
}

void TimelineWidget::deleteSelectedKeys() {
  if (!clip_ || !editor_ || selection_.empty() || mode_ == Mode::Drag) return;
  try {
    Clip after = *clip_;
    if (deleteKeys(after, selection_) == 0) return;
    selection_.clear();
    applyEdit(after, tr("Delete keys"));
    emit selectionChanged();
  } catch (const std::exception& e) {
    reportError(tr("Delete keys"), e);
  }
}

void TimelineWidget::copySelectedKeys() {
  if (!clip_ || selection_.empty()) return;
  try {
    clipboard_ = copyKeys(*clip_, selection_);
    updateActions();
  } catch (const std::exception& e) {
    reportError(tr("Copy keys"), e);
  }
}

void TimelineWidget::pasteKeys() {
  if (!clip_ || !editor_ || clipboard_.empty() || mode_ == Mode::Drag) return;
  try {
    const double offset = currentFrame_ - clipboard_.firstFrame();
    Clip after = *clip_;
    posemls::pasteKeys(after, clipboard_, offset);
    selection_ = pastedIds(clipboard_, offset);
    applyEdit(after, tr("Paste keys"));
    emit selectionChanged();
  } catch (const std::exception& e) {
    reportError(tr("Paste keys"), e);
  }
}

void TimelineWidget::setSelectedInterpolation(Interpolation interpolation) {
  if (!clip_ || !editor_ || selection_.empty() || mode_ == Mode::Drag) return;
  try {
    Clip after = *clip_;
    if (setInterpolation(after, selection_, interpolation) == 0) return;
    applyEdit(after, tr("Set interpolation"));
  } catch (const std::exception& e) {
    reportError(tr("Set interpolation"), e);
  }
}

QAction* TimelineWidget::interpolationAction(Interpolation interpolation) const {
  switch (interpolation) {
    case Interpolation::Constant:
      return constantAction_;
    case Interpolation::Linear:
      return linearAction_;
    case Interpolation::Bezier:
      break;
  }
  return bezierAction_;
}

void TimelineWidget::updateActions() {
  const bool selected = clip_ && !selection_.empty();
  const bool editable = selected && editor_;
  std::optional<Interpolation> common;
  bool uniform = selected;
  if (selected)
    for (const KeyId& key : selection_) {
      const auto interpolation = interpolationOf(*clip_, key);
      if (!interpolation || (common && *common != *interpolation)) {
        uniform = false;
        break;
      }
      common = interpolation;
    }
  for (Interpolation i : {Interpolation::Constant, Interpolation::Linear, Interpolation::Bezier}) {
    QAction* action = interpolationAction(i);
    action->setEnabled(editable);
    action->setChecked(uniform && common == i);
  }
  copyAction_->setEnabled(selected);
  pasteAction_->setEnabled(clip_ && editor_ && !clipboard_.empty());
  deleteAction_->setEnabled(editable);
  selectAllAction_->setEnabled(clip_ != nullptr);
}

void TimelineWidget::showContextMenu(QPoint pos) {
  if (const auto hit = markerAt(pos); hit && !anySelected(hit->marker)) select(hit->marker.keys, false);
  updateActions();
  menu_->popup(mapToGlobal(pos));
}

// ---- mouse and keys ---------------------------------------------------------------------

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
    return;  // another button during a left-button gesture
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
    if (shift || !wasSelected)
      select(hit->marker.keys, shift);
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
    case Mode::Scrub:
      scrubTo(pos, event->modifiers());
      break;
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
    case Mode::Drag:
      updateDrag(pos, event->modifiers());
      break;
    case Mode::Box:
      updateBox(pos);
      break;
    case Mode::None:
      break;
  }
}

void TimelineWidget::mouseReleaseEvent(QMouseEvent* event) {
  if (event->button() != Qt::LeftButton) return;
  const QPoint pos = event->position().toPoint();
  switch (mode_) {
    case Mode::Scrub:
      mode_ = Mode::None;
      break;
    case Mode::PendingDrag:
      mode_ = Mode::None;
      if (selectOnlyOnRelease_) select(pressMarkerKeys_, false);
      selectOnlyOnRelease_ = false;
      break;
    case Mode::Drag:
      finishDrag(pos, event->modifiers());
      break;
    case Mode::Box:
      updateBox(pos);
      mode_ = Mode::None;
      box_ = QRect();
      updateActions();
      update();
      emit selectionChanged();
      break;
    case Mode::None:
      break;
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
  std::vector<KeyId> selection = boxBase_;
  if (const Clip* clip = shownClip())
    for (int r = 0; r < rowCount(); ++r) {
      const int y = rowTop(r) + kRowHeight / 2;
      for (const Marker& m : markersOf(*clip, rows_[static_cast<std::size_t>(r)])) {
        if (!box_.contains(QPoint(qRound(xForFrame(m.frame)), y))) continue;
        for (const KeyId& key : m.keys)
          if (std::none_of(selection.begin(), selection.end(), [&](const KeyId& s) { return sameKey(s, key); }))
            selection.push_back(key);
      }
    }
  selection_ = std::move(selection);
  update();
}

namespace {

/// The keys the timeline takes from the window while it has focus.
bool isTimelineKey(const QKeyEvent* event, bool dragging) {
  return event->matches(QKeySequence::Delete) || event->key() == Qt::Key_Backspace ||
         event->matches(QKeySequence::Copy) || event->matches(QKeySequence::Paste) ||
         event->matches(QKeySequence::SelectAll) || (dragging && event->key() == Qt::Key_Escape);
}

}  // namespace

bool TimelineWidget::event(QEvent* event) {
  if (event->type() == QEvent::ShortcutOverride &&
      isTimelineKey(static_cast<QKeyEvent*>(event), mode_ == Mode::Drag)) {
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
  const int contentHeight = rowCount() * kRowHeight;
  const int maxScroll = std::max(0, contentHeight - (height() - kRulerHeight));
  scrollY_ = std::clamp(scrollY_ - event->angleDelta().y() * kRowHeight / 120, 0, maxScroll);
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

// ---- painting ---------------------------------------------------------------------------

void TimelineWidget::paintEvent(QPaintEvent*) {
  QPainter painter(this);
  painter.fillRect(rect(), palette().color(QPalette::Base));
  paintRows(painter);
  paintRuler(painter);
  // The current frame, across the ruler and the rows.
  const double x = xForFrame(currentFrame_);
  if (x >= kLabelWidth && x <= width()) {
    painter.setPen(QPen(kCurrentFrame, 1.5));
    painter.drawLine(QPointF(x, kRulerHeight - 4), QPointF(x, height()));
    const QString text = frameText(currentFrame_);
    const int w = painter.fontMetrics().horizontalAdvance(text) + 8;
    const QRectF label(x - w / 2.0, 2, w, kRulerHeight - 6);
    painter.setPen(Qt::NoPen);
    painter.setBrush(kCurrentFrame);
    painter.drawRoundedRect(label, 3, 3);
    painter.setPen(Qt::white);
    painter.drawText(label, Qt::AlignCenter, text);
  }
  if (mode_ == Mode::Box && !box_.isNull()) {
    painter.setPen(QPen(palette().color(QPalette::Highlight), 1, Qt::DashLine));
    QColor fill = palette().color(QPalette::Highlight);
    fill.setAlpha(40);
    painter.setBrush(fill);
    painter.drawRect(box_);
  }
}

void TimelineWidget::paintRuler(QPainter& painter) const {
  const QRect ruler = rulerRect();
  painter.fillRect(QRect(0, 0, width(), kRulerHeight), palette().color(QPalette::Button));
  if (clip_) {
    // The playback range, as a band along the ruler's bottom.
    const double x0 = xForFrame(clip_->startFrame);
    const double x1 = xForFrame(clip_->endFrame);
    painter.fillRect(QRectF(x0, kRulerHeight - 4, std::max(1.0, x1 - x0), 4), palette().color(QPalette::Mid));
  }
  const double pixelsPerFrame = (xForFrame(viewLast_) - xForFrame(viewFirst_)) / (viewLast_ - viewFirst_);
  double step = 1.0;
  for (double base = 1.0; step * pixelsPerFrame < 50.0; base *= 10.0)
    for (double m : {1.0, 2.0, 5.0}) {
      step = base * m;
      if (step * pixelsPerFrame >= 50.0) break;
    }
  const double minor = step >= 5.0 && std::fmod(step, 5.0) == 0.0 ? step / 5.0 : step / 2.0;
  painter.setPen(palette().color(QPalette::ButtonText));
  painter.save();
  painter.setClipRect(ruler);
  if (minor >= 1.0 && minor * pixelsPerFrame >= 5.0)
    for (double f = std::ceil(viewFirst_ / minor) * minor; f <= viewLast_; f += minor)
      painter.drawLine(QPointF(xForFrame(f), kRulerHeight - 4), QPointF(xForFrame(f), kRulerHeight));
  for (double f = std::ceil(viewFirst_ / step) * step; f <= viewLast_; f += step) {
    const double x = xForFrame(f);
    painter.drawLine(QPointF(x, kRulerHeight - 9), QPointF(x, kRulerHeight));
    painter.drawText(QPointF(x + 3, kRulerHeight - 10), frameText(f));
  }
  painter.restore();
}

void TimelineWidget::paintRows(QPainter& painter) const {
  const QRect keys = keyAreaRect();
  painter.fillRect(QRect(0, kRulerHeight, kLabelWidth, height() - kRulerHeight), palette().color(QPalette::Window));
  const Clip* clip = shownClip();
  if (!clip) {
    painter.setPen(palette().color(QPalette::PlaceholderText));
    painter.drawText(keys, Qt::AlignCenter, tr("No animation clip"));
    return;
  }
  // Outside the playback range is shaded.
  const QColor outside = palette().color(QPalette::Base).darker(112);
  const double x0 = std::max<double>(keys.left(), xForFrame(clip_->startFrame));
  const double x1 = std::min<double>(keys.right() + 1, xForFrame(clip_->endFrame));
  painter.fillRect(QRectF(keys.left(), keys.top(), x0 - keys.left(), keys.height()), outside);
  painter.fillRect(QRectF(x1, keys.top(), keys.right() + 1 - x1, keys.height()), outside);

  painter.save();
  painter.setClipRect(QRect(0, kRulerHeight, width(), height() - kRulerHeight));
  painter.setRenderHint(QPainter::Antialiasing);
  for (int r = 0; r < rowCount(); ++r) {
    const Row& row = rows_[static_cast<std::size_t>(r)];
    const int top = rowTop(r);
    if (top + kRowHeight < kRulerHeight || top > height()) continue;
    if (r % 2 == 1) {
      QColor band = palette().color(QPalette::AlternateBase);
      band.setAlpha(90);
      painter.fillRect(QRect(0, top, width(), kRowHeight), band);
    }
    QFont font = painter.font();
    font.setBold(row.summary);
    painter.setFont(font);
    painter.setPen(palette().color(QPalette::WindowText));
    const QRect labelRect(6, top, kLabelWidth - 10, kRowHeight);
    painter.drawText(labelRect, Qt::AlignVCenter | Qt::AlignLeft,
                     painter.fontMetrics().elidedText(row.label, Qt::ElideMiddle, labelRect.width()));
    const double y = top + kRowHeight / 2.0;
    const double half = row.summary ? kMarkerHalf + 1.0 : kMarkerHalf;
    for (const Marker& m : markersOf(*clip, row)) {
      const double x = xForFrame(m.frame);
      if (x < keys.left() - half || x > width() + half) continue;
      QPainterPath diamond;
      diamond.moveTo(x, y - half);
      diamond.lineTo(x + half, y);
      diamond.lineTo(x, y + half);
      diamond.lineTo(x - half, y);
      diamond.closeSubpath();
      painter.setPen(QPen(kMarkerOutline, 1));
      painter.setBrush(anySelected(m) ? kSelectedFill : kMarkerFill);
      painter.drawPath(diamond);
    }
  }
  painter.restore();
}

}  // namespace posemls::ui
