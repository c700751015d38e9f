#pragma once
// Which coordinate axis points up in a mesh (+Y for glTF and the templates, +Z for many
// scans and CAD exports), guessed from its shape, and the rotation that makes it +Y.

#include <Eigen/Core>
#include <array>
#include <optional>
#include <string>

#include "posemls/mesh/mesh.h"

namespace posemls {

enum class UpAxis { PosX, NegX, PosY, NegY, PosZ, NegZ };

/// "+x", "-x", "+y", "-y", "+z", "-z".
const char* upAxisName(UpAxis axis);
/// Reads "+y", "y", "-Z", ... (case-insensitive; no sign means +); nullopt otherwise.
std::optional<UpAxis> parseUpAxis(const std::string& text);
/// The unit vector of the axis.
Eigen::Vector3f upVector(UpAxis axis);
/// The proper rotation taking `axis` onto +Y by a quarter or half turn about a coordinate
/// axis (+Z up: -90 degrees about X, so +Z -> +Y and +Y -> -Z; -Y: half a turn about X).
Eigen::Matrix3f rotationToYUp(UpAxis axis);

struct UpAxisGuess {
  UpAxis axis = UpAxis::PosY;
  /// Score of each direction, in UpAxis order: the share of the surface's area lying
  /// in the bottom 3% of the extent along it plus the share there facing along it (within
  /// 37 degrees), so a sheet of soles, hooves or a cut-flat base at the bottom wins.
  std::array<float, 6> scores{};
  /// (best - runner-up) / best: 0 when two directions tie.
  float confidence = 0.0f;
};

/// Guesses the up axis of an object standing on the ground from where its flat "ground"
/// side is (see UpAxisGuess::scores). +Y wins ties within 10% (the glTF and template
/// convention), and an empty or flat mesh gives +Y with confidence 0. O(F), about 10 ms per
/// million triangles. A character's up comes from its structure first
/// (shape/character_axes.h): this is the fallback where no feet stand on a ground.
UpAxisGuess flatSideUpAxis(const Mesh& mesh);

}  // namespace posemls
