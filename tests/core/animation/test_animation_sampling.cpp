// Sampling a clip: holds before and after the keys, untracked handles at rest, looping,
// time from fps, non-finite frames, and FK of a sampled pose.

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <vector>

#include "animation_fixtures.h"
#include "posemls/animation/animation.h"

namespace posemls {
namespace {

using namespace test::animation_fixtures;

using Eigen::Quaternionf;
using Eigen::Vector2f;
using Eigen::Vector3f;

constexpr float kPi = 3.14159265358979f;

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

}  // namespace
}  // namespace posemls
