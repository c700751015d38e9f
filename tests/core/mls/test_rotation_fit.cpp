// The vectorised exact rigid fit (Horn's matrix by repeated squaring) against a
// double-precision SVD, including the hard cases: rank-deficient and reflected
// covariances, nearly tied eigenvalues, zero.

#include <gtest/gtest.h>

#include <Eigen/SVD>
#include <random>

#include "mls/rotation_fit.h"

namespace posemls {
namespace {

constexpr int kBlock = 64;

Eigen::Matrix3d svdRotation(const Eigen::Matrix3d& c) {
  Eigen::JacobiSVD<Eigen::Matrix3d> svd(c, Eigen::ComputeFullU | Eigen::ComputeFullV);
  Eigen::Matrix3d d = Eigen::Matrix3d::Identity();
  d(2, 2) = (svd.matrixU() * svd.matrixV().transpose()).determinant() < 0 ? -1 : 1;
  return svd.matrixU() * d * svd.matrixV().transpose();
}

// Fits a block of covariances R * diag(s) * V^T with singular values drawn by `spread`.
void checkBlock(unsigned seed, const std::function<Eigen::Vector3d(std::mt19937&)>& spread, double tolerance) {
  std::mt19937 rng(seed);
  std::normal_distribution<double> n(0, 1);
  auto randomRotation = [&] {
    return Eigen::AngleAxisd(3.0 * std::fabs(n(rng)), Eigen::Vector3d(n(rng), n(rng), n(rng)).normalized()).toRotationMatrix();
  };
  float C[9][kBlock], R[9][kBlock];
  std::vector<Eigen::Matrix3d> inputs;
  for (int k = 0; k < kBlock; ++k) {
    const Eigen::Matrix3d c = randomRotation() * spread(rng).asDiagonal() * randomRotation().transpose();
    inputs.push_back(c);
    for (int e = 0; e < 9; ++e) C[e][k] = float(c(e / 3, e % 3));
  }
  kernels::fitRotations<kBlock>(C, R, kBlock);
  for (int k = 0; k < kBlock; ++k) {
    Eigen::Matrix3d fitted;
    for (int e = 0; e < 9; ++e) fitted(e / 3, e % 3) = R[e][k];
    const Eigen::Matrix3d expected = svdRotation(inputs[k]);
    EXPECT_LT((fitted - expected).norm(), tolerance) << "seed " << seed << " lane " << k;
    EXPECT_NEAR(fitted.determinant(), 1.0, 1e-5);
  }
}

TEST(RotationFit, MatchesSvdOnWellConditionedCovariances) {
  checkBlock(1, [](std::mt19937& r) { std::uniform_real_distribution<double> u(0.3, 1.0); return Eigen::Vector3d(1.0, u(r), u(r)); }, 1e-5);
}

TEST(RotationFit, MatchesSvdOnRankDeficientCovariances) {
  // Handles nearly coplanar or nearly collinear as seen from the vertex.
  checkBlock(2, [](std::mt19937& r) { std::uniform_real_distribution<double> u(0.0, 1e-3); return Eigen::Vector3d(1.0, 0.3, u(r)); }, 1e-4);
  checkBlock(3, [](std::mt19937& r) { std::uniform_real_distribution<double> u(0.01, 0.05); return Eigen::Vector3d(1.0, u(r), 0.0); }, 1e-3);
}

TEST(RotationFit, MatchesSvdOnReflectedCovariances) {
  // det(C) < 0: the nearest rotation flips the smallest axis, never a reflection.
  checkBlock(4, [](std::mt19937& r) { std::uniform_real_distribution<double> u(0.2, 0.9); return Eigen::Vector3d(1.0, u(r), -0.1 * u(r)); }, 1e-4);
}

TEST(RotationFit, ZeroCovarianceGivesIdentity) {
  float C[9][kBlock] = {}, R[9][kBlock];
  kernels::fitRotations<kBlock>(C, R, 3);
  for (int k = 0; k < 3; ++k)
    for (int e = 0; e < 9; ++e) EXPECT_EQ(R[e][k], e % 4 == 0 ? 1.0f : 0.0f);
}

}  // namespace
}  // namespace posemls
