#pragma once
// Handles in their rest state as the deformation sees them: point handles and
// ellipsoidal handles ("bones"), their shape and falloff. What only a rig has (the
// hierarchy, mirrors, colours) is RigHandle's (rig/rig.h), so mls needs no rig.

#include <Eigen/Core>
#include <cmath>
#include <optional>
#include <span>
#include <string>

namespace posemls {

enum class HandleType { Point, Ellipsoid };

/// One deformation handle, in rest coordinates.
/// A point handle sits at `head` (== `tail`) and `radius` is its drawn sphere.
/// An ellipsoid has focal points `head` and `tail` and `radius` across the bone: the
/// drawn ellipsoid is the confocal one with minor semi-axis `radius`.
struct Handle {
  std::string name;
  HandleType type = HandleType::Point;
  Eigen::Vector3f head = Eigen::Vector3f::Zero();  ///< point: its position
  Eigen::Vector3f tail = Eigen::Vector3f::Zero();  ///< point: equal to head
  float radius = 0.05f;                            ///< > 0, in mesh units

  /// Scales the distance the weights fall off over (1 = the handle's own size).
  float influence = 1.0f;
  /// This handle's own falloff exponent; unset uses the deformer's alpha.
  std::optional<float> alpha;

  /// Half the focal distance, c = |tail - head| / 2 (0 for a point).
  float halfLength() const { return 0.5f * (tail - head).norm(); }
  /// The drawn ellipsoid's semi-major axis l = sqrt(c^2 + r^2) (the radius for a point).
  float semiMajor() const {
    const float c = halfLength();
    return std::sqrt(c * c + radius * radius);
  }
  /// The point the handle rotates and scales about: the head (a point's position).
  const Eigen::Vector3f& pivot() const { return head; }

  /// Whether the weights of `other` are this handle's: the same shape and falloff (the
  /// name aside: renaming a handle keeps its weights).
  bool sameWeightsAs(const Handle& other) const {
    return type == other.type && head == other.head && tail == other.tail && radius == other.radius &&
           influence == other.influence && alpha == other.alpha;
  }
};

/// Most handles a deformer (and a rig: rig_limits.h) takes: tens are usual.
inline constexpr int kMaxHandles = 10000;

/// Whether two lists of handles have the same weights: the same length and each pair
/// sameWeightsAs.
bool sameWeightInputs(std::span<const Handle> a, std::span<const Handle> b);

/// Checks one handle's geometry (finite, radius > 0, a point's tail equal to its head) and
/// weight settings. Throws RigError whose message starts with `label` ("rig 'a': handle 3 'arm'").
void validateHandle(const Handle& handle, const std::string& label);

}  // namespace posemls
