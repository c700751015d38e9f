#include "posemls/rig/rotation_angles.h"
#include "posemls/base/enum_names.h"

#include <array>
#include <cmath>
#include <limits>
#include <numbers>

namespace posemls {

namespace {

constexpr double kDegrees = 180.0 / std::numbers::pi;

/// The axes in the order they apply: XYZ -> {0, 1, 2}.
std::array<int, 3> axesOf(RotationOrder order) {
  switch (order) {
    case RotationOrder::XYZ: return {0, 1, 2};
    case RotationOrder::XZY: return {0, 2, 1};
    case RotationOrder::YXZ: return {1, 0, 2};
    case RotationOrder::YZX: return {1, 2, 0};
    case RotationOrder::ZXY: return {2, 0, 1};
    case RotationOrder::ZYX: return {2, 1, 0};
  }
  return {0, 1, 2};
}

/// `angle` + 360 k for the k that brings it nearest `target` (degrees).
double nearestTurn(double angle, double target) { return angle + 360.0 * std::round((target - angle) / 360.0); }

bool sameRotation(const Eigen::Quaterniond& a, const Eigen::Quaterniond& b) {
  return std::abs(std::abs(a.normalized().dot(b.normalized())) - 1.0) < 1e-9;
}

}  // namespace

namespace {
constexpr EnumName<RotationOrder> kRotationOrderNames[] = {{RotationOrder::XYZ, "XYZ"}, {RotationOrder::XZY, "XZY"},
                                                           {RotationOrder::YXZ, "YXZ"}, {RotationOrder::YZX, "YZX"},
                                                           {RotationOrder::ZXY, "ZXY"}, {RotationOrder::ZYX, "ZYX"}};
}  // namespace

const char* rotationOrderName(RotationOrder order) { return enumName(kRotationOrderNames, order); }

std::optional<RotationOrder> rotationOrderFromName(std::string_view name) { return enumFromName(kRotationOrderNames, name); }

Eigen::Quaterniond rotationFromAngles(const Eigen::Vector3d& degrees, RotationOrder order) {
  Eigen::Quaterniond q = Eigen::Quaterniond::Identity();
  for (int axis : axesOf(order)) {  // each later turn applies on the left
    q = Eigen::Quaterniond(Eigen::AngleAxisd(degrees[axis] / kDegrees, Eigen::Vector3d::Unit(axis))) * q;
  }
  return q.normalized();
}

Eigen::Vector3d anglesFromRotation(const Eigen::Quaterniond& q, RotationOrder order, const Eigen::Vector3d& near) {
  const std::array<int, 3> axes = axesOf(order);
  // Eigen decomposes R = R_a0 * R_a1 * R_a2; ours is R = R_last * R_middle * R_first.
  const Eigen::Vector3d e = q.normalized().toRotationMatrix().eulerAngles(axes[2], axes[1], axes[0]) * kDegrees;
  Eigen::Vector3d base;
  base[axes[2]] = e[0];
  base[axes[1]] = e[1];
  base[axes[0]] = e[2];
  // The second decomposition: the outer angles turned by 180, the middle one reflected.
  // Which sign the reflection takes depends on the order's parity: try both, keep what
  // reproduces q.
  std::array<Eigen::Vector3d, 3> candidates = {base, base, base};
  for (int s = 0; s < 2; ++s) {
    Eigen::Vector3d& c = candidates[std::size_t(s + 1)];
    c[axes[0]] += 180.0;
    c[axes[2]] += 180.0;
    c[axes[1]] = (s == 0 ? 180.0 : -180.0) - base[axes[1]];
  }
  Eigen::Vector3d best = base;
  double bestDistance = std::numeric_limits<double>::infinity();
  for (Eigen::Vector3d candidate : candidates) {
    if (!sameRotation(rotationFromAngles(candidate, order), q)) continue;
    // Gimbal lock (the middle angle at +-90): only the sum or the difference of the outer
    // angles is fixed. Split it as near `near` as the constraint allows.
    for (double sign : {1.0, -1.0}) {
      Eigen::Vector3d moved = candidate;
      moved[axes[0]] += 1.0;
      moved[axes[2]] += sign;
      if (!sameRotation(rotationFromAngles(moved, order), q)) continue;
      const double t = 0.5 * ((near[axes[0]] - candidate[axes[0]]) + sign * (near[axes[2]] - candidate[axes[2]]));
      candidate[axes[0]] += t;
      candidate[axes[2]] += sign * t;
      break;
    }
    Eigen::Vector3d shifted;
    for (int i = 0; i < 3; ++i) shifted[i] = nearestTurn(candidate[i], near[i]);
    const double distance = (shifted - near).squaredNorm();
    if (distance < bestDistance) {
      bestDistance = distance;
      best = shifted;
    }
  }
  return best;
}

}  // namespace posemls
