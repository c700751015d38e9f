// Animation clips: interpolation (constant, linear, auto-clamped bezier, the quaternion
// spline), sampling (holds, looping, time), key edits, and FK of a sampled pose.

#include <gtest/gtest.h>

#include <cmath>
#include <functional>
#include <random>

#include "test_handles.h"
#include "posemls/animation.h"
#include "posemls/errors.h"

namespace posemls {
namespace {

using test::errorOf;

using Eigen::AngleAxisf;
using Eigen::Quaternionf;
using Eigen::Vector2f;
using Eigen::Vector3f;

constexpr float kPi = 3.14159265358979f;

Quaternionf aboutZ(float radians) { return Quaternionf(AngleAxisf(radians, Vector3f::UnitZ())); }

/// The rotation angle between two unit quaternions (sign-blind).
float angleBetween(const Quaternionf& a, const Quaternionf& b) {
  return 2.0f * std::acos(std::min(1.0f, std::abs(a.coeffs().dot(b.coeffs()))));
}

/// Equal as rotations: the same coefficients up to sign, exactly.
bool sameRotationExactly(const Quaternionf& a, const Quaternionf& b) {
  return a.coeffs() == b.coeffs() || a.coeffs() == -b.coeffs();
}

Quaternionf randomRotation(std::mt19937& rng, float maxAngle) {
  std::uniform_real_distribution<float> unit(-1.0f, 1.0f);
  Vector3f axis(unit(rng), unit(rng), unit(rng));
  if (axis.norm() < 1e-3f) axis = Vector3f::UnitY();
  return Quaternionf(AngleAxisf(maxAngle * unit(rng), axis.normalized()));
}

/// A two-bone arm: "upper" at the origin along x, "forearm" from x = 1, and an unrelated "tip".
Rig armRig() {
  Rig rig;
  rig.name = "arm";
  Handle upper;
  upper.name = "upper";
  upper.type = HandleType::Ellipsoid;
  upper.tail = Vector3f(1, 0, 0);
  Handle forearm = upper;
  forearm.name = "forearm";
  forearm.head = Vector3f(1, 0, 0);
  forearm.tail = Vector3f(2, 0, 0);
  forearm.parent = 0;
  Handle tip;
  tip.name = "tip";
  tip.head = tip.tail = Vector3f(2.5f, 0, 0);
  tip.parent = 1;
  rig.handles = {upper, forearm, tip};
  return rig;
}

/// Four keys per channel at uneven frames, every segment with `mode`.
Clip clipWith(Interpolation mode, std::uint32_t seed = 7) {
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

// ---- interpolation ------------------------------------------------------------------------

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
  auto slope = [&](double at, int c) {
    return (sampleChannel(keys, at + d)[c] - sampleChannel(keys, at - d)[c]) / (2 * d);
  };
  auto oneSided = [&](double at, double step, int c) {
    return (sampleChannel(keys, at + step)[c] - sampleChannel(keys, at)[c]) / step;
  };
  EXPECT_NEAR(slope(10, 0), 0.0, 1e-3);       // the extremum
  EXPECT_NEAR(oneSided(0, d, 0), 0.0, 1e-3);  // the first key
  EXPECT_NEAR(oneSided(25, -d, 1), 0.0, 1e-3);  // the last key
  EXPECT_GT(slope(10, 1), 0.05);              // not an extremum: the mean of 0.1 and 0.133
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

// ---- sampling a clip ---------------------------------------------------------------------

TEST(Clip, HoldsBeforeTheFirstAndAfterTheLastKey) {
  const Clip clip = clipWith(Interpolation::Bezier);
  const HandleTrack& track = clip.tracks.at("upper");
  for (double frame : {-100.0, -0.5, 0.0}) {
    EXPECT_EQ(sampleTrack(track, frame).translation, track.translation.front().value);
    EXPECT_TRUE(sameRotationExactly(sampleTrack(track, frame).rotation, track.rotation.front().value));
  }
  for (double frame : {31.25, 40.0, 1e6}) {
    EXPECT_EQ(sampleTrack(track, frame).scale, track.scale.back().value);
    EXPECT_TRUE(sameRotationExactly(sampleTrack(track, frame).rotation, track.rotation.back().value));
  }
}

TEST(Clip, HandlesWithoutATrackStayAtRest) {
  Clip clip = clipWith(Interpolation::Linear);
  insertKey(clip, "not-in-the-rig", TranslationKey{0, Vector3f(1, 1, 1)});
  const Rig rig = armRig();
  const Pose pose = sampleClip(clip, rig, 12.0);
  ASSERT_EQ(pose.locals.size(), 3u);
  EXPECT_FALSE(pose.locals[0].isIdentity());
  EXPECT_TRUE(pose.locals[1].isIdentity());
  EXPECT_TRUE(pose.locals[2].isIdentity());
  // A track with only a rotation leaves translation and scale at rest.
  Clip rotationOnly;
  insertKey(rotationOnly, "forearm", RotationKey{0, aboutZ(0.5f)});
  const LocalTransform l = sampleClip(rotationOnly, rig, 3).locals[1];
  EXPECT_EQ(l.translation, Vector3f::Zero());
  EXPECT_EQ(l.scale, Vector2f::Ones());
}

TEST(Clip, LoopingWrapsIntoTheRange) {
  Clip clip = clipWith(Interpolation::Bezier);
  clip.startFrame = 0;
  clip.endFrame = 20;
  const Rig rig = armRig();
  auto at = [&](double frame) { return sampleClip(clip, rig, frame).locals[0].translation; };
  clip.loop = false;
  EXPECT_EQ(at(25), sampleTrack(clip.tracks.at("upper"), 25).translation);  // no wrap
  clip.loop = true;
  EXPECT_EQ(at(25), at(5));
  EXPECT_EQ(at(-5), at(15));
  EXPECT_EQ(at(45.5), at(5.5));
  EXPECT_EQ(at(20), at(20));  // the end frame itself is inside
  EXPECT_DOUBLE_EQ(wrapFrame(clip, 40), 0.0);
  EXPECT_DOUBLE_EQ(wrapFrame(clip, -20), 0.0);
  clip.endFrame = clip.startFrame;
  EXPECT_DOUBLE_EQ(wrapFrame(clip, 7), clip.startFrame);
  EXPECT_DOUBLE_EQ(wrapFrame(clip, std::nan("")), clip.startFrame);
}

TEST(Clip, SampleAtTimeUsesFpsFromTheStart) {
  Clip clip = clipWith(Interpolation::Linear);
  clip.startFrame = 2;
  clip.fps = 24;
  const Rig rig = armRig();
  EXPECT_EQ(sampleClipAtTime(clip, rig, 0.5).locals[0].translation, sampleClip(clip, rig, 14).locals[0].translation);
  EXPECT_DOUBLE_EQ(clip.duration(), (60 - 2) / 24.0);
  // Deterministic: the same frame gives the same bits.
  EXPECT_EQ(sampleClip(clip, rig, 13.37).locals[0].rotation.coeffs(), sampleClip(clip, rig, 13.37).locals[0].rotation.coeffs());
}

TEST(Clip, SampledPoseDrivesForwardKinematics) {
  // Rotating the parent by 90 degrees about z at frame 10 carries its child and grandchild.
  Clip clip;
  clip.name = "raise";
  insertKey(clip, "upper", RotationKey{0, Quaternionf::Identity()});
  insertKey(clip, "upper", RotationKey{10, aboutZ(kPi / 2)});
  const Rig rig = armRig();
  const std::vector<PosedHandle> rest = poseRig(rig, sampleClip(clip, rig, 0));
  EXPECT_TRUE(rest[2].head.isApprox(Vector3f(2.5f, 0, 0), 1e-6f));
  const std::vector<PosedHandle> raised = poseRig(rig, sampleClip(clip, rig, 10));
  EXPECT_TRUE(raised[1].head.isApprox(Vector3f(0, 1, 0), 1e-5f));
  EXPECT_TRUE(raised[1].tail.isApprox(Vector3f(0, 2, 0), 1e-5f));
  EXPECT_TRUE(raised[2].head.isApprox(Vector3f(0, 2.5f, 0), 1e-5f));
  // Half way (eased: 45 degrees at the midpoint by symmetry).
  const std::vector<PosedHandle> half = poseRig(rig, sampleClip(clip, rig, 5));
  EXPECT_TRUE(half[2].head.isApprox(2.5f * Vector3f(std::sqrt(0.5f), std::sqrt(0.5f), 0), 1e-5f));
}

TEST(Clip, NonFiniteFrameSamplesTheStart) {
  Clip clip = clipWith(Interpolation::Bezier);
  clip.startFrame = 7.5;
  const Rig rig = armRig();
  const Pose pose = sampleClip(clip, rig, std::numeric_limits<double>::quiet_NaN());
  EXPECT_EQ(pose.locals[0].translation, clip.tracks.at("upper").translation[1].value);
  EXPECT_TRUE(pose.locals[0].translation.allFinite());
}

// ---- editing -----------------------------------------------------------------------------

std::vector<double> framesOf(const std::vector<TranslationKey>& keys) {
  std::vector<double> out;
  for (const auto& k : keys) out.push_back(k.frame);
  return out;
}

TEST(Clip, InsertKeepsKeysSortedAndReplacesTheSameFrame) {
  Clip clip;
  insertKey(clip, "a", TranslationKey{10, Vector3f(1, 0, 0)});
  insertKey(clip, "a", TranslationKey{0, Vector3f(0, 0, 0)});
  insertKey(clip, "a", TranslationKey{5.5, Vector3f(2, 0, 0)});
  insertKey(clip, "a", TranslationKey{10 + 5e-7, Vector3f(7, 0, 0), Interpolation::Linear});
  const auto& keys = clip.tracks.at("a").translation;
  EXPECT_EQ(framesOf(keys), (std::vector<double>{0, 5.5, 10 + 5e-7}));
  EXPECT_EQ(keys[2].value, Vector3f(7, 0, 0));
  EXPECT_EQ(keys[2].interpolation, Interpolation::Linear);
  // Rotations are normalised on insertion.
  insertKey(clip, "a", RotationKey{0, Quaternionf(2, 0, 0, 0)});
  EXPECT_EQ(clip.tracks.at("a").rotation[0].value.coeffs(), Quaternionf::Identity().coeffs());
  EXPECT_TRUE(hasKey(clip, {"a", Channel::Rotation, 0}));
  EXPECT_FALSE(hasKey(clip, {"a", Channel::Scale, 0}));
  EXPECT_EQ(clip.tracks.at("a").keyCount(Channel::Translation), 3u);
}

TEST(Clip, DeleteKeysRemovesThemAndEmptyTracks) {
  Clip clip = clipWith(Interpolation::Bezier);
  insertKey(clip, "b", ScaleKey{3, Vector2f(2, 2)});
  const std::size_t before = allKeys(clip).size();
  EXPECT_EQ(deleteKeys(clip, {{"upper", Channel::Translation, 7.5}, {"b", Channel::Scale, 3},
                              {"upper", Channel::Rotation, 99}, {"nobody", Channel::Scale, 0}}),
            2u);
  EXPECT_EQ(allKeys(clip).size(), before - 2);
  EXPECT_FALSE(clip.tracks.contains("b"));
  EXPECT_EQ(framesOf(clip.tracks.at("upper").translation), (std::vector<double>{0, 20, 31.25}));
  EXPECT_EQ(clip.tracks.at("upper").rotation.size(), 4u);
}

TEST(Clip, MoveKeyKeepsOrderAndReplacesAKeyItLandsOn) {
  Clip clip = clipWith(Interpolation::Bezier);
  const Vector3f moved = clip.tracks.at("upper").translation[0].value;
  const KeyId id = moveKey(clip, {"upper", Channel::Translation, 0}, 25);
  EXPECT_EQ(id, (KeyId{"upper", Channel::Translation, 25}));
  EXPECT_EQ(framesOf(clip.tracks.at("upper").translation), (std::vector<double>{7.5, 20, 25, 31.25}));
  moveKey(clip, id, 20);  // onto the key at 20: replaces it
  const auto& keys = clip.tracks.at("upper").translation;
  EXPECT_EQ(framesOf(keys), (std::vector<double>{7.5, 20, 31.25}));
  EXPECT_EQ(keys[1].value, moved);
  EXPECT_EQ(clip.tracks.at("upper").rotation.size(), 4u);  // other channels untouched
  EXPECT_EQ(errorOf([&] { moveKey(clip, {"upper", Channel::Translation, 3}, 4); }),
            "clip 'test': track 'upper': translation key: no key at frame 3");
}

TEST(Clip, MoveKeysTogetherAsOneDrag) {
  Clip clip;
  clip.name = "drag";
  for (double f : {0.0, 10.0, 20.0}) insertKey(clip, "a", TranslationKey{f, Vector3f(static_cast<float>(f), 0, 0)});
  // Moving 0 and 10 by +10: the key from 0 must not replace the moving key at 10; the one
  // from 10 replaces the unmoved key at 20.
  const auto ids = moveKeys(clip, {{"a", Channel::Translation, 0}, {"a", Channel::Translation, 10}}, 10);
  EXPECT_EQ(ids.size(), 2u);
  const auto& keys = clip.tracks.at("a").translation;
  EXPECT_EQ(framesOf(keys), (std::vector<double>{10, 20}));
  EXPECT_EQ(keys[0].value.x(), 0.0f);
  EXPECT_EQ(keys[1].value.x(), 10.0f);
}

TEST(Clip, RetimeScalesAboutTheStartFrame) {
  Clip clip = clipWith(Interpolation::Bezier);
  clip.startFrame = 10;
  clip.endFrame = 30;
  const Clip original = clip;
  retimeClip(clip, 2.0);
  EXPECT_EQ(framesOf(clip.tracks.at("upper").translation), (std::vector<double>{-10, 5, 30, 52.5}));
  EXPECT_DOUBLE_EQ(clip.endFrame, 50);
  EXPECT_DOUBLE_EQ(clip.startFrame, 10);
  // The curve is stretched: frame 10 + 2 (f - 10) now shows what frame f showed.
  const Rig rig = armRig();
  for (double f : {3.0, 12.0, 25.0})
    EXPECT_LT((sampleClip(clip, rig, 10 + 2 * (f - 10)).locals[0].translation -
               sampleClip(original, rig, f).locals[0].translation).norm(), 1e-5f)
        << f;
  // Squeezing keys together merges them.
  retimeClip(clip, 1e-9);
  EXPECT_EQ(clip.tracks.at("upper").translation.size(), 1u);
  EXPECT_EQ(errorOf([&] { retimeClip(clip, 0); }), "clip 'test': retime factor must be positive, got 0");
}

TEST(Clip, SetFpsKeepsTimesOrFrames) {
  Clip clip = clipWith(Interpolation::Bezier);
  const Rig rig = armRig();
  const Clip original = clip;
  setClipFps(clip, 60);  // keep times: frames double
  EXPECT_DOUBLE_EQ(clip.fps, 60);
  EXPECT_DOUBLE_EQ(clip.endFrame, 120);
  for (double seconds : {0.1, 0.5, 0.9})
    EXPECT_LT((sampleClipAtTime(clip, rig, seconds).locals[0].translation -
               sampleClipAtTime(original, rig, seconds).locals[0].translation).norm(), 1e-5f)
        << seconds;
  Clip frames = original;
  setClipFps(frames, 15, false);
  EXPECT_EQ(framesOf(frames.tracks.at("upper").translation), framesOf(original.tracks.at("upper").translation));
  EXPECT_DOUBLE_EQ(frames.duration(), 4.0);
  EXPECT_EQ(errorOf([&] { setClipFps(clip, -1); }), "clip 'test': fps must be positive, got -1");
}

TEST(Clip, SetInterpolationOfSelectedKeys) {
  Clip clip = clipWith(Interpolation::Bezier);
  EXPECT_EQ(setInterpolation(clip, keysInRange(clip, 7.5, 20), Interpolation::Constant), 6u);
  const auto& keys = clip.tracks.at("upper").rotation;
  EXPECT_EQ(keys[0].interpolation, Interpolation::Bezier);
  EXPECT_EQ(keys[1].interpolation, Interpolation::Constant);
  EXPECT_EQ(keys[2].interpolation, Interpolation::Constant);
  EXPECT_TRUE(sameRotationExactly(sampleChannel(keys, 15), keys[1].value));
}

TEST(Clip, CopyAndPasteKeysWithAnOffset) {
  Clip clip = clipWith(Interpolation::Linear);
  const KeyClipboard copied = copyKeys(clip, keysInRange(clip, 0, 8));
  EXPECT_FALSE(copied.empty());
  EXPECT_DOUBLE_EQ(copied.firstFrame(), 0);
  Clip target;
  target.name = "target";
  insertKey(target, "upper", TranslationKey{100, Vector3f(9, 9, 9)});
  pasteKeys(target, copied, 100 - copied.firstFrame());
  const HandleTrack& pasted = target.tracks.at("upper");
  EXPECT_EQ(framesOf(pasted.translation), (std::vector<double>{100, 107.5}));
  EXPECT_EQ(pasted.translation[0].value, clip.tracks.at("upper").translation[0].value);  // replaced
  EXPECT_EQ(pasted.rotation.size(), 2u);
  EXPECT_EQ(pasted.scale[1].interpolation, Interpolation::Linear);
  for (double f : {0.0, 3.0, 7.5})
    EXPECT_EQ(sampleTrack(pasted, f + 100).translation, sampleTrack(clip.tracks.at("upper"), f).translation);
}

TEST(Clip, InsertPoseKeysFromAPose) {
  const Rig rig = armRig();
  Pose pose = Pose::rest(rig.handles.size());
  pose.locals[0].rotation = aboutZ(0.3f);
  pose.locals[1].translation = Vector3f(0, 0.1f, 0);
  pose.locals[1].scale = Vector2f(1.5f, 0.5f);
  Clip clip;
  clip.name = "posed";
  insertPoseKeys(clip, rig, pose, 12, {"upper", "forearm"});
  EXPECT_FALSE(clip.tracks.contains("tip"));
  const Pose sampled = sampleClip(clip, rig, 12);
  for (int i = 0; i < 3; ++i) {
    EXPECT_EQ(sampled.locals[i].translation, pose.locals[i].translation) << i;
    EXPECT_EQ(sampled.locals[i].scale, pose.locals[i].scale) << i;
    EXPECT_TRUE(sameRotationExactly(sampled.locals[i].rotation, pose.locals[i].rotation)) << i;
  }
  // Only the rotation channel, every handle, linear.
  insertPoseKeys(clip, rig, Pose::rest(3), 24, {}, ChannelSet::only(Channel::Rotation), Interpolation::Linear);
  EXPECT_EQ(clip.tracks.at("tip").rotation.size(), 1u);
  EXPECT_TRUE(clip.tracks.at("tip").translation.empty());
  EXPECT_EQ(clip.tracks.at("upper").rotation[1].interpolation, Interpolation::Linear);
  EXPECT_EQ(errorOf([&] { insertPoseKeys(clip, rig, pose, 1, {"elbow"}); }), "handle 'elbow': not in the rig 'arm'");
  EXPECT_EQ(errorOf([&] { insertPoseKeys(clip, rig, Pose::rest(2), 1); }), "pose has 2 transforms for a rig of 3 handles");
}

TEST(Clip, EditsRejectBadValuesAndLeaveTheClipAlone) {
  Clip clip;
  clip.name = "bad";
  const double nan = std::numeric_limits<double>::quiet_NaN();
  EXPECT_EQ(errorOf([&] { insertKey(clip, "a", TranslationKey{nan, Vector3f::Zero()}); }),
            "clip 'bad': track 'a': translation key: frame is not finite");
  EXPECT_EQ(errorOf([&] { insertKey(clip, "a", RotationKey{0, Quaternionf(0, 0, 0, 0)}); }),
            "clip 'bad': track 'a': rotation key: quaternion has zero length");
  EXPECT_EQ(errorOf([&] { insertKey(clip, "a", ScaleKey{0, Vector2f(1, 0)}); }),
            "clip 'bad': track 'a': scale key: scale must be positive");
  EXPECT_EQ(errorOf([&] { insertKey(clip, "a", TranslationKey{0, Vector3f(0, static_cast<float>(nan), 0)}); }),
            "clip 'bad': track 'a': translation key: value is not finite (NaN or Inf)");
  EXPECT_EQ(errorOf([&] { insertKey(clip, "", TranslationKey{0, Vector3f::Zero()}); }),
            "clip 'bad': track '': handle name is empty");
  EXPECT_TRUE(clip.tracks.empty());
  EXPECT_EQ(errorOf([&] { moveKeys(clip, {}, nan); }), "clip 'bad': move offset is not finite");
  EXPECT_EQ(errorOf([&] { pasteKeys(clip, {}, nan); }), "clip 'bad': paste offset is not finite");
}

TEST(Clip, ValidateClipNamesTheProblem) {
  Clip clip = clipWith(Interpolation::Bezier);
  EXPECT_NO_THROW(validateClip(clip, "project 'p.posemls'"));
  Clip bad = clip;
  bad.fps = 0;
  EXPECT_EQ(errorOf([&] { validateClip(bad, "project 'p.posemls'"); }),
            "project 'p.posemls': clip 'test': fps must be positive, got 0");
  bad = clip;
  bad.endFrame = -1;
  EXPECT_EQ(errorOf([&] { validateClip(bad, "project 'p.posemls'"); }),
            "project 'p.posemls': clip 'test': end frame -1 is before the start frame 0");
  bad = clip;
  std::swap(bad.tracks.at("upper").scale[1], bad.tracks.at("upper").scale[2]);
  EXPECT_EQ(errorOf([&] { validateClip(bad, "project 'p.posemls'"); }),
            "project 'p.posemls': clip 'test': track 'upper': scale key 2: frame 7.5 is not after the previous key's "
            "frame 20");
  bad = clip;
  bad.tracks.at("upper").rotation[3].value = Quaternionf(0, 0, 0, 0);
  EXPECT_EQ(errorOf([&] { validateClip(bad, "project 'p.posemls'"); }),
            "project 'p.posemls': clip 'test': track 'upper': rotation key 3: quaternion has zero length");
}

// ---- key navigation and comparison ----------------------------------------------------------

TEST(Clip, NextAndPreviousKeyFrameAcrossChannelsAndTracks) {
  Clip clip;
  clip.name = "nav";
  insertKey(clip, "a", TranslationKey{0, Vector3f::Zero()});
  insertKey(clip, "a", RotationKey{12, Quaternionf::Identity()});
  insertKey(clip, "b", ScaleKey{5.5, Vector2f(2, 2)});
  insertKey(clip, "b", TranslationKey{30, Vector3f::Ones()});
  EXPECT_EQ(nextKeyFrame(clip, 0), 5.5);
  EXPECT_EQ(nextKeyFrame(clip, 5.5 - 1e-7), 12);  // a key within kFrameEpsilon is "here", not next
  EXPECT_EQ(nextKeyFrame(clip, -3), 0);
  EXPECT_EQ(nextKeyFrame(clip, 30), std::nullopt);
  EXPECT_EQ(previousKeyFrame(clip, 30), 12);
  EXPECT_EQ(previousKeyFrame(clip, 0), std::nullopt);
  EXPECT_EQ(previousKeyFrame(clip, 100), 30);
  // Only the named tracks; unknown names are skipped.
  EXPECT_EQ(nextKeyFrame(clip, 0, {"a"}), 12);
  EXPECT_EQ(nextKeyFrame(clip, 12, {"a", "nobody"}), std::nullopt);
  EXPECT_EQ(previousKeyFrame(clip, 12, {"b"}), 5.5);
  EXPECT_EQ(nextKeyFrame(clip, 0, {"nobody"}), std::nullopt);
  EXPECT_EQ(nextKeyFrame(clip, std::nan("")), std::nullopt);
  EXPECT_EQ(nextKeyFrame(Clip{}, 0), std::nullopt);
}

TEST(Clip, ClipsEqualComparesEveryFieldExactly) {
  const Clip clip = clipWith(Interpolation::Bezier);
  Clip other = clip;
  EXPECT_TRUE(clipsEqual(clip, other));
  other.tracks.at("upper").rotation[1].value.coeffs() *= -1.0f;  // the same rotation, other coefficients
  EXPECT_FALSE(clipsEqual(clip, other));
  other = clip;
  other.tracks.at("upper").translation[2].interpolation = Interpolation::Constant;
  EXPECT_FALSE(clipsEqual(clip, other));
  other = clip;
  other.tracks.at("upper").scale[0].frame += 1e-9;
  EXPECT_FALSE(clipsEqual(clip, other));
  other = clip;
  other.loop = !other.loop;
  EXPECT_FALSE(clipsEqual(clip, other));
  other = clip;
  other.tracks["extra"];
  EXPECT_FALSE(clipsEqual(clip, other));
}

}  // namespace
}  // namespace posemls
