// Euler angles for display: every order reproduces the rotation, small rotations read as
// small numbers, and readings stay continuous along a path through large angles.

#include <gtest/gtest.h>

#include <random>

#include "posemls/rig/rotation_angles.h"

namespace posemls {
namespace {

constexpr RotationOrder kAll[] = {RotationOrder::XYZ, RotationOrder::XZY, RotationOrder::YXZ,
                                  RotationOrder::YZX, RotationOrder::ZXY, RotationOrder::ZYX};

double angleBetween(const Eigen::Quaterniond& a, const Eigen::Quaterniond& b) { return a.angularDistance(b); }

TEST(RotationAngles, NamesRoundTrip) {
  for (RotationOrder order : kAll) EXPECT_EQ(rotationOrderFromName(rotationOrderName(order)), order);
  EXPECT_FALSE(rotationOrderFromName("xyz").has_value());
  EXPECT_FALSE(rotationOrderFromName("XYX").has_value());
}

TEST(RotationAngles, XyzMeansXFirstThenYThenZ) {
  const Eigen::Quaterniond q = rotationFromAngles({90, 0, 90}, RotationOrder::XYZ);
  // X first takes +Y to +Z; then Z (about the fixed axis) leaves +Z alone.
  EXPECT_TRUE((q * Eigen::Vector3d::UnitY()).isApprox(Eigen::Vector3d::UnitZ(), 1e-12));
  // Y (+X axis) goes nowhere under X, then to +Y under Z.
  EXPECT_TRUE((q * Eigen::Vector3d::UnitX()).isApprox(Eigen::Vector3d::UnitY(), 1e-12));
}

TEST(RotationAngles, EveryOrderReproducesRandomRotations) {
  std::mt19937 rng(7);
  std::normal_distribution<double> n;
  for (RotationOrder order : kAll) {
    for (int i = 0; i < 200; ++i) {
      const Eigen::Quaterniond q = Eigen::Quaterniond(n(rng), n(rng), n(rng), n(rng)).normalized();
      const Eigen::Vector3d angles = anglesFromRotation(q, order);
      EXPECT_LT(angleBetween(rotationFromAngles(angles, order), q), 1e-9) << rotationOrderName(order);
    }
  }
}

TEST(RotationAngles, SmallRotationsReadAsSmallNumbers) {
  for (RotationOrder order : kAll) {
    const Eigen::Vector3d small(12, -7, 30);
    const Eigen::Vector3d read = anglesFromRotation(rotationFromAngles(small, order), order);
    EXPECT_TRUE(read.isApprox(small, 1e-9)) << rotationOrderName(order) << ": " << read.transpose();
    EXPECT_TRUE(anglesFromRotation(Eigen::Quaterniond::Identity(), order).isZero(1e-9));
  }
}

TEST(RotationAngles, ReadingsStayContinuousThroughLargeTurns) {
  // A twist about Y through 720 degrees, read step by step from the previous reading.
  for (RotationOrder order : kAll) {
    Eigen::Vector3d previous(10, 0, -20);
    for (int step = 1; step <= 144; ++step) {
      const Eigen::Vector3d truth(10, 5.0 * step, -20);
      const Eigen::Vector3d read = anglesFromRotation(rotationFromAngles(truth, order), order, previous);
      EXPECT_LT((read - previous).cwiseAbs().maxCoeff(), 20.0) << rotationOrderName(order) << " step " << step;
      EXPECT_LT(angleBetween(rotationFromAngles(read, order), rotationFromAngles(truth, order)), 1e-9);
      previous = read;
    }
    EXPECT_NEAR(previous.y(), 720.0, 1e-6) << rotationOrderName(order) << ": two whole turns read as 720";
  }
}

}  // namespace
}  // namespace posemls
