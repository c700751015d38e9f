#include "posemls/rig/pose.h"

#include "posemls/base/errors.h"

#include <cmath>

namespace posemls {

bool LocalTransform::isIdentity() const {
  return translation.isZero(0.0f) && rotation.coeffs() == Eigen::Quaternionf::Identity().coeffs() &&
         scale == Eigen::Vector2f::Ones();
}

Eigen::Matrix3f localScaleMatrix(const Handle& handle, const Eigen::Vector2f& scale) {
  if (handle.type == HandleType::Point) return scale.x() * Eigen::Matrix3f::Identity();
  const Eigen::Vector3f axis = handle.tail - handle.head;
  const float length = axis.norm();
  if (length <= 0.0f) return scale.y() * Eigen::Matrix3f::Identity();
  // S = across * I + (along - across) * u u^T: along the bone by `along`, across by `across`.
  const Eigen::Vector3f u = axis / length;
  return scale.y() * Eigen::Matrix3f::Identity() + (scale.x() - scale.y()) * (u * u.transpose());
}

LocalTransform localTransformOf(const Handle& h, const Eigen::Affine3f& local) {
  LocalTransform out;
  const Eigen::Matrix3f a = local.linear();
  const Eigen::Matrix3f r = nearestRotation(a);
  out.rotation = Eigen::Quaternionf(r).normalized();
  out.translation = local * h.pivot() - h.pivot();
  const Eigen::Matrix3f scale = r.transpose() * a;
  const Eigen::Vector3f along = h.tail - h.head;
  const Eigen::Vector3f axis = along.norm() > 0.0f ? Eigen::Vector3f(along.normalized()) : Eigen::Vector3f::UnitX();
  const Eigen::Vector3f across = axis.unitOrthogonal(), other = axis.cross(across);
  const float a1 = axis.dot(scale * axis), a2 = 0.5f * (across.dot(scale * across) + other.dot(scale * other));
  const auto unitish = [](float v) { return std::abs(v - 1.0f) < 1e-4f ? 1.0f : v; };
  out.scale = h.type == HandleType::Point ? Eigen::Vector2f(unitish((a1 + 2.0f * a2) / 3.0f), 1.0f) : Eigen::Vector2f(unitish(a1), unitish(a2));
  return out;
}

std::vector<Eigen::Affine3f> globalTransforms(const Rig& rig, const Pose& pose) {
  if (pose.locals.size() != rig.handles.size())
    throw SolveError("pose has " + std::to_string(pose.locals.size()) + " transforms for a rig of " +
                     std::to_string(rig.handles.size()) + " handles");
  std::vector<Eigen::Affine3f> globals(rig.handles.size(), Eigen::Affine3f::Identity());
  for (int i : parentFirstOrder(rig)) {
    const RigHandle& h = rig.handles[i];
    const LocalTransform& l = pose.locals[i];
    Eigen::Affine3f local = Eigen::Affine3f::Identity();
    local.linear() = l.rotation.normalized().toRotationMatrix() * localScaleMatrix(h, l.scale);
    local.translation() = l.translation + h.pivot() - local.linear() * h.pivot();
    globals[i] = h.parent >= 0 ? globals[h.parent] * local : local;
  }
  return globals;
}

void posedHandles(const Rig& rig, const std::vector<Eigen::Affine3f>& globals, std::vector<PosedHandle>& out) {
  out.resize(rig.handles.size());
  for (std::size_t i = 0; i < rig.handles.size(); ++i) {
    const RigHandle& h = rig.handles[i];
    PosedHandle& p = out[i];
    p.head = globals[i] * h.head;
    p.tail = h.type == HandleType::Point ? p.head : Eigen::Vector3f(globals[i] * h.tail);
    p.linear = globals[i].linear();
    p.rotation = nearestRotation(p.linear);
  }
}

std::vector<PosedHandle> poseRig(const Rig& rig, const Pose& pose) {
  std::vector<PosedHandle> out;
  posedHandles(rig, globalTransforms(rig, pose), out);
  return out;
}

}  // namespace posemls
