#pragma once
// Helpers the animation clip tests share: an exact rotation comparison, a two-bone arm rig,
// and a clip of four keys per channel.

#include <Eigen/Geometry>

#include <cstdint>
#include <random>

#include "posemls/animation/animation.h"
#include "posemls/rig/rig.h"

namespace posemls::test::animation_fixtures {

using Eigen::AngleAxisf;
using Eigen::Quaternionf;
using Eigen::Vector2f;
using Eigen::Vector3f;

inline Quaternionf aboutZ(float radians) { return Quaternionf(AngleAxisf(radians, Vector3f::UnitZ())); }

/// Equal as rotations: the same coefficients up to sign, exactly.
inline bool sameRotationExactly(const Quaternionf& a, const Quaternionf& b) {
  return a.coeffs() == b.coeffs() || a.coeffs() == -b.coeffs();
}

inline Quaternionf randomRotation(std::mt19937& rng, float maxAngle) {
  std::uniform_real_distribution<float> unit(-1.0f, 1.0f);
  Vector3f axis(unit(rng), unit(rng), unit(rng));
  if (axis.norm() < 1e-3f) axis = Vector3f::UnitY();
  return Quaternionf(AngleAxisf(maxAngle * unit(rng), axis.normalized()));
}

/// A two-bone arm: "upper" at the origin along x, "forearm" from x = 1, and an unrelated "tip".
inline Rig armRig() {
  Rig rig;
  rig.name = "arm";
  RigHandle upper;
  upper.name = "upper";
  upper.type = HandleType::Ellipsoid;
  upper.tail = Vector3f(1, 0, 0);
  RigHandle forearm = upper;
  forearm.name = "forearm";
  forearm.head = Vector3f(1, 0, 0);
  forearm.tail = Vector3f(2, 0, 0);
  forearm.parent = 0;
  RigHandle tip;
  tip.name = "tip";
  tip.head = tip.tail = Vector3f(2.5f, 0, 0);
  tip.parent = 1;
  rig.handles = {upper, forearm, tip};
  return rig;
}

/// Four keys per channel at uneven frames, every segment with `mode`.
inline Clip clipWith(Interpolation mode, std::uint32_t seed = 7) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<float> value(-2.0f, 2.0f);
  std::uniform_real_distribution<float> positive(0.5f, 2.0f);
  Clip clip;
  clip.name = "test";
  for (double frame : {0.0, 7.5, 20.0, 31.25}) {
    insertKey(clip, "upper", TranslationKey{frame, Vector3f(value(rng), value(rng), value(rng)), mode});
    insertKey(clip, "upper", RotationKey{frame, randomRotation(rng, 1.2f), mode});
    insertKey(clip, "upper", ScaleKey{frame, Vector2f(positive(rng), positive(rng)), mode});
  }
  return clip;
}

}  // namespace posemls::test::animation_fixtures
