#include "posemls/shape/character_axes.h"

#include <Eigen/Geometry>
#include <cmath>

namespace posemls {

UpAxis nearestAxis(const Eigen::Vector3f& direction) {
  int axis = 0;
  direction.cwiseAbs().maxCoeff(&axis);
  const bool negative = direction[axis] < 0.0f;
  return static_cast<UpAxis>(2 * axis + (negative ? 1 : 0));
}

CharacterAxes characterAxes(const Mesh& mesh, const ShapeAnalysis& shape) {
  CharacterAxes axes;
  if (shape.problem.empty() && shape.frame.groundTips >= 2) {
    axes.fromStructure = true;
    axes.up = nearestAxis(shape.frame.up);
    // How near the axis the structure's up is counts too: a frame halfway between two
    // axes does not say which one the file means.
    const float alignment = std::abs(shape.frame.up.dot(upVector(axes.up)));
    axes.upConfidence = shape.frame.upConfidence * std::clamp((alignment - 0.7f) / 0.3f, 0.0f, 1.0f);
    // Forward: the nearest axis perpendicular to up.
    Eigen::Vector3f forward = shape.frame.forward - shape.frame.forward.dot(upVector(axes.up)) * upVector(axes.up);
    if (forward.norm() < 1e-6f) forward = upVector(axes.up).unitOrthogonal();
    axes.forward = nearestAxis(forward);
    axes.forwardConfidence = shape.frame.forwardConfidence;
    return axes;
  }
  const UpAxisGuess flat = flatSideUpAxis(mesh);
  axes.up = flat.axis;
  axes.upConfidence = 0.5f * flat.confidence;
  axes.forward = nearestAxis(upVector(axes.up).unitOrthogonal());
  return axes;
}

CharacterAxes detectCharacterAxes(const Mesh& mesh) { return characterAxes(mesh, analyseShape(mesh)); }

}  // namespace posemls
