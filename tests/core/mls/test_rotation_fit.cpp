// The vectorised exact rigid fit (QCP: Newton on Horn's quartic, the quaternion from the
// adjugate) against a double-precision SVD and against the 4x4 eigensolver it falls back
// to, including the hard cases: collinear handles, rank-one and rank-two, reflected and
// nearly tied covariances, tiny and huge scales, zero.

#include <gtest/gtest.h>

#include <Eigen/SVD>
#include <functional>
#include <random>
#include <vector>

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
  checkBlock(
      1,
      [](std::mt19937& r) {
        std::uniform_real_distribution<double> u(0.3, 1.0);
        return Eigen::Vector3d(1.0, u(r), u(r));
      },
      1e-5);
}

TEST(RotationFit, MatchesSvdOnRankDeficientCovariances) {
  // Handles nearly coplanar or nearly collinear as seen from the vertex.
  checkBlock(
      2,
      [](std::mt19937& r) {
        std::uniform_real_distribution<double> u(0.0, 1e-3);
        return Eigen::Vector3d(1.0, 0.3, u(r));
      },
      1e-4);
  checkBlock(
      3,
      [](std::mt19937& r) {
        std::uniform_real_distribution<double> u(0.01, 0.05);
        return Eigen::Vector3d(1.0, u(r), 0.0);
      },
      1e-3);
}

TEST(RotationFit, MatchesSvdOnReflectedCovariances) {
  // det(C) < 0: the nearest rotation flips the smallest axis, never a reflection.
  checkBlock(
      4,
      [](std::mt19937& r) {
        std::uniform_real_distribution<double> u(0.2, 0.9);
        return Eigen::Vector3d(1.0, u(r), -0.1 * u(r));
      },
      1e-4);
}

TEST(RotationFit, ZeroCovarianceGivesIdentity) {
  float C[9][kBlock] = {}, R[9][kBlock];
  kernels::fitRotations<kBlock>(C, R, 3);
  for (int k = 0; k < 3; ++k)
    for (int e = 0; e < 9; ++e) EXPECT_EQ(R[e][k], e % 4 == 0 ? 1.0f : 0.0f);
}

Eigen::Matrix3d lane(const float (&M)[9][kBlock], int k) {
  Eigen::Matrix3d m;
  for (int e = 0; e < 9; ++e) m(e / 3, e % 3) = M[e][k];
  return m;
}

// Orthonormal with determinant +1: a rotation, never a reflection, never NaN.
void expectRotation(const Eigen::Matrix3d& r, const std::string& where) {
  ASSERT_TRUE(r.allFinite()) << where;
  EXPECT_LT((r.transpose() * r - Eigen::Matrix3d::Identity()).norm(), 1e-5) << where;
  EXPECT_NEAR(r.determinant(), 1.0, 1e-5) << where;
}

// tr(R^T C) is the most any rotation reaches: s1 + s2 + sign(det C) s3. Where the best
// rotation is not unique (rank one, ties) this is what can be asserted.
void expectOptimal(const Eigen::Matrix3d& r, const Eigen::Matrix3d& c, double tolerance, const std::string& where) {
  const double best = (svdRotation(c).transpose() * c).trace();
  EXPECT_NEAR((r.transpose() * c).trace(), best, tolerance * c.norm()) << where;
}

Eigen::Matrix3d randomRotation(std::mt19937& rng) {
  std::normal_distribution<double> n(0, 1);
  return Eigen::AngleAxisd(3.0 * std::fabs(n(rng)), Eigen::Vector3d(n(rng), n(rng), n(rng)).normalized()).toRotationMatrix();
}

// Fits a block of the given covariances (rounded to float) and checks each lane against
// the 4x4 eigensolver on the same float input and against the double SVD of it.
void checkAgainstEigensolver(const std::vector<Eigen::Matrix3d>& inputs, double tolerance, const std::string& what) {
  ASSERT_LE(inputs.size(), std::size_t(kBlock));
  float C[9][kBlock], R[9][kBlock];
  const int count = int(inputs.size());
  for (int k = 0; k < count; ++k)
    for (int e = 0; e < 9; ++e) C[e][k] = float(inputs[std::size_t(k)](e / 3, e % 3));
  kernels::fitRotations<kBlock>(C, R, count);
  for (int k = 0; k < count; ++k) {
    const std::string where = what + " lane " + std::to_string(k);
    float c[9], r[9];
    for (int e = 0; e < 9; ++e) c[e] = C[e][k];
    kernels::exactRotation(c, r);
    Eigen::Matrix3d exact;
    for (int e = 0; e < 9; ++e) exact(e / 3, e % 3) = r[e];
    const Eigen::Matrix3d fitted = lane(R, k), input = lane(C, k);
    expectRotation(fitted, where);
    EXPECT_LT((fitted - exact).norm(), tolerance) << where;
    EXPECT_LT((fitted - svdRotation(input)).norm(), tolerance) << where;
  }
}

TEST(RotationFit, QcpMatchesEigensolverOnRandomCovariances) {
  // Entries drawn independently: about half have det C < 0. Several blocks, so some lanes
  // land near ties; the tolerance is for the well-separated ones, which are nearly all.
  std::mt19937 rng(21);
  std::normal_distribution<double> n(0, 1);
  for (int block = 0; block < 20; ++block) {
    std::vector<Eigen::Matrix3d> inputs;
    while (inputs.size() < std::size_t(kBlock)) {
      Eigen::Matrix3d c;
      for (int e = 0; e < 9; ++e) c(e / 3, e % 3) = n(rng);
      Eigen::JacobiSVD<Eigen::Matrix3d> svd(c);
      const Eigen::Vector3d s = svd.singularValues();
      const double s3 = c.determinant() < 0 ? -s[2] : s[2];
      if (s[1] + s3 > 0.1 * s[0]) inputs.push_back(c);  // the top two eigenvalues of N apart
    }
    checkAgainstEigensolver(inputs, 1e-4, "random block " + std::to_string(block));
  }
  // Rotations times symmetric positive definite matrices, MLS's usual covariance.
  for (int block = 0; block < 20; ++block) {
    std::vector<Eigen::Matrix3d> inputs;
    std::uniform_real_distribution<double> u(0.05, 1.0);
    for (int k = 0; k < kBlock; ++k) {
      const Eigen::Matrix3d v = randomRotation(rng);
      inputs.push_back(randomRotation(rng) * v * Eigen::Vector3d(1.0, u(rng), u(rng)).asDiagonal() * v.transpose());
    }
    checkAgainstEigensolver(inputs, 2e-5, "rotation x SPD block " + std::to_string(block));
  }
}

TEST(RotationFit, QcpOnCollinearHandles) {
  // Handles on a line (then slightly off it) as seen from the vertex: C = sum w q^ p^^T
  // of rank one (then nearly). The rotation about the line is free: assert a rotation
  // that reaches the optimum, and that it carries the line's direction onto the posed one.
  std::mt19937 rng(22);
  std::normal_distribution<double> n(0, 1);
  std::uniform_real_distribution<double> u(0.1, 1.0);
  for (double offLine : {0.0, 1e-6, 1e-4, 1e-2}) {
    float C[9][kBlock], R[9][kBlock];
    std::vector<Eigen::Matrix3d> inputs;
    std::vector<Eigen::Vector3d> directions;
    std::vector<Eigen::Matrix3d> poses;
    for (int k = 0; k < kBlock; ++k) {
      const Eigen::Vector3d dir = Eigen::Vector3d(n(rng), n(rng), n(rng)).normalized();
      const Eigen::Matrix3d pose = randomRotation(rng);
      std::vector<Eigen::Vector3d> p;
      std::vector<double> w;
      for (int h = 0; h < 5; ++h) {
        p.push_back(3.0 * n(rng) * dir + offLine * Eigen::Vector3d(n(rng), n(rng), n(rng)));
        w.push_back(u(rng));
      }
      Eigen::Vector3d pStar = Eigen::Vector3d::Zero();
      double total = 0;
      for (int h = 0; h < 5; ++h) pStar += w[h] * p[h], total += w[h];
      pStar /= total;
      Eigen::Matrix3d c = Eigen::Matrix3d::Zero();
      for (int h = 0; h < 5; ++h) c += w[h] / total * (pose * (p[h] - pStar)) * (p[h] - pStar).transpose();
      inputs.push_back(c);
      directions.push_back(dir);
      poses.push_back(pose);
      for (int e = 0; e < 9; ++e) C[e][k] = float(c(e / 3, e % 3));
    }
    kernels::fitRotations<kBlock>(C, R, kBlock);
    for (int k = 0; k < kBlock; ++k) {
      const std::string where = "off line " + std::to_string(offLine) + " lane " + std::to_string(k);
      const Eigen::Matrix3d fitted = lane(R, k);
      expectRotation(fitted, where);
      expectOptimal(fitted, lane(C, k), 1e-5, where);
      EXPECT_LT((fitted * directions[k] - poses[k] * directions[k]).norm(), 1e-3) << where;
    }
  }
}

TEST(RotationFit, QcpOnRankOneAndRankTwoCovariances) {
  std::mt19937 rng(23);
  std::uniform_real_distribution<double> u(0.05, 1.0);
  // Rank two: the rotation is unique (the third axis follows by the right-hand rule).
  std::vector<Eigen::Matrix3d> rankTwo, rankOne;
  for (int k = 0; k < kBlock; ++k) {
    rankTwo.push_back(randomRotation(rng) * Eigen::Vector3d(1.0, u(rng), 0.0).asDiagonal() * randomRotation(rng).transpose());
    rankOne.push_back(randomRotation(rng) * Eigen::Vector3d(u(rng), 0.0, 0.0).asDiagonal() * randomRotation(rng).transpose());
  }
  checkAgainstEigensolver(rankTwo, 2e-4, "rank two");
  // Rank one: any rotation taking the one input direction to the one output direction.
  float C[9][kBlock], R[9][kBlock];
  for (int k = 0; k < kBlock; ++k)
    for (int e = 0; e < 9; ++e) C[e][k] = float(rankOne[std::size_t(k)](e / 3, e % 3));
  kernels::fitRotations<kBlock>(C, R, kBlock);
  for (int k = 0; k < kBlock; ++k) {
    expectRotation(lane(R, k), "rank one lane " + std::to_string(k));
    expectOptimal(lane(R, k), lane(C, k), 1e-5, "rank one lane " + std::to_string(k));
  }
}

TEST(RotationFit, QcpOnReflectedCovariances) {
  // det C < 0, from mildly reflected to the smallest two singular values tied (where the
  // best rotation is not unique): always a rotation, and the optimum.
  std::mt19937 rng(24);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  for (double tie : {0.0, 0.5, 0.9, 0.99, 1.0}) {
    std::vector<Eigen::Matrix3d> inputs;
    float C[9][kBlock], R[9][kBlock];
    for (int k = 0; k < kBlock; ++k) {
      const double s2 = 0.2 + 0.8 * u(rng);
      const Eigen::Matrix3d c =
          randomRotation(rng) * Eigen::Vector3d(1.0, s2, -tie * s2).asDiagonal() * randomRotation(rng).transpose();
      inputs.push_back(c);
      for (int e = 0; e < 9; ++e) C[e][k] = float(c(e / 3, e % 3));
    }
    if (tie <= 0.9) checkAgainstEigensolver(inputs, 1e-4, "reflected, tie " + std::to_string(tie));
    kernels::fitRotations<kBlock>(C, R, kBlock);
    for (int k = 0; k < kBlock; ++k) {
      const std::string where = "reflected, tie " + std::to_string(tie) + " lane " + std::to_string(k);
      expectRotation(lane(R, k), where);
      expectOptimal(lane(R, k), lane(C, k), 1e-5, where);
    }
  }
}

TEST(RotationFit, QcpIsScaleFree) {
  // The rotation does not depend on |C|: the same fit from 1e-30 to 1e30 (beyond where
  // |C|_F^2 is a float, the exact solver on the rescaled C takes over).
  std::mt19937 rng(25);
  std::uniform_real_distribution<double> u(0.1, 1.0);
  float C[9][kBlock], R[9][kBlock], reference[9][kBlock];
  for (int k = 0; k < kBlock; ++k) {
    const Eigen::Matrix3d c =
        randomRotation(rng) * Eigen::Vector3d(1.0, u(rng), u(rng)).asDiagonal() * randomRotation(rng).transpose();
    for (int e = 0; e < 9; ++e) C[e][k] = float(c(e / 3, e % 3));
  }
  kernels::fitRotations<kBlock>(C, reference, kBlock);
  for (float scale : {1e-30f, 1e-20f, 1e-10f, 1e-3f, 1e3f, 1e10f, 1e20f, 1e30f}) {
    float scaled[9][kBlock];
    for (int e = 0; e < 9; ++e)
      for (int k = 0; k < kBlock; ++k) scaled[e][k] = C[e][k] * scale;
    kernels::fitRotations<kBlock>(scaled, R, kBlock);
    for (int k = 0; k < kBlock; ++k) {
      const std::string where = "scale " + std::to_string(scale) + " lane " + std::to_string(k);
      expectRotation(lane(R, k), where);
      EXPECT_LT((lane(R, k) - lane(reference, k)).norm(), 2e-5) << where;
    }
  }
}

TEST(RotationFit, ZeroLanesAmongOthersGiveIdentity) {
  // C == 0 (every handle at one point as seen from the vertex) beside ordinary lanes.
  std::mt19937 rng(26);
  float C[9][kBlock] = {}, R[9][kBlock];
  for (int k = 1; k < kBlock; k += 2) {
    const Eigen::Matrix3d c = randomRotation(rng);
    for (int e = 0; e < 9; ++e) C[e][k] = float(c(e / 3, e % 3));
  }
  kernels::fitRotations<kBlock>(C, R, kBlock);
  for (int k = 0; k < kBlock; ++k) {
    expectRotation(lane(R, k), "lane " + std::to_string(k));
    if (k % 2 == 0)
      for (int e = 0; e < 9; ++e) EXPECT_EQ(R[e][k], e % 4 == 0 ? 1.0f : 0.0f) << "lane " << k;
    else
      EXPECT_LT((lane(R, k) - lane(C, k)).norm(), 1e-5) << "lane " << k;
  }
}

}  // namespace
}  // namespace posemls
