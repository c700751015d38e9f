#include "viewport/handle_geometry.h"

#include <cmath>

#include "posemls/rig/pose.h"

namespace posemls::ui {

Eigen::Matrix3f handleRestAxes(const Handle& handle) {
  const Eigen::Vector3f along = handle.tail - handle.head;
  if (handle.type == HandleType::Point || along.norm() < 1e-8f) return Eigen::Matrix3f::Identity();
  const Eigen::Vector3f u = along.normalized();
  // The perpendicular nearest world Z (or X for a bone along Z), so frames look alike.
  const Eigen::Vector3f reference = std::abs(u.z()) < 0.9f ? Eigen::Vector3f::UnitZ() : Eigen::Vector3f::UnitX();
  const Eigen::Vector3f w = (reference - reference.dot(u) * u).normalized();
  const Eigen::Vector3f v = w.cross(u);
  Eigen::Matrix3f axes;
  axes << u, v, w;
  return axes;
}

Eigen::Matrix3f handleBoneAxes(const Handle& handle) {
  const Eigen::Matrix3f rest = handleRestAxes(handle);  // (along, v, w), v = w x along
  if (handle.type == HandleType::Point || (handle.tail - handle.head).norm() < 1e-8f) return rest;
  Eigen::Matrix3f axes;
  axes << -rest.col(1), rest.col(0), rest.col(2);  // (-v) x along = w: right-handed
  return axes;
}

Eigen::Affine3f handleShapeMatrix(const Handle& handle, const Eigen::Affine3f& global) {
  Eigen::Affine3f shape = Eigen::Affine3f::Identity();
  if (handle.type == HandleType::Point) {
    shape.translate(handle.head).scale(handle.radius);
  } else {
    shape.translate(0.5f * (handle.head + handle.tail));
    shape.linear() = handleRestAxes(handle) * Eigen::Vector3f(handle.semiMajor(), handle.radius, handle.radius).asDiagonal();
  }
  return global * shape;
}

HandleFrame posedHandleFrame(const Handle& handle, const Eigen::Affine3f& global) {
  HandleFrame frame;
  frame.pivot = global * handle.head;
  frame.axes = nearestRotation(global.linear()) * handleRestAxes(handle);
  return frame;
}

}  // namespace posemls::ui
