#include "viewport/camera.h"

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <numbers>

namespace posemls::ui {

namespace {

constexpr float kPi = std::numbers::pi_v<float>;
constexpr float kMaxPitch = 89.0f * kPi / 180.0f;
constexpr float kMinSceneRadius = 1e-6f;
// Frame leaves this much room round the box: the box fills 1 / kFrameMargin of the view.
constexpr float kFrameMargin = 1.12f;

float degrees(float d) { return d * kPi / 180.0f; }

}  // namespace

std::optional<ViewPreset> viewPresetFromName(std::string_view name) {
  if (name == "front") return ViewPreset::Front;
  if (name == "side") return ViewPreset::Side;
  if (name == "three-quarter") return ViewPreset::ThreeQuarter;
  return std::nullopt;
}

Eigen::Vector3f OrbitCamera::eye() const { return target_ - distance_ * forward(); }

Eigen::Vector3f OrbitCamera::forward() const {
  const float c = std::cos(pitch_);
  return -Eigen::Vector3f(std::sin(yaw_) * c, std::sin(pitch_), std::cos(yaw_) * c);
}

Eigen::Vector3f OrbitCamera::right() const { return {std::cos(yaw_), 0.0f, -std::sin(yaw_)}; }

Eigen::Vector3f OrbitCamera::up() const { return right().cross(forward()); }

Eigen::Matrix4f OrbitCamera::viewMatrix() const {
  const Eigen::Vector3f r = right(), u = up(), f = forward(), e = eye();
  Eigen::Matrix4f view = Eigen::Matrix4f::Identity();
  view.block<1, 3>(0, 0) = r.transpose();
  view.block<1, 3>(1, 0) = u.transpose();
  view.block<1, 3>(2, 0) = -f.transpose();
  view(0, 3) = -r.dot(e);
  view(1, 3) = -u.dot(e);
  view(2, 3) = f.dot(e);
  return view;
}

float OrbitCamera::nearPlane() const { return std::max(distance_ * 0.01f, sceneRadius_ * 1e-3f); }

float OrbitCamera::farPlane() const { return distance_ + sceneRadius_ * kGroundExtent * 1.5f; }

Eigen::Matrix4f OrbitCamera::projectionMatrix(float aspect) const {
  const float n = nearPlane(), f = farPlane();
  const float t = 1.0f / std::tan(0.5f * fovY_);
  Eigen::Matrix4f p = Eigen::Matrix4f::Zero();
  p(0, 0) = t / std::max(aspect, 1e-6f);
  p(1, 1) = t;
  p(2, 2) = (f + n) / (n - f);
  p(2, 3) = 2.0f * f * n / (n - f);
  p(3, 2) = -1.0f;
  return p;
}

void OrbitCamera::setDistance(float distance) { distance_ = std::max(distance, sceneRadius_ * 1e-3f); }

void OrbitCamera::setAngles(float yaw, float pitch) {
  yaw_ = std::remainder(yaw, 2.0f * kPi);
  pitch_ = std::clamp(pitch, -kMaxPitch, kMaxPitch);
}

void OrbitCamera::setSceneRadius(float radius) {
  sceneRadius_ = std::isfinite(radius) ? std::max(radius, kMinSceneRadius) : 1.0f;
}

void OrbitCamera::orbit(float deltaYaw, float deltaPitch) { setAngles(yaw_ + deltaYaw, pitch_ + deltaPitch); }

void OrbitCamera::pan(float dxPixels, float dyPixels, float viewportHeight) {
  const float worldPerPixel = 2.0f * distance_ * std::tan(0.5f * fovY_) / std::max(viewportHeight, 1.0f);
  // Dragging right moves the scene right, so the camera moves left; screen y points down.
  target_ += worldPerPixel * (-dxPixels * right() + dyPixels * up());
}

void OrbitCamera::zoom(float factor, const Eigen::Vector2f& ndc, float aspect) {
  if (!(factor > 0.0f) || !std::isfinite(factor)) return;
  const float newDistance = std::max(distance_ * factor, sceneRadius_ * 1e-3f);
  const float s = newDistance / distance_;
  // The point under the cursor on the plane through the target facing the camera; that
  // plane's visible extent scales with the distance, so scaling round it keeps it still.
  const float halfHeight = distance_ * std::tan(0.5f * fovY_);
  const Eigen::Vector3f anchor = target_ + right() * (ndc.x() * halfHeight * aspect) + up() * (ndc.y() * halfHeight);
  target_ = anchor + (target_ - anchor) * s;
  distance_ = newDistance;
}

void OrbitCamera::frame(const BoundingBox& box, float aspect) {
  if (!(box.min.array() <= box.max.array()).all()) return;
  const float radius = 0.5f * box.diagonal();
  setSceneRadius(radius);
  target_ = box.center();
  const float tanY = std::tan(0.5f * fovY_) / kFrameMargin;
  const float tanX = tanY * std::max(aspect, 1e-6f);
  const Eigen::Vector3f r = right(), u = up(), f = forward();
  // Each corner c needs |x| <= (d + z) tan for its offsets x, y across the view and z in
  // depth from the target; the smallest d meeting all of them frames the box tightly.
  float needed = sceneRadius_ * 1.05f;  // and the eye stays outside the bounding sphere
  for (int i = 0; i < 8; ++i) {
    const Eigen::Vector3f corner((i & 1) ? box.max.x() : box.min.x(), (i & 2) ? box.max.y() : box.min.y(),
                                 (i & 4) ? box.max.z() : box.min.z());
    const Eigen::Vector3f offset = corner - target_;
    const float x = std::abs(offset.dot(r)), y = std::abs(offset.dot(u)), z = offset.dot(f);
    needed = std::max({needed, x / tanX - z, y / tanY - z});
  }
  distance_ = needed;
}

void OrbitCamera::setView(ViewPreset preset, const Eigen::Vector3f& forward) {
  // Yaw 0 puts the eye on +Z; the character's face is toward `forward`.
  const float facing = std::hypot(forward.x(), forward.z()) > 1e-6f ? std::atan2(forward.x(), forward.z()) : 0.0f;
  switch (preset) {
    case ViewPreset::Front: setAngles(facing, 0.0f); break;
    case ViewPreset::Side: setAngles(facing + degrees(90.0f), 0.0f); break;
    case ViewPreset::ThreeQuarter: setAngles(facing + degrees(35.0f), degrees(14.0f)); break;
  }
}

}  // namespace posemls::ui
