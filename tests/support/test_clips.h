#pragma once
// Animations for tests and benchmarks: every handle of a rig swinging through a cycle.

#include <Eigen/Geometry>
#include <cmath>
#include <numbers>
#include <random>
#include <string>

#include "posemls/animation/animation.h"
#include "posemls/rig/rig.h"

namespace posemls::test {

/// A clip of `frames` frames at 30 fps in which every handle rotates back and forth
/// about a random axis (up to `maxDegrees`, random phase, one or two cycles), keyed
/// every `keyEvery` frames with bezier interpolation. Deterministic for a seed.
inline Clip swingClip(const Rig& rig, int frames, unsigned seed, float maxDegrees = 35.0f, int keyEvery = 10) {
  Clip clip;
  clip.name = "swing";
  clip.startFrame = 0.0;
  clip.endFrame = double(frames - 1);
  std::mt19937 random(seed);
  std::uniform_real_distribution<float> unit(-1.0f, 1.0f);
  for (const auto& handle : rig.handles) {
    const Eigen::Vector3f axis = Eigen::Vector3f(unit(random), unit(random), unit(random)).normalized();
    const float amplitude = maxDegrees * (0.4f + 0.6f * std::abs(unit(random))) * std::numbers::pi_v<float> / 180.0f;
    const float phase = std::numbers::pi_v<float> * unit(random);
    const float cycles = unit(random) > 0.0f ? 1.0f : 2.0f;
    for (int f = 0; f < frames; f += keyEvery) {
      const float t = float(f) / float(frames - 1);
      const float angle = amplitude * std::sin(2.0f * std::numbers::pi_v<float> * cycles * t + phase);
      insertKey(clip, handle.name, RotationKey{double(f), Eigen::Quaternionf(Eigen::AngleAxisf(angle, axis))});
    }
  }
  return clip;
}

}  // namespace posemls::test
