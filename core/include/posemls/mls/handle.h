#pragma once
// Handles in their rest state: point handles and ellipsoidal handles ("bones").

#include <Eigen/Core>
#include <cmath>
#include <optional>
#include <string>

namespace posemls {

enum class HandleType { Point, Ellipsoid };

/// One handle of a rig, in rest coordinates.
/// A point handle sits at `head` (== `tail`) and `radius` is its drawn sphere.
/// An ellipsoid has focal points `head` and `tail` and `radius` across the bone: the
/// drawn ellipsoid is the confocal one with minor semi-axis `radius`.
struct Handle {
  std::string name;
  HandleType type = HandleType::Point;
  Eigen::Vector3f head = Eigen::Vector3f::Zero();  ///< point: its position
  Eigen::Vector3f tail = Eigen::Vector3f::Zero();  ///< point: equal to head
  float radius = 0.05f;                            ///< > 0, in mesh units
  int parent = -1;                                 ///< index into Rig::handles, -1 for a root

  /// Scales the distance the weights fall off over (1 = the handle's own size).
  float influence = 1.0f;
  /// This handle's own falloff exponent; unset uses the deformer's alpha.
  std::optional<float> alpha;

  /// The handle's counterpart on the other side of the rig's symmetry plane, by name.
  /// Empty: found from the name's side suffix ("hand.L" <-> "hand.R", see mirroredName()).
  std::string mirror;
  /// Display colour, each channel in [0, 1]; unset: the colour of its side (sideColor()).
  std::optional<Eigen::Vector3f> color;

  /// Half the focal distance, c = |tail - head| / 2 (0 for a point).
  float halfLength() const { return 0.5f * (tail - head).norm(); }
  /// The drawn ellipsoid's semi-major axis l = sqrt(c^2 + r^2) (the radius for a point).
  float semiMajor() const {
    const float c = halfLength();
    return std::sqrt(c * c + radius * radius);
  }
  /// The point the handle rotates and scales about: the head (a point's position).
  const Eigen::Vector3f& pivot() const { return head; }
};

}  // namespace posemls
