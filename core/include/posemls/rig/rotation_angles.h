#pragma once
// Rotations as three angles, for people: the Properties dock and the graph editor show a
// handle's rotation as Euler angles in a chosen order, continuous while it changes.

#include <Eigen/Geometry>
#include <optional>
#include <string_view>

namespace posemls {

/// The order the three rotations apply in, as Blender names it: XYZ turns about X first,
/// then Y, then Z (all about the parent frame's fixed axes), so R = Rz * Ry * Rx.
enum class RotationOrder { XYZ, XZY, YXZ, YZX, ZXY, ZYX };

/// "XYZ", ..., "ZYX".
const char* rotationOrderName(RotationOrder order);
/// The order named `name` (upper case, as rotationOrderName writes it), or nothing.
std::optional<RotationOrder> rotationOrderFromName(std::string_view name);

/// The rotation turning by `degrees.x()` about X, `.y()` about Y and `.z()` about Z, in
/// `order`. The angles are stored by axis, whatever the order.
Eigen::Quaterniond rotationFromAngles(const Eigen::Vector3d& degrees, RotationOrder order);

/// Angles (degrees, by axis) with rotationFromAngles(result, order) == q. Of the many such
/// triples (each angle +-360, and the second solution of every Euler decomposition) the
/// one nearest `near` is returned, so a rotation that changes a little reads as angles
/// that change a little (pass the previous reading); the default reads small rotations
/// as small numbers.
Eigen::Vector3d anglesFromRotation(const Eigen::Quaterniond& q, RotationOrder order,
                                   const Eigen::Vector3d& near = Eigen::Vector3d::Zero());

}  // namespace posemls
