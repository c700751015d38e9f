// Forward kinematics: X = X_parent * T(t) T(pivot) R S T(-pivot).

#include <gtest/gtest.h>

#include "posemls/base/errors.h"
#include "posemls/rig/pose.h"

namespace posemls {
namespace {

Rig armRig() {
  Rig rig;
  rig.handles.push_back(
      RigHandle{{.name = "upper", .type = HandleType::Ellipsoid, .head = {0, 0, 0}, .tail = {1, 0, 0}, .radius = 0.1f}});
  rig.handles.push_back(
      RigHandle{{.name = "fore", .type = HandleType::Ellipsoid, .head = {1, 0, 0}, .tail = {2, 0, 0}, .radius = 0.1f}, 0});
  rig.handles.push_back(RigHandle{{.name = "tip", .head = {2.5f, 0, 0}, .tail = {2.5f, 0, 0}, .radius = 0.05f}, 1});
  return rig;
}

TEST(Pose, RestPoseLeavesHandlesInPlace) {
  const Rig rig = armRig();
  const auto posed = poseRig(rig, Pose::rest(3));
  for (std::size_t i = 0; i < 3; ++i) {
    EXPECT_TRUE(posed[i].head.isApprox(rig.handles[i].head));
    EXPECT_TRUE(posed[i].tail.isApprox(rig.handles[i].tail));
    EXPECT_TRUE(posed[i].rotation.isIdentity(1e-6f));
  }
}

TEST(Pose, ParentRotationCarriesChildren) {
  const Rig rig = armRig();
  Pose pose = Pose::rest(3);
  pose.locals[0].rotation = Eigen::AngleAxisf(float(M_PI) / 2, Eigen::Vector3f::UnitZ());
  const auto posed = poseRig(rig, pose);
  EXPECT_TRUE(posed[0].head.isApprox(Eigen::Vector3f(0, 0, 0)));
  EXPECT_TRUE(posed[0].tail.isApprox(Eigen::Vector3f(0, 1, 0), 1e-6f));
  EXPECT_TRUE(posed[1].head.isApprox(Eigen::Vector3f(0, 1, 0), 1e-6f));
  EXPECT_TRUE(posed[1].tail.isApprox(Eigen::Vector3f(0, 2, 0), 1e-6f));
  EXPECT_TRUE(posed[2].head.isApprox(Eigen::Vector3f(0, 2.5f, 0), 1e-6f));
  EXPECT_TRUE(posed[2].rotation.isApprox(posed[0].rotation, 1e-6f));
}

TEST(Pose, ChildRotatesAboutItsHeadAndComposes) {
  const Rig rig = armRig();
  Pose pose = Pose::rest(3);
  pose.locals[0].rotation = Eigen::AngleAxisf(float(M_PI) / 2, Eigen::Vector3f::UnitZ());
  pose.locals[1].rotation = Eigen::AngleAxisf(float(M_PI) / 2, Eigen::Vector3f::UnitZ());
  pose.locals[1].translation = {0, 0, 0.5f};
  const auto posed = poseRig(rig, pose);
  // The elbow bends another 90 degrees: the forearm points along -x from (0, 1).
  EXPECT_TRUE(posed[1].head.isApprox(Eigen::Vector3f(0, 1, 0.5f), 1e-6f));
  EXPECT_TRUE(posed[1].tail.isApprox(Eigen::Vector3f(-1, 1, 0.5f), 1e-6f));
  const Eigen::Matrix3f expected = Eigen::AngleAxisf(float(M_PI), Eigen::Vector3f::UnitZ()).toRotationMatrix();
  EXPECT_TRUE(posed[1].rotation.isApprox(expected, 1e-5f));
}

TEST(Pose, TwistAboutTheBoneKeepsItsEnds) {
  const Rig rig = armRig();
  Pose pose = Pose::rest(3);
  pose.locals[1].rotation = Eigen::AngleAxisf(1.0f, Eigen::Vector3f::UnitX());
  const auto posed = poseRig(rig, pose);
  EXPECT_TRUE(posed[1].head.isApprox(rig.handles[1].head, 1e-6f));
  EXPECT_TRUE(posed[1].tail.isApprox(rig.handles[1].tail, 1e-6f));
  EXPECT_FALSE(posed[1].rotation.isIdentity(1e-3f));
}

TEST(Pose, ScaleAlongAndAcrossTheBone) {
  const Rig rig = armRig();
  Pose pose = Pose::rest(3);
  pose.locals[0].scale = {2.0f, 0.5f};
  const auto posed = poseRig(rig, pose);
  EXPECT_TRUE(posed[0].tail.isApprox(Eigen::Vector3f(2, 0, 0), 1e-6f));
  EXPECT_NEAR(posed[0].linear(0, 0), 2.0f, 1e-6f);
  EXPECT_NEAR(posed[0].linear(1, 1), 0.5f, 1e-6f);
  EXPECT_TRUE(posed[0].rotation.isIdentity(1e-6f));
  EXPECT_TRUE(posed[1].head.isApprox(Eigen::Vector3f(2, 0, 0), 1e-6f));  // the child follows the longer bone
}

TEST(Pose, NearestRotationOfAScaledRotation) {
  const Eigen::Matrix3f r = Eigen::AngleAxisf(0.7f, Eigen::Vector3f(1, 2, 3).normalized()).toRotationMatrix();
  EXPECT_TRUE(nearestRotation(3.0f * r).isApprox(r, 1e-5f));
  EXPECT_TRUE(nearestRotation(Eigen::Matrix3f::Zero()).isIdentity());
}

TEST(Pose, MismatchedPoseIsAnError) { EXPECT_THROW(poseRig(armRig(), Pose::rest(2)), SolveError); }

}  // namespace
}  // namespace posemls
