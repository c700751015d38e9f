#include "tools/pose_tool.h"

#include <QKeyEvent>
#include <QMouseEvent>
#include <cmath>
#include <exception>
#include <utility>

#include "common/eigen_qt.h"
#include "document/command_ids.h"
#include "document/display_state.h"
#include "viewport/handle_geometry.h"
#include "viewport/overlay_scene.h"
#include "viewport/picking.h"
#include "viewport/viewport.h"

namespace posemls::ui {

namespace {

Eigen::Vector2f pixelOf(const QMouseEvent* event) { return toEigen(event->position()); }

QString transformName(GizmoKind kind) {
  switch (kind) {
    case GizmoKind::Translate: return QObject::tr("Move");
    case GizmoKind::Rotate: return QObject::tr("Rotate");
    case GizmoKind::Scale: return QObject::tr("Scale");
  }
  return {};
}

}  // namespace

PoseTool::PoseTool(Viewport& viewport, Document& document) : viewport_(viewport), document_(document) {}

PoseTool::~PoseTool() = default;

std::optional<GizmoFrame> PoseTool::gizmoFrame() const {
  const int active = document_.activeHandle();
  const auto& globals = document_.globals();
  if (active < 0 || std::size_t(active) >= globals.size() || document_.editingRig()) return std::nullopt;
  const HandleFrame frame = posedHandleFrame(document_.rig().handles[std::size_t(active)], globals[std::size_t(active)]);
  return makeGizmoFrame(frame.pivot, transformAxes(document_.rig(), globals, active, space_), viewport_.camera(),
                        viewport_.viewSize().y());
}

bool PoseTool::beginModal(GizmoKind kind, const Eigen::Vector2f& pixel) {
  if (document_.selection().empty() || document_.editingRig()) return false;
  if (session_) cancel();
  begin(kind, pixel, GizmoPart::None);
  modal_ = true;
  return session_ != nullptr;
}

void PoseTool::begin(GizmoKind kind, const Eigen::Vector2f& pixel, GizmoPart part) {
  const auto frame = gizmoFrame();
  if (!frame) return;
  try {
    const Rig& rig = document_.rig();
    session_ = std::make_unique<TransformSession>(kind, rig, document_.pose(), topmostHandles(rig, document_.selection()),
                                                  frame->pivot, frame->axes, viewport_.camera(), viewport_.viewSize(), pixel);
    if (part != GizmoPart::None) session_->setConstraintFromPart(part);
    const int active = document_.activeHandle();
    // X, Y and Z name the file's axes (after View > Up Axis +Z, Z is up), in the parent's frame.
    keyAxes_[0] = transformAxes(rig, document_.globals(), active, TransformSpace::Parent) * document_.fileAxes();
    keyAxes_[1] = transformAxes(rig, document_.globals(), active, TransformSpace::Local);
    before_ = document_.poseState();
    if (!std::exchange(interacting_, true)) document_.display().beginInteraction();  // the view may draw the proxy
    dragPart_ = part;
    typed_.clear();
    lastPixel_ = pixel;
    showStatus();
  } catch (const std::exception& e) {
    session_.reset();
    viewport_.reportError(QString::fromStdString(e.what()));
  }
}

void PoseTool::update(const Eigen::Vector2f& pixel) {
  if (!session_) return;
  lastPixel_ = pixel;
  try {
    document_.previewPose(session_->update(pixel));
  } catch (const std::exception& e) {
    viewport_.reportError(QString::fromStdString(e.what()));
  }
  showStatus();
}

void PoseTool::confirm() {
  if (!session_) return;
  const GizmoKind kind = session_->kind();
  session_.reset();
  modal_ = false;
  dragPart_ = GizmoPart::None;
  try {
    if (before_) document_.commitPose(*before_, transformName(kind));
  } catch (const std::exception& e) {
    viewport_.reportError(QString::fromStdString(e.what()));
  }
  if (std::exchange(interacting_, false)) document_.display().endInteraction();  // the full mesh again
  before_.reset();
  viewport_.showStatus({});
  viewport_.refresh();
}

void PoseTool::cancel(bool restore) {
  if (!session_) return;
  const Pose start = session_->startPose();
  session_.reset();
  modal_ = false;
  dragPart_ = GizmoPart::None;
  before_.reset();
  try {
    if (restore) document_.previewPose(start);
  } catch (const std::exception& e) {
    viewport_.reportError(QString::fromStdString(e.what()));
  }
  if (std::exchange(interacting_, false)) document_.display().endInteraction();
  viewport_.showStatus(QObject::tr("Cancelled"));
  viewport_.refresh();
}

void PoseTool::showStatus() {
  if (!session_) return;
  QString text = QString::fromStdString(session_->describe());
  if (!typed_.isEmpty()) text += QObject::tr("  [typed: %1]").arg(typed_);
  if (modal_) text += QObject::tr("  - X/Y/Z constrain, type a number, Enter or click to confirm, Esc to cancel");
  viewport_.showStatus(text);
}

bool PoseTool::dragIk(const Eigen::Vector2f& pixel) {
  if (!draggedIk_) return false;
  // The control moves in the plane facing the camera through where it was grabbed.
  const Ray ray = viewport_.rayAt(pixel);
  const Eigen::Vector3f forward = viewport_.camera().forward();
  const float along = ray.direction.dot(forward);
  if (std::abs(along) < 1e-6f) return true;
  const float t = (ikDepth_ - (ray.origin - viewport_.camera().eye()).dot(forward)) / along;
  try {
    document_.moveIkControl(draggedIk_->chain, draggedIk_->pole, ray.at(t) + ikGrab_,
                            commands::kIkDragMerge + 2 * (ikDragCount_ % 4096));
  } catch (const std::exception& e) {
    viewport_.reportError(QString::fromStdString(e.what()));
  }
  viewport_.refresh();
  return true;
}

void PoseTool::updateHover(const Eigen::Vector2f& pixel) {
  GizmoPart part = GizmoPart::None;
  int handle = -1;
  std::optional<IkControlRef> ik;
  // An IK target or pole under the cursor wins over the gizmo: it often sits on the
  // selected foot's pivot, where no gizmo part is.
  if (viewport_.handlesVisible())
    if (const auto marker = pickIkMarker(ikMarkers(document_), viewport_.camera(), pixel, viewport_.viewSize())) ik = marker->ref;
  if (ik != hoveredIk_) {
    hoveredIk_ = ik;
    viewport_.refresh();
  }
  if (const auto frame = gizmoFrame(); frame && !ik)
    part = hitGizmo(kind_, *frame, viewport_.camera(), pixel, viewport_.viewSize());
  if (part == GizmoPart::None && !ik && viewport_.handlesVisible()) {  // hidden handles cannot be clicked
    if (const auto pick = pickHandle(document_.rig(), document_.globals(), viewport_.rayAt(pixel))) handle = pick->handle;
  }
  if (part != hoveredPart_ || handle != hoveredHandle_) {
    hoveredPart_ = part;
    hoveredHandle_ = handle;
    viewport_.refresh();
  }
}

bool PoseTool::mousePress(QMouseEvent* event) {
  const Eigen::Vector2f pixel = pixelOf(event);
  if (session_) {
    if (event->button() == Qt::RightButton) cancel();
    else if (event->button() == Qt::LeftButton && modal_)
      confirm();
    return true;
  }
  if (event->button() != Qt::LeftButton) return false;
  updateHover(pixel);
  if (hoveredPart_ != GizmoPart::None) {
    begin(kind_, pixel, hoveredPart_);
    return true;
  }
  if (hoveredIk_) {
    const auto markers = ikMarkers(document_);
    for (const IkMarker& marker : markers) {
      if (!(marker.ref == *hoveredIk_)) continue;
      const Ray ray = viewport_.rayAt(pixel);
      const Eigen::Vector3f forward = viewport_.camera().forward();
      ikDepth_ = (marker.position - viewport_.camera().eye()).dot(forward);
      const float t = (ikDepth_ - (ray.origin - viewport_.camera().eye()).dot(forward)) / ray.direction.dot(forward);
      ikGrab_ = marker.position - ray.at(t);
      draggedIk_ = marker.ref;
      ++ikDragCount_;
      viewport_.showStatus(marker.ref.pole ? QObject::tr("Moving the IK pole (keyed at this frame)")
                                           : QObject::tr("Moving the IK target (keyed at this frame)"));
    }
    return true;
  }
  const bool add = event->modifiers() & Qt::ShiftModifier;
  if (hoveredHandle_ >= 0) document_.selectHandle(hoveredHandle_, add);
  else if (!add)
    document_.setSelection({});
  viewport_.refresh();
  return true;
}

bool PoseTool::mouseMove(QMouseEvent* event) {
  const Eigen::Vector2f pixel = pixelOf(event);
  if (session_) {
    update(pixel);
    return true;
  }
  lastPixel_ = pixel;
  if (dragIk(pixel)) return true;
  if (event->buttons() == Qt::NoButton) updateHover(pixel);
  return false;
}

bool PoseTool::mouseRelease(QMouseEvent* event) {
  if (draggedIk_ && event->button() == Qt::LeftButton) {
    dragIk(pixelOf(event));
    draggedIk_.reset();
    viewport_.showStatus({});
    return true;
  }
  if (session_ && !modal_ && event->button() == Qt::LeftButton) {
    confirm();
    return true;
  }
  return session_ != nullptr;
}

bool PoseTool::keyPress(QKeyEvent* event) {
  const int key = event->key();
  if (!session_) {
    const GizmoKind kind = key == Qt::Key_G ? GizmoKind::Translate : key == Qt::Key_R ? GizmoKind::Rotate : GizmoKind::Scale;
    if ((key == Qt::Key_G || key == Qt::Key_R || key == Qt::Key_S) && event->modifiers() == Qt::NoModifier) {
      return beginModal(kind, lastPixel_);
    }
    return false;
  }
  switch (key) {
    case Qt::Key_Escape: cancel(); return true;
    case Qt::Key_Return:
    case Qt::Key_Enter: confirm(); return true;
    case Qt::Key_X:
    case Qt::Key_Y:
    case Qt::Key_Z: {
      const bool plane = event->modifiers() & Qt::ShiftModifier && session_->kind() == GizmoKind::Translate;
      session_->cycleConstraint(plane ? Constraint::Plane : Constraint::Axis, key - Qt::Key_X, keyAxes_[0], keyAxes_[1]);
      update(lastPixel_);
      return true;
    }
    case Qt::Key_Backspace: typed_.chop(1); break;
    case Qt::Key_Minus: typed_ = typed_.startsWith('-') ? typed_.mid(1) : "-" + typed_; break;
    default: {
      const QString text = event->text();
      if (text.size() == 1 && (text[0].isDigit() || text[0] == '.')) typed_ += text;
      else
        return true;  // a modal transform keeps the keyboard
    }
  }
  bool ok = false;
  const float value = typed_.toFloat(&ok);
  session_->setTypedValue(ok ? std::optional<float>(value) : std::nullopt);
  update(lastPixel_);
  return true;
}

void PoseTool::decorate(OverlayScene& scene, HandleHighlight& highlight) const {
  highlight.hovered = session_ ? -1 : hoveredHandle_;
  if (viewport_.handlesVisible())
    addIkMarkers(scene, document_, ikMarkers(document_), viewport_.camera(), viewport_.viewSize().y(),
                 draggedIk_ ? draggedIk_ : hoveredIk_);
  if (modal_) return;  // Blender hides the gizmo during G, R and S
  if (const auto frame = gizmoFrame()) {
    addGizmo(scene, session_ ? session_->kind() : kind_, *frame, viewport_.camera(), session_ ? dragPart_ : hoveredPart_);
  }
}

}  // namespace posemls::ui
