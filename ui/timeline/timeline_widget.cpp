// TimelineWidget's state, geometry queries, selection, key edits and context menu; the
// mouse and keys are in timeline_widget_input.cpp, the painting in timeline_widget_paint.cpp.
#include "timeline/timeline_widget.h"

#include <QAction>
#include <QActionGroup>
#include <QMenu>
#include <algorithm>
#include <cmath>
#include <exception>
#include <utility>

#include "timeline/clip_editor.h"

namespace posemls::ui {

namespace {

/// The interpolation of the key `id` names, or nullopt.
std::optional<Interpolation> interpolationOf(const Clip& clip, const KeyId& id) {
  const auto it = clip.tracks.find(id.handle);
  if (it == clip.tracks.end()) return std::nullopt;
  std::optional<Interpolation> out;
  const auto find = [&](const auto& keys) {
    if (const std::ptrdiff_t at = findKey(keys, id.frame); at >= 0) out = keys[std::size_t(at)].interpolation;
  };
  switch (id.channel) {
    case Channel::Translation: find(it->second.translation); break;
    case Channel::Rotation: find(it->second.rotation); break;
    case Channel::Scale: find(it->second.scale); break;
  }
  return out;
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

void TimelineWidget::rebuildRows() { layout_.rebuildRows(filter_, clip_, tr("Summary"), height()); }

void TimelineWidget::updateView() {
  if (mode_ == Mode::Drag) return;  // a drag keeps the mapping it started with
  layout_.fitView(clip_);
}

void TimelineWidget::pruneSelection() {
  if (!clip_) {
    selection_.clear();
    return;
  }
  std::erase_if(selection_, [&](const KeyId& key) { return !hasKey(*clip_, key) || !layout_.showsHandle(key.handle); });
}

// ---- geometry ---------------------------------------------------------------------------

double TimelineWidget::xForFrame(double frame) const { return layout_.xForFrame(frame, width()); }

double TimelineWidget::frameAtX(double x) const { return layout_.frameAtX(x, width()); }

QRect TimelineWidget::rulerRect() const { return TimelineLayout::rulerRect(size()); }

QRect TimelineWidget::keyAreaRect() const { return TimelineLayout::keyAreaRect(size()); }

QString TimelineWidget::rowLabel(int row) const {
  return row >= 0 && row < rowCount() ? layout_.rows()[static_cast<std::size_t>(row)].label : QString();
}

std::optional<QPoint> TimelineWidget::markerPosition(const QString& handle, double frame) const {
  const Clip* clip = shownClip();
  if (!clip) return std::nullopt;
  return layout_.markerPosition(*clip, handle.toStdString(), frame, size());
}

std::optional<TimelineHit> TimelineWidget::markerAt(QPoint pos) const {
  const Clip* clip = shownClip();
  if (!clip) return std::nullopt;
  return layout_.markerAt(*clip, pos, width());
}

QSize TimelineWidget::sizeHint() const { return QSize(640, TimelineLayout::kRulerHeight + 5 * TimelineLayout::kRowHeight); }

QSize TimelineWidget::minimumSizeHint() const {
  return QSize(TimelineLayout::kLabelWidth + 120, TimelineLayout::kRulerHeight + TimelineLayout::kRowHeight);
}

// ---- selection --------------------------------------------------------------------------

bool TimelineWidget::isSelected(const KeyId& key) const {
  return std::any_of(selection_.begin(), selection_.end(), [&](const KeyId& s) { return sameKey(s, key); });
}

bool TimelineWidget::anySelected(const TimelineMarker& marker) const {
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
  select(layout_.shownKeys(*clip), false);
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
    case Interpolation::Constant: return constantAction_;
    case Interpolation::Linear: return linearAction_;
    case Interpolation::Bezier: break;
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

}  // namespace posemls::ui
