// The graph editor widget's state and input; drawing is in graph_editor_widget_paint.cpp.

#include "timeline/graph_editor_widget.h"

#include <QKeyEvent>
#include <QMouseEvent>
#include <QWheelEvent>
#include <algorithm>
#include <cmath>
#include <exception>

#include "timeline/clip_editor.h"

namespace posemls::ui {

namespace {

constexpr double kPickRadius = 7.0;

std::vector<std::string> names(const QStringList& list) {
  std::vector<std::string> out;
  for (const QString& name : list) out.push_back(name.toStdString());
  return out;
}

}  // namespace

GraphEditorWidget::GraphEditorWidget(QWidget* parent) : QWidget(parent) {
  setObjectName(QStringLiteral("graphEditor"));
  setFocusPolicy(Qt::StrongFocus);
  setMouseTracking(false);
  setMinimumSize(240, 140);
}

void GraphEditorWidget::setClip(const Clip* clip) {
  if (clip != clip_) framedOnce_ = false;  // a new clip is framed; an edited one keeps the view
  clip_ = clip;
  refresh();
}

void GraphEditorWidget::setClipEditor(ClipEditor* editor) { editor_ = editor; }

void GraphEditorWidget::setHandleFilter(const QStringList& handles) {
  if (handles == filter_) return;
  filter_ = handles;
  framedOnce_ = false;
  refresh();
}

void GraphEditorWidget::setRotationOrder(RotationOrder order) {
  order_ = order;
  refresh();
}

void GraphEditorWidget::setChannels(GraphChannels channels) {
  channels_ = channels;
  framedOnce_ = false;
  refresh();
}

void GraphEditorWidget::setCurrentFrame(double frame) {
  if (frame == currentFrame_) return;
  currentFrame_ = frame;
  update();
}

void GraphEditorWidget::rebuild() {
  curves_ = clip_ ? buildGraphCurves(*clip_, names(filter_), order_, channels_) : std::vector<GraphCurve>{};
}

void GraphEditorWidget::refresh() {
  if (drag_ == Drag::Keys || drag_ == Drag::Handle) endDrag(false);  // the clip changed under the drag
  rebuild();
  const auto before = selection_.size();
  std::erase_if(selection_, [this](const GraphPoint& p) { return !findGraphKey(curves_, p); });
  if (!framedOnce_ && !curves_.empty()) framedOnce_ = view_.frameCurves(curves_);
  if (selection_.size() != before) emit selectionChanged();
  update();
}

void GraphEditorWidget::frameAll() {
  view_.frameCurves(curves_);
  update();
}

void GraphEditorWidget::frameSelected() {
  view_.frameCurves(curves_, selection_);
  update();
}

std::optional<QPoint> GraphEditorWidget::pixelOf(const GraphPoint& point) const {
  const auto at = view_.pixelOf(curves_, point);
  if (!at) return std::nullopt;
  return QPoint(int(std::lround(at->x())), int(std::lround(at->y())));
}

std::vector<KeyId> GraphEditorWidget::selectedKeyIds() const {
  std::vector<KeyId> ids;
  for (const GraphPoint& p : selection_)
    if (std::find(ids.begin(), ids.end(), p.key) == ids.end()) ids.push_back(p.key);
  return ids;
}

void GraphEditorWidget::editSelected(const QString& undoText,
                                     const std::function<void(Clip&, const std::vector<KeyId>&)>& change) {
  if (!clip_ || !editor_ || selection_.empty()) return;
  try {
    Clip after = *clip_;
    change(after, selectedKeyIds());
    editor_->applyClipEdit(after, undoText, false);
  } catch (const std::exception& e) {
    emit editFailed(QString::fromStdString(e.what()));
  }
}

void GraphEditorWidget::setSelectedInterpolation(Interpolation interpolation) {
  editSelected(tr("Set interpolation"),
               [&](Clip& clip, const std::vector<KeyId>& keys) { setInterpolation(clip, keys, interpolation); });
}

void GraphEditorWidget::setSelectedHandleType(KeyHandleType type) {
  editSelected(tr("Set handle type"), [&](Clip& clip, const std::vector<KeyId>& keys) { setHandleType(clip, keys, type); });
}

void GraphEditorWidget::resizeEvent(QResizeEvent* event) {
  QWidget::resizeEvent(event);
  const double oldWidth = view_.width(), oldHeight = view_.height();
  view_.setSize(width(), height());
  if (!framedOnce_ || oldWidth != view_.width() || oldHeight != view_.height()) framedOnce_ = view_.frameCurves(curves_);
}

void GraphEditorWidget::mousePressEvent(QMouseEvent* event) {
  setFocus(Qt::MouseFocusReason);
  pressPos_ = event->position().toPoint();
  if (event->button() == Qt::MiddleButton) {
    drag_ = Drag::Pan;
    return;
  }
  if (event->button() != Qt::LeftButton) return;
  const auto hit = view_.pointAt(curves_, selection_, pressPos_.x(), pressPos_.y(), kPickRadius);
  const bool adding = event->modifiers() & Qt::ShiftModifier;
  if (!hit) {
    if (!adding && !selection_.empty()) {
      selection_.clear();
      emit selectionChanged();
    }
    update();
    return;
  }
  const auto selected = std::find(selection_.begin(), selection_.end(), *hit);
  if (hit->side != 0) {
    drag_ = Drag::Handle;  // a handle is dragged alone; its key stays selected
  } else if (adding && selected != selection_.end()) {
    selection_.erase(selected);
    emit selectionChanged();
    update();
    return;
  } else {
    if (!adding && selected == selection_.end()) selection_.clear();
    if (std::find(selection_.begin(), selection_.end(), *hit) == selection_.end()) selection_.push_back(*hit);
    emit selectionChanged();
    drag_ = Drag::Keys;
  }
  pressed_ = *hit;
  dragStartClip_ = clip_ ? *clip_ : Clip{};
  dragStartCurves_ = curves_;
  dragResult_.reset();
  dragFrameOffset_ = 0.0;
  update();
}

void GraphEditorWidget::mouseMoveEvent(QMouseEvent* event) {
  const QPoint pos = event->position().toPoint();
  if (drag_ == Drag::Pan) {
    view_.pan(pos.x() - pressPos_.x(), pos.y() - pressPos_.y());
    pressPos_ = pos;
    update();
    return;
  }
  if (drag_ == Drag::None || !clip_ || !editor_) return;
  if (!dragResult_ && (pos - pressPos_).manhattanLength() < 3) return;  // a click, not yet a drag
  try {
    if (drag_ == Drag::Keys) {
      // Whole frames across (keys stay on frames), any value up.
      const double frames = std::round(view_.frameForX(pos.x()) - view_.frameForX(pressPos_.x()));
      const double value = view_.valueForY(pos.y()) - view_.valueForY(pressPos_.y());
      dragResult_ = withKeysMoved(dragStartClip_, dragStartCurves_, selection_, frames, value, order_);
      dragFrameOffset_ = frames;
    } else {
      const auto where = findGraphKey(dragStartCurves_, pressed_);
      if (!where) return;
      const GraphKey& key = dragStartCurves_[where->first].keys[where->second];
      const double df = view_.frameForX(pos.x()) - key.frame;
      if (std::abs(df) < 1e-6 || (df > 0) != (pressed_.side > 0)) return;  // a handle stays on its side
      const double slope = (view_.valueForY(pos.y()) - key.value) / df;
      if (auto result = withHandleSlope(dragStartClip_, dragStartCurves_, pressed_, slope, order_))
        dragResult_ = std::move(result);
    }
  } catch (const std::exception&) {
    return;  // e.g. a value core refuses: the last good preview stays
  }
  if (!dragResult_) return;
  curves_ = buildGraphCurves(*dragResult_, names(filter_), order_, channels_);
  editor_->previewClipEdit(*dragResult_);
  update();
}

void GraphEditorWidget::endDrag(bool apply) {
  const Drag drag = drag_;
  drag_ = Drag::None;
  if (drag != Drag::Keys && drag != Drag::Handle) return;
  std::optional<Clip> result = std::move(dragResult_);
  dragResult_.reset();
  if (!editor_) return;
  if (!apply || !result) {
    editor_->cancelClipEdit();
    rebuild();
    update();
    return;
  }
  // The moved keys stay selected at their new frames.
  if (drag == Drag::Keys)
    for (GraphPoint& p : selection_) p.key.frame += dragFrameOffset_;
  editor_->applyClipEdit(*result, drag == Drag::Keys ? tr("Move keys") : tr("Move key handle"), false);
}

void GraphEditorWidget::mouseReleaseEvent(QMouseEvent* event) {
  if (event->button() == Qt::MiddleButton || event->button() == Qt::LeftButton) endDrag(true);
  refresh();
}

void GraphEditorWidget::wheelEvent(QWheelEvent* event) {
  const double steps = event->angleDelta().y() / 120.0;
  if (steps == 0.0) return;
  const QPointF at = event->position();
  const bool valuesOnly = event->modifiers() & Qt::ControlModifier;
  const bool framesOnly = event->modifiers() & Qt::ShiftModifier;
  view_.zoom(std::pow(1.2, steps), at.x(), at.y(), !valuesOnly, !framesOnly);
  update();
  event->accept();
}

void GraphEditorWidget::keyPressEvent(QKeyEvent* event) {
  switch (event->key()) {
    case Qt::Key_Home: frameAll(); return;
    case Qt::Key_F:
    case Qt::Key_Period: frameSelected(); return;
    case Qt::Key_Escape:
      if (drag_ != Drag::None) {
        endDrag(false);
        return;
      }
      break;
    default: break;
  }
  QWidget::keyPressEvent(event);
}

}  // namespace posemls::ui
