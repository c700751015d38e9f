#include "tools/rig_tool.h"

#include <QKeyEvent>
#include <QMouseEvent>
#include <QWheelEvent>
#include <cmath>
#include <exception>

#include "common/eigen_qt.h"
#include "posemls/rig/rig_ops.h"
#include "tools/limb_probe.h"
#include "tools/transform_math.h"
#include "viewport/overlay_scene.h"
#include "viewport/viewport.h"

namespace posemls::ui {

namespace {

constexpr float kRadiusFraction = 0.6f;   // a bone's radius over the limb's (as fitRig does)
constexpr int kWheelMergeBase = 1 << 20;  // merge keys of wheel runs, apart from drags' (0)

Eigen::Vector2f pixelOf(const QMouseEvent* event) { return toEigen(event->position()); }

}  // namespace

RigTool::RigTool(Viewport& viewport, Document& document) : viewport_(viewport), document_(document) {}

float RigTool::meshScale() const { return std::max(boundingBox(document_.restMesh().positions).diagonal(), 1e-6f); }

void RigTool::setMode(Mode mode) {
  cancel();
  endChain();
  mode_ = mode;
  switch (mode) {
    case Mode::Edit: viewport_.showStatus(QObject::tr("Edit rig: drag joints, Ctrl+wheel over a handle for its radius")); break;
    case Mode::AddBone:
      viewport_.showStatus(
          QObject::tr("Add bone: click along a limb (Ctrl+click starts a root chain); Esc ends the chain and the tool"));
      break;
    case Mode::AddPoint: viewport_.showStatus(QObject::tr("Add point: click on the surface; Esc ends the tool")); break;
  }
  viewport_.refresh();
  if (modeListener_) modeListener_();
}

void RigTool::endChain() {
  chainJoint_.reset();
  chainParent_ = -1;
  viewport_.refresh();
}

void RigTool::placeBoneJoint(const Eigen::Vector2f& pixel, Qt::KeyboardModifiers modifiers) {
  const auto crossing = firstCrossing(document_.restGrid(), viewport_.rayAt(pixel));
  if (!crossing) {
    viewport_.showStatus(QObject::tr("Add bone: no mesh under the cursor"));
    return;
  }
  const Eigen::Vector3f joint = crossing->middle();
  if (!chainJoint_) {
    chainJoint_ = joint;
    chainRadius_ = crossing->halfChord();
    // A new chain hangs from the selected bone, else from the bone nearest its first
    // joint; Ctrl+click starts a root.
    chainParent_ = (modifiers & Qt::ControlModifier) ? -1
                   : document_.activeHandle() >= 0   ? document_.activeHandle()
                                                     : nearestHandle(document_.rig(), joint);
    viewport_.showStatus(chainParent_ < 0
                             ? QObject::tr("Add bone (a root): click where the bone ends")
                             : QObject::tr("Add bone under '%1': click where the bone ends")
                                   .arg(QString::fromStdString(document_.rig().handles[std::size_t(chainParent_)].name)));
    viewport_.refresh();
    return;
  }
  if ((joint - *chainJoint_).norm() < 1e-4f * meshScale()) return;  // a double click on the same spot
  Rig rig = document_.rig();
  RigHandle bone;
  bone.name = "bone";
  bone.type = HandleType::Ellipsoid;
  bone.head = *chainJoint_;
  bone.tail = joint;
  // The radius from the limb's cross-section across the bone at both joints (the view
  // ray's chord is only the fallback: it cuts the limb obliquely).
  const Eigen::Vector3f along = joint - *chainJoint_;
  const float reach = 4.0f * std::max(along.norm(), std::max(chainRadius_, crossing->halfChord()));
  const float section = std::min(sectionRadius(document_.restGrid(), *chainJoint_, along, reach, chainRadius_),
                                 sectionRadius(document_.restGrid(), joint, along, reach, crossing->halfChord()));
  bone.radius = std::max(kRadiusFraction * section, 1e-4f * meshScale());
  bone.parent = chainParent_;
  const int index = addHandle(rig, bone);
  document_.setRig(rig, QObject::tr("Add Bone"));
  document_.setSelection({index});
  chainJoint_ = joint;
  chainRadius_ = crossing->halfChord();
  chainParent_ = index;
  viewport_.showStatus(QObject::tr("Added '%1'; click on to chain another, Esc ends the chain")
                           .arg(QString::fromStdString(document_.rig().handles[std::size_t(index)].name)));
}

void RigTool::placePoint(const Eigen::Vector2f& pixel) {
  const auto at = surfacePoint(document_.restGrid(), viewport_.rayAt(pixel));
  if (!at) {
    viewport_.showStatus(QObject::tr("Add point: no surface under the cursor"));
    return;
  }
  Rig rig = document_.rig();
  RigHandle point;
  point.name = "point";
  point.type = HandleType::Point;
  point.head = point.tail = *at;
  point.radius = 0.02f * meshScale();
  point.parent = document_.activeHandle();
  const int index = addHandle(rig, point);
  document_.setRig(rig, QObject::tr("Add Point Handle"));
  document_.setSelection({index});
}

void RigTool::beginJointDrag(const JointRef& joint, const Eigen::Vector2f& pixel, bool modal) {
  const Rig& rig = document_.rig();
  dragJoints_ = connectedJoints(rig, joint, meshScale());
  const RigHandle& h = rig.handles[std::size_t(joint.handle)];
  dragStart_ = joint.tail ? h.tail : h.head;
  dragPixel_ = pixel;
  before_ = document_.rigState();
  activeJoint_ = joint;
  dragging_ = true;
  modal_ = modal;
  viewport_.showStatus(modal ? QObject::tr("Move joint: Enter or click to confirm, Esc to cancel") : QString());
}

void RigTool::dragTo(const Eigen::Vector2f& pixel) {
  if (!dragging_ || !before_) return;
  const Eigen::Vector3f delta =
      planeDragDelta(viewport_.rayAt(dragPixel_), viewport_.rayAt(pixel), dragStart_, viewport_.camera().forward());
  Rig rig = before_->rig;
  for (const JointRef& j : dragJoints_) {
    RigHandle& h = rig.handles[std::size_t(j.handle)];
    if (h.type == HandleType::Point) h.head = h.tail = h.head + delta;
    else if (j.tail)
      h.tail += delta;
    else
      h.head += delta;
  }
  try {
    document_.previewRig(rig);
  } catch (const std::exception& e) {
    viewport_.showStatus(QString::fromStdString(e.what()));  // a joint on top of its other end, say: keep dragging
  }
}

void RigTool::finishDrag() {
  if (!dragging_) return;
  dragging_ = modal_ = false;
  try {
    if (before_) document_.commitRig(*before_, QObject::tr("Move Joint"));
  } catch (const std::exception& e) {
    viewport_.reportError(QString::fromStdString(e.what()));
  }
  before_.reset();
  viewport_.showStatus({});
}

void RigTool::cancel(bool restore) {
  if (!dragging_) return;
  dragging_ = modal_ = false;
  try {
    if (before_ && restore) document_.cancelRigPreview(*before_);
  } catch (const std::exception& e) {
    viewport_.reportError(QString::fromStdString(e.what()));
  }
  before_.reset();
  viewport_.showStatus(QObject::tr("Cancelled"));
}

bool RigTool::mousePress(QMouseEvent* event) {
  const Eigen::Vector2f pixel = pixelOf(event);
  lastPixel_ = pixel;
  if (dragging_) {
    if (event->button() == Qt::RightButton) cancel();
    else if (event->button() == Qt::LeftButton && modal_)
      finishDrag();
    return true;
  }
  if (event->button() != Qt::LeftButton) return false;
  try {
    if (mode_ == Mode::AddBone) placeBoneJoint(pixel, event->modifiers());
    else if (mode_ == Mode::AddPoint)
      placePoint(pixel);
    else if (const auto joint =
                 pickJoint(document_.rig(), document_.globals(), viewport_.camera(), pixel, viewport_.viewSize(), 8.0f)) {
      document_.selectHandle(joint->handle, event->modifiers() & Qt::ShiftModifier);
      beginJointDrag(*joint, pixel, false);
    } else if (const auto pick = pickHandle(document_.rig(), document_.globals(), viewport_.rayAt(pixel))) {
      document_.selectHandle(pick->handle, event->modifiers() & Qt::ShiftModifier);
      activeJoint_ = JointRef{pick->handle, false};
    } else if (!(event->modifiers() & Qt::ShiftModifier)) {
      document_.setSelection({});
    }
  } catch (const std::exception& e) {
    viewport_.reportError(QString::fromStdString(e.what()));
  }
  viewport_.refresh();
  return true;
}

bool RigTool::mouseMove(QMouseEvent* event) {
  const Eigen::Vector2f pixel = pixelOf(event);
  lastPixel_ = pixel;
  if (dragging_) {
    dragTo(pixel);
    return true;
  }
  if (event->buttons() == Qt::NoButton) {
    const auto joint = pickJoint(document_.rig(), document_.globals(), viewport_.camera(), pixel, viewport_.viewSize(), 8.0f);
    const auto pick = pickHandle(document_.rig(), document_.globals(), viewport_.rayAt(pixel));
    const int hovered = joint ? joint->handle : pick ? pick->handle : -1;
    if (hovered != hovered_ || joint != hoveredJoint_) {
      hovered_ = hovered;
      hoveredJoint_ = joint;
      ++wheelSerial_;  // a new hover starts a new wheel run
      viewport_.refresh();
    }
  }
  return mode_ != Mode::Edit;  // placing: the cursor is the tool's
}

bool RigTool::mouseRelease(QMouseEvent* event) {
  if (dragging_ && !modal_ && event->button() == Qt::LeftButton) {
    finishDrag();
    return true;
  }
  return dragging_;
}

bool RigTool::keyPress(QKeyEvent* event) {
  const int key = event->key();
  if (dragging_) {
    if (key == Qt::Key_Escape) cancel();
    else if (key == Qt::Key_Return || key == Qt::Key_Enter)
      finishDrag();
    return true;
  }
  if (key == Qt::Key_Escape) {  // a tool stops when told: the chain ends and so does the tool
    if (mode_ == Mode::Edit) return false;
    setMode(Mode::Edit);
    return true;
  }
  if (key == Qt::Key_G && event->modifiers() == Qt::NoModifier && mode_ == Mode::Edit) {
    const int active = document_.activeHandle();
    if (active < 0) return false;
    if (activeJoint_.handle != active) activeJoint_ = JointRef{active, false};
    beginJointDrag(activeJoint_, lastPixel_, true);
    return true;
  }
  return false;
}

bool RigTool::wheel(QWheelEvent* event) {
  // The plain wheel zooms as everywhere else: a user zooming must not resize a bone.
  if (!(event->modifiers() & Qt::ControlModifier)) return false;
  if (hovered_ < 0 || hovered_ >= int(document_.rig().handles.size()) || dragging_) return false;
  const float notches = float(event->angleDelta().y()) / 120.0f;
  if (notches == 0.0f) return false;
  try {
    Rig rig = document_.rig();
    RigHandle& h = rig.handles[std::size_t(hovered_)];
    h.radius = std::max(h.radius * std::pow(1.1f, notches), 1e-5f * meshScale());
    document_.setRig(rig, QObject::tr("Change Radius"), kWheelMergeBase + wheelSerial_);
    viewport_.showStatus(QObject::tr("'%1' radius %2").arg(QString::fromStdString(h.name)).arg(double(h.radius), 0, 'g', 4));
  } catch (const std::exception& e) {
    viewport_.reportError(QString::fromStdString(e.what()));
  }
  return true;
}

void RigTool::decorate(OverlayScene& scene, HandleHighlight& highlight) const {
  highlight.joints = true;
  const int count = int(document_.rig().handles.size());
  highlight.hovered = hovered_ < count ? hovered_ : -1;
  if (hoveredJoint_ && hoveredJoint_->handle < count && !dragging_) {
    const RigHandle& h = document_.rig().handles[std::size_t(hoveredJoint_->handle)];
    scene.addPoint(hoveredJoint_->tail ? h.tail : h.head, Eigen::Vector4f(1.0f, 0.9f, 0.2f, 1.0f));
  }
  if (chainJoint_) scene.addPoint(*chainJoint_, Eigen::Vector4f(0.3f, 1.0f, 0.5f, 1.0f));
}

}  // namespace posemls::ui
