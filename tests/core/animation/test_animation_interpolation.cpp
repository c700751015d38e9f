// Channel interpolation: constant, linear (slerp the short way), auto-clamped bezier and
// the quaternion spline: hitting keys, clamping, flatness at extrema and smoothness.

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <vector>

#include "animation_fixtures.h"
#include "posemls/animation/animation.h"

namespace posemls {
namespace {

using namespace test::animation_fixtures;

using Eigen::AngleAxisf;
using Eigen::Quaternionf;
using Eigen::Vector2f;
using Eigen::Vector3f;

/// The rotation angle between two unit quaternions (sign-blind).
float angleBetween(const Quaternionf& a, const Quaternionf& b) {
  return 2.0f * std::acos(std::min(1.0f, std::abs(a.coeffs().dot(b.coeffs()))));
}

TEST(Interp, EveryModeHitsItsKeysExactly) {
  for (Interpolation mode : {Interpolation::Constant, Interpolation::Linear, Interpolation::Bezier}) {
    const Clip clip = clipWith(mode);
    const HandleTrack& track = clip.tracks.at("upper");
    for (std::size_t i = 0; i < track.translation.size(); ++i) {
      const LocalTransform l = sampleTrack(track, track.translation[i].frame);
      EXPECT_EQ(l.translation, track.translation[i].value) << interpolationName(mode) << " key " << i;
      EXPECT_EQ(l.scale, track.scale[i].value) << interpolationName(mode) << " key " << i;
      EXPECT_TRUE(sameRotationExactly(l.rotation, track.rotation[i].value)) << interpolationName(mode) << " key " << i;
    }
  }
}

TEST(Interp, ConstantHoldsTheLeftKey) {
  const Clip clip = clipWith(Interpolation::Constant);
  const HandleTrack& track = clip.tracks.at("upper");
  for (double frame : {0.5, 5.0, 7.4999}) {
    const LocalTransform l = sampleTrack(track, frame);
    EXPECT_EQ(l.translation, track.translation[0].value);
    EXPECT_EQ(l.scale, track.scale[0].value);
    EXPECT_TRUE(sameRotationExactly(l.rotation, track.rotation[0].value));
  }
  EXPECT_EQ(sampleTrack(track, 25.0).translation, track.translation[2].value);
}

TEST(Interp, LinearMidpoint) {
  Clip clip;
  insertKey(clip, "a", TranslationKey{10, Vector3f(0, 2, -4), Interpolation::Linear});
  insertKey(clip, "a", TranslationKey{20, Vector3f(2, 4, 4), Interpolation::Linear});
  insertKey(clip, "a", ScaleKey{10, Vector2f(1, 2), Interpolation::Linear});
  insertKey(clip, "a", ScaleKey{20, Vector2f(2, 4), Interpolation::Linear});
  insertKey(clip, "a", RotationKey{10, aboutZ(0.2f), Interpolation::Linear});
  insertKey(clip, "a", RotationKey{20, aboutZ(1.0f), Interpolation::Linear});
  const LocalTransform mid = sampleTrack(clip.tracks.at("a"), 15);
  EXPECT_TRUE(mid.translation.isApprox(Vector3f(1, 3, 0), 1e-6f));
  EXPECT_TRUE(mid.scale.isApprox(Vector2f(1.5f, 3), 1e-6f));
  EXPECT_NEAR(angleBetween(mid.rotation, aboutZ(0.6f)), 0.0f, 1e-3f);
  // A quarter of the way, not eased.
  EXPECT_NEAR(sampleTrack(clip.tracks.at("a"), 12.5).translation.x(), 0.5f, 1e-6f);
  EXPECT_NEAR(angleBetween(sampleTrack(clip.tracks.at("a"), 12.5).rotation, aboutZ(0.4f)), 0.0f, 1e-3f);
}

TEST(Interp, SlerpTakesTheShortWay) {
  // The second key is stored as -q: the same rotation, in the other hemisphere.
  Clip clip;
  insertKey(clip, "a", RotationKey{0, Quaternionf::Identity(), Interpolation::Linear});
  insertKey(clip, "a", RotationKey{10, Quaternionf(-aboutZ(0.4f).coeffs()), Interpolation::Linear});
  for (double frame = 0; frame <= 10; frame += 0.5) {
    const Quaternionf q = sampleTrack(clip.tracks.at("a"), frame).rotation;
    EXPECT_NEAR(angleBetween(q, aboutZ(0.04f * static_cast<float>(frame))), 0.0f, 1e-3f) << frame;
  }
  // The same under bezier.
  setInterpolation(clip, allKeys(clip), Interpolation::Bezier);
  EXPECT_LT(angleBetween(sampleTrack(clip.tracks.at("a"), 5).rotation, aboutZ(0.2f)), 1e-3f);
}

TEST(Interp, BezierWithFlatEndsEasesLinearTime) {
  // Two keys: both handles flat at 1/3 of the interval, so x(u) = frame is linear and the
  // value is the ease 3u^2 - 2u^3 (Blender's default curve between two keys).
  Clip clip;
  insertKey(clip, "a", TranslationKey{4, Vector3f(1, 0, -1)});
  insertKey(clip, "a", TranslationKey{14, Vector3f(3, 0, 1)});
  for (double frame = 4; frame <= 14; frame += 0.25) {
    const double u = (frame - 4) / 10;
    const double ease = u * u * (3 - 2 * u);
    const Vector3f v = sampleTrack(clip.tracks.at("a"), frame).translation;
    EXPECT_NEAR(v.x(), 1 + 2 * ease, 1e-6) << frame;
    EXPECT_NEAR(v.z(), -1 + 2 * ease, 1e-6) << frame;
    EXPECT_EQ(v.y(), 0.0f);
  }
}

TEST(Interp, BezierStaysWithinTheClampedRangeBetweenKeys) {
  for (std::uint32_t seed = 1; seed <= 20; ++seed) {
    const Clip clip = clipWith(Interpolation::Bezier, seed);
    const auto& keys = clip.tracks.at("upper").translation;
    for (std::size_t i = 0; i + 1 < keys.size(); ++i) {
      const Vector3f lo = keys[i].value.cwiseMin(keys[i + 1].value);
      const Vector3f hi = keys[i].value.cwiseMax(keys[i + 1].value);
      for (int s = 0; s <= 200; ++s) {
        const double frame = keys[i].frame + (keys[i + 1].frame - keys[i].frame) * s / 200.0;
        const Vector3f v = sampleChannel(keys, frame);
        EXPECT_TRUE((v.array() >= lo.array()).all() && (v.array() <= hi.array()).all())
            << "seed " << seed << " segment " << i << " frame " << frame;
      }
    }
  }
}

TEST(Interp, BezierClampsATangentThatWouldOvershoot) {
  // 0 -> 10 -> 10.1: the mean slope at the middle key would carry the second segment far
  // past 10.1; clamped, it stays within [10, 10.1] and stays smooth at the key.
  std::vector<TranslationKey> keys = {{0, Vector3f(0, 0, 0)}, {10, Vector3f(10, 0, 0)}, {20, Vector3f(10.1f, 0, 0)}};
  float highest = 0.0f;
  for (double frame = 10; frame <= 20; frame += 0.01) highest = std::max(highest, sampleChannel(keys, frame).x());
  EXPECT_LE(highest, 10.1f);
  // Second-order one-sided differences: the left segment bends hard into the key.
  const double d = 1e-2;
  auto x = [&](double frame) { return static_cast<double>(sampleChannel(keys, frame).x()); };
  const double left = (3 * x(10) - 4 * x(10 - d) + x(10 - 2 * d)) / (2 * d);
  const double right = (-3 * x(10) + 4 * x(10 + d) - x(10 + 2 * d)) / (2 * d);
  EXPECT_NEAR(left, right, 2e-3);      // C1 at the key: both sides share the clamped tangent
  EXPECT_NEAR(right, 3 * 0.01, 2e-3);  // 3x the smaller secant slope (0.1 / 10), not the mean 0.505
}

TEST(Interp, BezierIsFlatAtExtremaAndEnds) {
  // x: a maximum at frame 10; y: monotone, so smooth and not flat at frame 10.
  std::vector<TranslationKey> keys = {{0, Vector3f(0, 0, 0)}, {10, Vector3f(2, 1, 0)}, {25, Vector3f(-1, 3, 0)}};
  const double d = 1e-3;
  auto slope = [&](double at, int c) { return (sampleChannel(keys, at + d)[c] - sampleChannel(keys, at - d)[c]) / (2 * d); };
  auto oneSided = [&](double at, double step, int c) {
    return (sampleChannel(keys, at + step)[c] - sampleChannel(keys, at)[c]) / step;
  };
  EXPECT_NEAR(slope(10, 0), 0.0, 1e-3);                        // the extremum
  EXPECT_NEAR(oneSided(0, d, 0), 0.0, 1e-3);                   // the first key
  EXPECT_NEAR(oneSided(25, -d, 1), 0.0, 1e-3);                 // the last key
  EXPECT_GT(slope(10, 1), 0.05);                               // not an extremum: the mean of 0.1 and 0.133
  EXPECT_NEAR(oneSided(10, -d, 1), oneSided(10, d, 1), 1e-3);  // and C1 there
  // Nothing above the peak.
  for (double frame = 0; frame <= 25; frame += 0.05) EXPECT_LE(sampleChannel(keys, frame).x(), 2.0f);
}

TEST(Interp, RotationSplineIsContinuousAndUnitLength) {
  for (std::uint32_t seed = 1; seed <= 10; ++seed) {
    Clip clip = clipWith(Interpolation::Bezier, seed);
    const auto& keys = clip.tracks.at("upper").rotation;
    Quaternionf previous = sampleChannel(keys, -1.0);
    const double step = 0.01;
    for (double frame = -1.0; frame <= 33.0; frame += step) {
      const Quaternionf q = sampleChannel(keys, frame);
      EXPECT_NEAR(q.norm(), 1.0f, 1e-5f) << frame;
      // No jumps, as rotations and as 4-vectors (samples are sign-aligned).
      EXPECT_LT(angleBetween(q, previous), 0.02f) << "seed " << seed << " frame " << frame;
      EXPECT_LT((q.coeffs() - previous.coeffs()).norm(), 0.01f) << "seed " << seed << " frame " << frame;
      previous = q;
    }
  }
}

TEST(Interp, RotationSplineIsSmoothAtKeys) {
  // The body-frame angular velocity is the same on both sides of an interior key (C1).
  // Keys turning on about a slowly swinging axis, at uneven frames, so no key is flat.
  std::vector<RotationKey> keys;
  Quaternionf q = Quaternionf::Identity();
  for (double frame : {0.0, 8.0, 20.0, 26.0, 40.0}) {
    keys.push_back({frame, q});
    q = q * Quaternionf(AngleAxisf(0.4f, Vector3f(1, 0.3f * static_cast<float>(keys.size()), 0.1f).normalized()));
  }
  auto velocity = [&](double from, double to) {
    // AngleAxis of a quaternion takes the short way (angle in [0, pi]).
    const Eigen::AngleAxisd step(
        (sampleChannel(keys, from).cast<double>().conjugate() * sampleChannel(keys, to).cast<double>()).normalized());
    return Eigen::Vector3d(step.axis() * step.angle() / (to - from));
  };
  const double d = 1e-3;
  for (std::size_t i = 1; i + 1 < keys.size(); ++i) {
    const double k = keys[i].frame;
    const Eigen::Vector3d left = velocity(k - d, k);
    const Eigen::Vector3d right = velocity(k, k + d);
    EXPECT_GT(left.norm(), 1e-3) << "key " << i << " is flat: pick another seed";
    EXPECT_LT((left - right).norm(), 5e-4) << "key " << i << ": " << left.transpose() << " vs " << right.transpose();
  }
}

TEST(Interp, RotationSplineOfTwoKeysIsSlerpEasedLikeTheVectorChannels) {
  const Quaternionf q0 = aboutZ(0.3f) * Quaternionf(AngleAxisf(0.5f, Vector3f::UnitX()));
  const Quaternionf q1 = Quaternionf(AngleAxisf(1.1f, Vector3f(1, 2, 3).normalized()));
  std::vector<RotationKey> keys = {{0, q0}, {12, q1}};
  for (double frame = 0; frame <= 12; frame += 0.5) {
    const double u = frame / 12;
    const float ease = static_cast<float>(u * u * (3 - 2 * u));
    EXPECT_LT(angleBetween(sampleChannel(keys, frame), q0.slerp(ease, q1)), 1e-3f) << frame;
  }
}

TEST(Interp, RotationSplineStaysBetweenKeysAboutOneAxisAndIsFlatAtReversals) {
  // Angles about z: 0, 0.5, 0.55, -0.3 at uneven frames. Between two keys the angle stays
  // between theirs (the clamp), and the reversal at 0.55 is flat.
  const std::vector<float> angles = {0.0f, 0.5f, 0.55f, -0.3f};
  const std::vector<double> frames = {0, 10, 30, 36};
  std::vector<RotationKey> keys;
  for (std::size_t i = 0; i < angles.size(); ++i) keys.push_back({frames[i], aboutZ(angles[i])});
  auto angleAt = [&](double frame) {
    const Quaternionf q = sampleChannel(keys, frame);
    return 2.0f * std::atan2(q.z(), q.w());
  };
  for (std::size_t i = 0; i + 1 < keys.size(); ++i)
    for (double frame = frames[i]; frame <= frames[i + 1]; frame += 0.05) {
      const float a = angleAt(frame);
      EXPECT_GE(a, std::min(angles[i], angles[i + 1]) - 1e-5f) << frame;
      EXPECT_LE(a, std::max(angles[i], angles[i + 1]) + 1e-5f) << frame;
    }
  const double d = 1e-3;
  EXPECT_NEAR((angleAt(30 + d) - angleAt(30 - d)) / (2 * d), 0.0, 1e-3);
  EXPECT_GT((angleAt(10 + d) - angleAt(10 - d)) / (2 * d), 0.0);
}

TEST(Interp, MixedModesUseTheLeftKeysInterpolation) {
  Clip clip;
  insertKey(clip, "a", TranslationKey{0, Vector3f(0, 0, 0), Interpolation::Constant});
  insertKey(clip, "a", TranslationKey{10, Vector3f(1, 0, 0), Interpolation::Linear});
  insertKey(clip, "a", TranslationKey{20, Vector3f(3, 0, 0), Interpolation::Bezier});
  const auto& keys = clip.tracks.at("a").translation;
  EXPECT_EQ(sampleChannel(keys, 9.9).x(), 0.0f);
  EXPECT_NEAR(sampleChannel(keys, 15).x(), 2.0f, 1e-6f);
  EXPECT_EQ(sampleChannel(keys, 25).x(), 3.0f);
}

}  // namespace
}  // namespace posemls
