#include "tools/transform_session.h"

#include <cmath>
#include <cstdio>
#include <numbers>
#include <utility>

namespace posemls::ui {

namespace {

constexpr float kDegrees = 180.0f / std::numbers::pi_v<float>;

const char* axisName(int axis) { return axis == 0 ? "X" : axis == 1 ? "Y" : "Z"; }

}  // namespace

TransformSession::TransformSession(GizmoKind kind, const Rig& rig, const Pose& start, std::vector<int> handles,
                                   const Eigen::Vector3f& pivot, const Eigen::Matrix3f& axes, const OrbitCamera& camera,
                                   const Eigen::Vector2f& viewport, const Eigen::Vector2f& startPixel)
    : kind_(kind),
      rig_(rig),
      start_(start),
      globals_(globalTransforms(rig, start)),
      handles_(std::move(handles)),
      pivot_(pivot),
      axes_(axes),
      camera_(camera),
      viewport_(viewport),
      startPixel_(startPixel),
      lastPixel_(startPixel) {}

void TransformSession::toggleConstraint(Constraint constraint, int axis) {
  if (constraint_ == constraint && axis_ == axis) constraint_ = Constraint::None;
  else {
    constraint_ = constraint;
    axis_ = axis;
  }
}

void TransformSession::cycleConstraint(Constraint constraint, int axis, const Eigen::Matrix3f& first,
                                       const Eigen::Matrix3f& second) {
  const bool again = constraint_ == constraint && axis_ == axis && keyPresses_ > 0;
  if (again && keyPresses_ == 2) {
    constraint_ = Constraint::None;
    keyPresses_ = 0;
    axesName_ = "";
    return;
  }
  constraint_ = constraint;
  axis_ = axis;
  keyPresses_ = again ? 2 : 1;
  axes_ = again ? second : first;
  axesName_ = again ? " local" : " parent";
}

void TransformSession::setConstraintFromPart(GizmoPart part) {
  axis_ = std::max(gizmoAxis(part), 0);
  if (part >= GizmoPart::PlaneX && part <= GizmoPart::PlaneZ) constraint_ = Constraint::Plane;
  else if (part == GizmoPart::RingView || part == GizmoPart::ScaleUniform || part == GizmoPart::None)
    constraint_ = Constraint::None;
  else
    constraint_ = Constraint::Axis;
}

Pose TransformSession::update(const Eigen::Vector2f& pixel) {
  const auto centre = projectToPixel(camera_, pivot_, viewport_).value_or(0.5f * viewport_);
  angle_ += screenAngle(centre, lastPixel_, pixel);
  lastPixel_ = pixel;
  const Eigen::Vector3f axis = axes_.col(axis_);
  switch (kind_) {
    case GizmoKind::Translate: {
      Eigen::Vector3f delta;
      if (typed_) {
        delta = *typed_ * axis;
      } else {
        const Ray from = viewRay(camera_, startPixel_, viewport_), to = viewRay(camera_, pixel, viewport_);
        if (constraint_ == Constraint::Axis) delta = axisDragDelta(from, to, pivot_, axis);
        else if (constraint_ == Constraint::Plane)
          delta = planeDragDelta(from, to, pivot_, axis);
        else
          delta = planeDragDelta(from, to, pivot_, camera_.forward());
      }
      lastValue_ = constraint_ == Constraint::Axis || typed_ ? delta.dot(axis) : delta.norm();
      return apply(delta, 0.0f, Eigen::Vector2f::Ones());
    }
    case GizmoKind::Rotate: {
      const Eigen::Vector3f about = constraint_ == Constraint::Axis ? axis : Eigen::Vector3f(-camera_.forward());
      const float radians = typed_ ? *typed_ / kDegrees : worldAngle(angle_, about, camera_.forward());
      lastValue_ = radians * kDegrees;
      return apply(about, radians, Eigen::Vector2f::Ones());
    }
    case GizmoKind::Scale: {
      const float factor = typed_ ? std::max(*typed_, 0.01f) : screenScale(centre, startPixel_, pixel);
      lastValue_ = factor;
      Eigen::Vector2f factors = Eigen::Vector2f::Constant(factor);
      if (constraint_ != Constraint::None) {
        factors = axis_ == kBoneAxis ? Eigen::Vector2f(factor, 1.0f) : Eigen::Vector2f(1.0f, factor);
      }
      return apply(Eigen::Vector3f::Zero(), 0.0f, factors);
    }
  }
  return start_;
}

Pose TransformSession::apply(const Eigen::Vector3f& vector, float angle, const Eigen::Vector2f& factors) const {
  Pose pose = start_;
  for (int h : handles_) {
    const auto i = std::size_t(h);
    switch (kind_) {
      case GizmoKind::Translate: pose.locals[i] = translatedInWorld(rig_, globals_, h, start_.locals[i], vector); break;
      case GizmoKind::Rotate: pose.locals[i] = rotatedInWorld(rig_, globals_, h, start_.locals[i], vector, angle); break;
      case GizmoKind::Scale: {
        Eigen::Vector2f f = factors;
        if (rig_.handles[i].type == HandleType::Point)
          f = Eigen::Vector2f::Constant(factors.maxCoeff() != 1.0f ? factors.maxCoeff() : factors.minCoeff());
        pose.locals[i] = scaledBy(start_.locals[i], f);
        break;
      }
    }
  }
  return pose;
}

std::string TransformSession::describe() const {
  char text[96];
  char along[16] = "";
  if (constraint_ != Constraint::None) std::snprintf(along, sizeof along, "%s%s", axisName(axis_), axesName_);
  switch (kind_) {
    case GizmoKind::Translate:
      std::snprintf(text, sizeof text, "Move %.3f%s%s", double(lastValue_),
                    constraint_ == Constraint::Plane  ? " in the plane normal to "
                    : constraint_ == Constraint::Axis ? " along "
                                                      : "",
                    along);
      break;
    case GizmoKind::Rotate:
      std::snprintf(text, sizeof text, "Rotate %s%s%.1f degrees", along, *along ? " " : "", double(lastValue_));
      break;
    case GizmoKind::Scale:
      std::snprintf(text, sizeof text, "Scale %s%s%.3f", along, *along ? " " : "", double(lastValue_));
      break;
  }
  return text;
}

}  // namespace posemls::ui
