#include "tools/transform_math.h"

#include <algorithm>
#include <cmath>
#include <numbers>

#include "viewport/handle_geometry.h"

namespace posemls::ui {

namespace {

// Parameter s of the point of the line p + s a closest to the ray; nullopt if parallel.
std::optional<float> closestOnLine(const Ray& ray, const Eigen::Vector3f& p, const Eigen::Vector3f& a) {
  const Eigen::Vector3f w0 = p - ray.origin;
  const float A = a.dot(a), B = a.dot(ray.direction), C = ray.direction.dot(ray.direction);
  const float D = a.dot(w0), E = ray.direction.dot(w0);
  const float denominator = A * C - B * B;
  if (std::abs(denominator) < 1e-6f * A * C) return std::nullopt;
  return (B * E - C * D) / denominator;
}

std::optional<Eigen::Vector3f> planeHit(const Ray& ray, const Eigen::Vector3f& p, const Eigen::Vector3f& n) {
  const float facing = n.dot(ray.direction);
  if (std::abs(facing) < 1e-4f) return std::nullopt;
  return ray.at(n.dot(p - ray.origin) / facing);
}

Eigen::Matrix3f parentRotation(const Rig& rig, const std::vector<Eigen::Affine3f>& globals, int index) {
  const int parent = rig.handles[std::size_t(index)].parent;
  return parent < 0 ? Eigen::Matrix3f::Identity() : nearestRotation(globals[std::size_t(parent)].linear());
}

}  // namespace

Eigen::Vector3f axisDragDelta(const Ray& start, const Ray& now, const Eigen::Vector3f& pivot, const Eigen::Vector3f& axis) {
  const auto s0 = closestOnLine(start, pivot, axis);
  const auto s1 = closestOnLine(now, pivot, axis);
  if (!s0 || !s1) return Eigen::Vector3f::Zero();
  return (*s1 - *s0) * axis;
}

Eigen::Vector3f planeDragDelta(const Ray& start, const Ray& now, const Eigen::Vector3f& pivot, const Eigen::Vector3f& normal) {
  const auto a = planeHit(start, pivot, normal);
  const auto b = planeHit(now, pivot, normal);
  if (!a || !b) return Eigen::Vector3f::Zero();
  return *b - *a;
}

float screenAngle(const Eigen::Vector2f& centre, const Eigen::Vector2f& from, const Eigen::Vector2f& to) {
  // y is flipped so counter-clockwise on screen is positive.
  const Eigen::Vector2f a(from.x() - centre.x(), centre.y() - from.y());
  const Eigen::Vector2f b(to.x() - centre.x(), centre.y() - to.y());
  if (a.squaredNorm() == 0.0f || b.squaredNorm() == 0.0f) return 0.0f;
  return std::atan2(a.x() * b.y() - a.y() * b.x(), a.dot(b));
}

float worldAngle(float angle, const Eigen::Vector3f& axis, const Eigen::Vector3f& forward) {
  return axis.dot(forward) < 0.0f ? angle : -angle;
}

float screenScale(const Eigen::Vector2f& centre, const Eigen::Vector2f& from, const Eigen::Vector2f& to) {
  const float r0 = (from - centre).norm();
  if (r0 < 1e-3f) return 1.0f;
  return std::max((to - centre).norm() / r0, 0.01f);
}

Eigen::Matrix3f transformAxes(const Rig& rig, const std::vector<Eigen::Affine3f>& globals, int index, TransformSpace space) {
  if (space == TransformSpace::Parent) return parentRotation(rig, globals, index);
  return nearestRotation(globals[std::size_t(index)].linear()) * handleBoneAxes(rig.handles[std::size_t(index)]);
}

LocalTransform translatedInWorld(const Rig& rig, const std::vector<Eigen::Affine3f>& globals, int index,
                                 const LocalTransform& local, const Eigen::Vector3f& worldDelta) {
  // X = P L and t enters L as a plain translation: a world move d is P.linear^-1 d in t.
  const int parent = rig.handles[std::size_t(index)].parent;
  LocalTransform out = local;
  if (parent < 0) {
    out.translation += worldDelta;
  } else {
    const Eigen::Matrix3f linear = globals[std::size_t(parent)].linear();
    out.translation += linear.fullPivLu().solve(worldDelta);
  }
  return out;
}

LocalTransform rotatedInWorld(const Rig& rig, const std::vector<Eigen::Affine3f>& globals, int index, const LocalTransform& local,
                              const Eigen::Vector3f& worldAxis, float angle) {
  // Turning X about its pivot c = X p by W gives P^-1 T(c) W T(-c) P L = T(t + p) W' R S T(-p)
  // with W' = Rp^T W Rp (Rp the parent's rotation): the translation stays, R becomes W' R.
  const Eigen::Vector3f axis = parentRotation(rig, globals, index).transpose() * worldAxis.normalized();
  LocalTransform out = local;
  out.rotation = (Eigen::Quaternionf(Eigen::AngleAxisf(angle, axis)) * local.rotation).normalized();
  return out;
}

LocalTransform scaledBy(const LocalTransform& local, const Eigen::Vector2f& factors) {
  LocalTransform out = local;
  out.scale = local.scale.cwiseProduct(factors).cwiseMax(Eigen::Vector2f::Constant(0.01f));
  return out;
}

std::vector<int> topmostHandles(const Rig& rig, const std::vector<int>& selection) {
  std::vector<int> result;
  for (int h : selection) {
    bool covered = false;
    for (int p = rig.handles[std::size_t(h)].parent; p >= 0 && !covered; p = rig.handles[std::size_t(p)].parent) {
      covered = std::find(selection.begin(), selection.end(), p) != selection.end();
    }
    if (!covered && std::find(result.begin(), result.end(), h) == result.end()) result.push_back(h);
  }
  return result;
}

}  // namespace posemls::ui
