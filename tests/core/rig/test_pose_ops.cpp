// Pose operations: reset, copy and paste by name, mirroring left to right, blending.

#include <gtest/gtest.h>

#include <functional>
#include <random>

#include "posemls/base/errors.h"
#include "posemls/rig/pose_ops.h"
#include "test_handles.h"

namespace posemls {
namespace {

using test::bone;
using test::errorOf;
using test::point;

using Eigen::AngleAxisf;
using Eigen::Matrix3f;
using Eigen::Quaternionf;
using Eigen::Vector2f;
using Eigen::Vector3f;

/// A rig symmetric about x = 0, with the sides in a different order on purpose.
Rig symmetricRig() {
  Rig rig;
  rig.name = "sym";
  rig.handles = {
      bone("spine", {0, 1, 0}, {0, 1.5f, 0}, -1),                       // 0
      bone("upper_arm.L", {0.2f, 1.4f, 0}, {0.5f, 1.4f, 0.1f}, 0),      // 1
      bone("forearm.L", {0.5f, 1.4f, 0.1f}, {0.78f, 1.3f, 0.1f}, 1),    // 2
      point("hand.L", {0.85f, 1.3f, 0.15f}, 2),                         // 3
      point("head", {0, 1.7f, 0.02f}, 0),                               // 4
      point("hand.R", {-0.85f, 1.3f, 0.15f}, 7),                        // 5
      bone("upper_arm.R", {-0.2f, 1.4f, 0}, {-0.5f, 1.4f, 0.1f}, 0),    // 6
      bone("forearm.R", {-0.5f, 1.4f, 0.1f}, {-0.78f, 1.3f, 0.1f}, 6),  // 7
  };
  validateRig(rig, "test rig");
  return rig;
}

Pose randomPose(const Rig& rig, std::uint32_t seed) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<float> unit(-1.0f, 1.0f);
  Pose pose = Pose::rest(rig.handles.size());
  for (LocalTransform& l : pose.locals) {
    l.translation = 0.2f * Vector3f(unit(rng), unit(rng), unit(rng));
    l.rotation = Quaternionf(AngleAxisf(2.0f * unit(rng), Vector3f(unit(rng), unit(rng), unit(rng)).normalized()));
    l.scale = Vector2f(1.0f + 0.5f * unit(rng), 1.0f + 0.5f * unit(rng));
  }
  return pose;
}

void expectSamePose(const Pose& a, const Pose& b) {
  ASSERT_EQ(a.locals.size(), b.locals.size());
  for (std::size_t i = 0; i < a.locals.size(); ++i) {
    EXPECT_EQ(a.locals[i].translation, b.locals[i].translation) << i;
    EXPECT_EQ(a.locals[i].rotation.coeffs(), b.locals[i].rotation.coeffs()) << i;
    EXPECT_EQ(a.locals[i].scale, b.locals[i].scale) << i;
  }
}

// Options set field by field (partial aggregate initialisation warns under -Wextra).
MirrorOptions mirrorOnly(std::vector<std::string> names) {
  MirrorOptions options;
  options.only = std::move(names);
  return options;
}

MirrorOptions mirrorAbout(const Vector3f& normal) {
  MirrorOptions options;
  options.planeNormal = normal;
  return options;
}

PasteOptions pasteOnly(std::vector<std::string> names) {
  PasteOptions options;
  options.only = std::move(names);
  return options;
}

PasteOptions pasteFlipped() {
  PasteOptions options;
  options.flipped = true;
  return options;
}

TEST(PoseOps, MirrorTwiceIsTheIdentity) {
  const Rig rig = symmetricRig();
  for (std::uint32_t seed = 1; seed <= 10; ++seed) {
    const Pose pose = randomPose(rig, seed);
    expectSamePose(mirrorPose(rig, mirrorPose(rig, pose)), pose);
  }
  // Also with a handle that has no counterpart, and selected mirroring.
  Rig lopsided = rig;
  lopsided.handles.push_back(point("tail_L", {0.1f, 0.9f, -0.2f}, 0));
  const Pose pose = randomPose(lopsided, 99);
  expectSamePose(mirrorPose(lopsided, mirrorPose(lopsided, pose)), pose);
  const MirrorOptions only = mirrorOnly({"hand.L", "tail_L"});
  expectSamePose(mirrorPose(lopsided, mirrorPose(lopsided, pose, only), only), pose);
}

TEST(PoseOps, MirrorSwapsTheSidesAndReflectsEachTransform) {
  const Rig rig = symmetricRig();
  Pose pose = Pose::rest(rig.handles.size());
  pose.locals[1].translation = Vector3f(0.1f, 0.2f, 0.3f);
  pose.locals[1].rotation = Quaternionf(AngleAxisf(0.7f, Vector3f(1, 2, 3).normalized()));
  pose.locals[1].scale = Vector2f(1.2f, 0.8f);
  const Pose mirrored = mirrorPose(rig, pose);
  EXPECT_TRUE(mirrored.locals[1].isIdentity());
  const LocalTransform& right = mirrored.locals[6];
  EXPECT_EQ(right.translation, Vector3f(-0.1f, 0.2f, 0.3f));
  const Quaternionf& q = pose.locals[1].rotation;
  EXPECT_EQ(right.rotation.coeffs(), Eigen::Vector4f(q.x(), -q.y(), -q.z(), q.w()));
  EXPECT_EQ(right.scale, Vector2f(1.2f, 0.8f));
}

TEST(PoseOps, MirroredPoseIsTheReflectionOfThePosedRig) {
  // For a symmetric rig, posing the mirrored pose gives the mirror image of the posed rig.
  const Rig rig = symmetricRig();
  const Matrix3f m = Eigen::Vector3f(-1, 1, 1).asDiagonal();
  for (std::uint32_t seed = 1; seed <= 5; ++seed) {
    const Pose pose = randomPose(rig, seed);
    const std::vector<PosedHandle> posed = poseRig(rig, pose);
    const std::vector<PosedHandle> mirrored = poseRig(rig, mirrorPose(rig, pose));
    for (std::size_t i = 0; i < rig.handles.size(); ++i) {
      int c = mirrorOf(rig, static_cast<int>(i));
      if (c < 0) c = static_cast<int>(i);
      EXPECT_LT((mirrored[c].head - m * posed[i].head).norm(), 1e-5f) << rig.handles[i].name;
      EXPECT_LT((mirrored[c].tail - m * posed[i].tail).norm(), 1e-5f) << rig.handles[i].name;
      EXPECT_LT((mirrored[c].linear - m * posed[i].linear * m).norm(), 1e-5f) << rig.handles[i].name;
    }
  }
}

TEST(PoseOps, MirrorUsesTheRigsExplicitMirrorsAndPlane) {
  // Wings named without side suffixes, paired by `mirror`, symmetric about z = 0.
  Rig rig;
  rig.name = "bird";
  rig.symmetry.normal = Vector3f::UnitZ();
  rig.handles = {point("body", {0, 0, 0}, -1), bone("wing_a", {0, 0, 0.2f}, {0.3f, 0, 0.6f}, 0),
                 bone("wing_b", {0, 0, -0.2f}, {0.3f, 0, -0.6f}, 0)};
  rig.handles[1].mirror = "wing_b";
  rig.handles[2].mirror = "wing_a";
  validateRig(rig, "bird");
  Pose pose = Pose::rest(3);
  pose.locals[1].rotation = Quaternionf(AngleAxisf(0.8f, Vector3f(1, 2, 3).normalized()));
  pose.locals[1].translation = Vector3f(0.1f, 0.2f, 0.3f);
  const Pose mirrored = mirrorPose(rig, pose);
  const Quaternionf& q = pose.locals[1].rotation;
  EXPECT_EQ(mirrored.locals[2].rotation.coeffs(), Eigen::Vector4f(-q.x(), -q.y(), q.z(), q.w()));
  EXPECT_EQ(mirrored.locals[2].translation, Vector3f(0.1f, 0.2f, -0.3f));
  EXPECT_TRUE(mirrored.locals[1].isIdentity());
  const Matrix3f m = Eigen::Vector3f(1, 1, -1).asDiagonal();
  const std::vector<PosedHandle> posed = poseRig(rig, pose);
  const std::vector<PosedHandle> image = poseRig(rig, mirrored);
  EXPECT_LT((image[2].tail - m * posed[1].tail).norm(), 1e-5f);
  // Pasting the wing flipped puts it on the other wing by the rig's pairing.
  Pose flipped = Pose::rest(3);
  EXPECT_EQ(pastePose(copyPose(rig, pose, {"wing_a"}), rig, flipped, pasteFlipped()), 1u);
  EXPECT_EQ(flipped.locals[2].rotation.coeffs(), mirrored.locals[2].rotation.coeffs());
  // An explicit normal overrides the rig's.
  EXPECT_EQ(mirrorPose(rig, pose, mirrorAbout(Vector3f::UnitX())).locals[2].translation, Vector3f(-0.1f, 0.2f, 0.3f));
}

TEST(PoseOps, MirrorTransformReflectsAcrossAnyPlane) {
  std::mt19937 rng(5);
  std::uniform_real_distribution<float> unit(-1.0f, 1.0f);
  for (int trial = 0; trial < 10; ++trial) {
    const Vector3f n = Vector3f(unit(rng), unit(rng), unit(rng)).normalized();
    const Matrix3f m = Matrix3f::Identity() - 2.0f * n * n.transpose();
    LocalTransform l;
    l.translation = Vector3f(unit(rng), unit(rng), unit(rng));
    l.rotation = Quaternionf(AngleAxisf(3.0f * unit(rng), Vector3f(unit(rng), unit(rng), unit(rng)).normalized()));
    const LocalTransform r = mirrorTransform(l, 3.0f * n);  // any length
    EXPECT_LT((r.translation - m * l.translation).norm(), 1e-5f);
    EXPECT_LT((r.rotation.toRotationMatrix() - m * l.rotation.toRotationMatrix() * m).norm(), 1e-5f);
    EXPECT_NEAR(r.rotation.norm(), 1.0f, 1e-5f);
  }
}

TEST(PoseOps, MirrorSelectedSwapsOnlyThosePairs) {
  const Rig rig = symmetricRig();
  const Pose pose = randomPose(rig, 3);
  const Pose mirrored = mirrorPose(rig, pose, mirrorOnly({"hand.R"}));
  const Pose all = mirrorPose(rig, pose);
  for (std::size_t i = 0; i < rig.handles.size(); ++i) {
    const bool hand = rig.handles[i].name.starts_with("hand.");
    const LocalTransform& expected = hand ? all.locals[i] : pose.locals[i];
    EXPECT_EQ(mirrored.locals[i].translation, expected.translation) << i;
    EXPECT_EQ(mirrored.locals[i].rotation.coeffs(), expected.rotation.coeffs()) << i;
  }
}

TEST(PoseOps, ResetAllOrSelected) {
  const Rig rig = symmetricRig();
  Pose pose = randomPose(rig, 1);
  const Pose original = pose;
  resetHandles(pose, rig, {"head", "forearm.L"});
  for (std::size_t i = 0; i < rig.handles.size(); ++i) {
    const bool reset = rig.handles[i].name == "head" || rig.handles[i].name == "forearm.L";
    if (reset) {
      EXPECT_TRUE(pose.locals[i].isIdentity()) << i;
    } else {
      EXPECT_EQ(pose.locals[i].translation, original.locals[i].translation) << i;
    }
  }
  resetPose(pose);
  for (const LocalTransform& l : pose.locals) EXPECT_TRUE(l.isIdentity());
}

TEST(PoseOps, CopyAndPasteByName) {
  const Rig rig = symmetricRig();
  const Pose pose = randomPose(rig, 4);
  const PoseClipboard arm = copyPose(rig, pose, {"upper_arm.L", "forearm.L"});
  EXPECT_EQ(arm.transforms.size(), 2u);

  // Onto another rig with the handles in another order, by name; names it lacks are skipped.
  Rig other;
  other.name = "other";
  other.handles = {point("forearm.L", {0, 0, 0}, -1), point("elsewhere", {1, 0, 0}, -1)};
  Pose target = Pose::rest(2);
  EXPECT_EQ(pastePose(arm, other, target), 1u);
  EXPECT_EQ(target.locals[0].rotation.coeffs(), pose.locals[2].rotation.coeffs());
  EXPECT_TRUE(target.locals[1].isIdentity());

  // Only onto the selection.
  Pose rest = Pose::rest(rig.handles.size());
  EXPECT_EQ(pastePose(arm, rig, rest, pasteOnly({"forearm.L"})), 1u);
  EXPECT_TRUE(rest.locals[1].isIdentity());
  EXPECT_EQ(rest.locals[2].translation, pose.locals[2].translation);

  // Flipped: the left arm's transforms land mirrored on the right arm.
  Pose flipped = Pose::rest(rig.handles.size());
  EXPECT_EQ(pastePose(arm, rig, flipped, pasteFlipped()), 2u);
  EXPECT_TRUE(flipped.locals[1].isIdentity());
  EXPECT_EQ(flipped.locals[6].translation, mirrorTransform(pose.locals[1]).translation);
  EXPECT_EQ(flipped.locals[7].rotation.coeffs(), mirrorTransform(pose.locals[2]).rotation.coeffs());

  // Copying every handle and pasting it back reproduces the pose.
  Pose again = Pose::rest(rig.handles.size());
  EXPECT_EQ(pastePose(copyPose(rig, pose), rig, again), rig.handles.size());
  expectSamePose(again, pose);
}

TEST(PoseOps, BlendAtTheEndsGivesTheInputs) {
  const Rig rig = symmetricRig();
  const Pose a = randomPose(rig, 11);
  const Pose b = randomPose(rig, 12);
  expectSamePose(blendPoses(a, b, 0.0f), a);
  expectSamePose(blendPoses(a, b, 1.0f), b);
  expectSamePose(blendPoses(a, b, -3.0f), a);  // clamped
  const Pose half = blendPoses(a, b, 0.5f);
  for (std::size_t i = 0; i < a.locals.size(); ++i) {
    EXPECT_LT((half.locals[i].translation - 0.5f * (a.locals[i].translation + b.locals[i].translation)).norm(), 1e-6f);
    EXPECT_LT((half.locals[i].scale - 0.5f * (a.locals[i].scale + b.locals[i].scale)).norm(), 1e-6f);
    EXPECT_NEAR(half.locals[i].rotation.angularDistance(a.locals[i].rotation),
                half.locals[i].rotation.angularDistance(b.locals[i].rotation), 1e-4f);
  }
}

TEST(PoseOps, BlendSlerpsTheShortWay) {
  LocalTransform a;
  LocalTransform b;
  b.rotation = Quaternionf(-Quaternionf(AngleAxisf(0.6f, Vector3f::UnitY())).coeffs());
  const LocalTransform half = blendTransforms(a, b, 0.5f);
  EXPECT_NEAR(half.rotation.angularDistance(Quaternionf(AngleAxisf(0.3f, Vector3f::UnitY()))), 0.0f, 1e-4f);
}

TEST(PoseOps, ErrorsNameTheHandle) {
  const Rig rig = symmetricRig();
  Pose pose = Pose::rest(rig.handles.size());
  EXPECT_EQ(errorOf([&] { resetHandles(pose, rig, {"elbow"}); }), "handle 'elbow': not in the rig 'sym'");
  EXPECT_EQ(errorOf([&] { copyPose(rig, pose, {"elbow"}); }), "handle 'elbow': not in the rig 'sym'");
  EXPECT_EQ(errorOf([&] { mirrorPose(rig, pose, mirrorOnly({"elbow"})); }), "handle 'elbow': not in the rig 'sym'");
  EXPECT_EQ(errorOf([&] { pastePose({}, rig, pose, pasteOnly({"elbow"})); }), "handle 'elbow': not in the rig 'sym'");
  EXPECT_EQ(errorOf([&] { mirrorPose(rig, Pose::rest(2)); }), "pose has 2 transforms for a rig of 8 handles");
  EXPECT_EQ(errorOf([&] { blendPoses(Pose::rest(2), Pose::rest(3), 0.5f); }),
            "cannot blend a pose of 2 transforms with one of 3");
  EXPECT_EQ(errorOf([&] { mirrorPose(rig, pose, mirrorAbout(Vector3f::Zero())); }),
            "mirror plane: normal must be a finite non-zero vector");
}

}  // namespace
}  // namespace posemls
