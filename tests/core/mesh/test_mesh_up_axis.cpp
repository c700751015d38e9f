// Tests of flatSideUpAxis and the axis helpers, on the shared meshes and the figure turned
// every way the hard-mesh corpus turns them.

#include <gtest/gtest.h>

#include "hard_meshes.h"
#include "posemls/figure/figure.h"
#include "posemls/mesh/mesh_io.h"
#include "posemls/mesh/mesh_up_axis.h"
#include "test_meshes.h"
#include "test_paths.h"

using namespace posemls;

TEST(UpAxis, NamesParseAndRotations) {
  for (int i = 0; i < 6; ++i) {
    const auto axis = static_cast<UpAxis>(i);
    EXPECT_EQ(parseUpAxis(upAxisName(axis)), axis);
    const Eigen::Matrix3f r = rotationToYUp(axis);
    EXPECT_TRUE((r * upVector(axis)).isApprox(Eigen::Vector3f::UnitY(), 1e-6f)) << upAxisName(axis);
    EXPECT_NEAR(r.determinant(), 1.0f, 1e-6f);
    EXPECT_TRUE((r * r.transpose()).isIdentity(1e-6f));
  }
  EXPECT_EQ(parseUpAxis("Z"), UpAxis::PosZ);
  EXPECT_EQ(parseUpAxis("-Y"), UpAxis::NegY);
  EXPECT_FALSE(parseUpAxis("up"));
  EXPECT_FALSE(parseUpAxis(""));
}

TEST(UpAxis, DetectedOnMeshesTurnedEveryWay) {
  FigureOptions figure;
  figure.resolution = 96;
  std::vector<std::pair<std::string, Mesh>> bases = {{"figure", makeFigure(figure)}};
  for (const char* name : {"armadillo_14k.obj", "bunny.obj", "human_man.obj"})
    bases.emplace_back(name, loadMesh(test::sharedMesh(name)));
  for (const auto& [name, base] : bases) {
    const UpAxisGuess guess = flatSideUpAxis(base);
    EXPECT_EQ(guess.axis, UpAxis::PosY) << name;
    EXPECT_GT(guess.confidence, 0.2f) << name;
    for (const test::HardMesh& hard : test::hardMeshes(name, base)) {
      if (!hard.closed) continue;  // the cut variants lose part of their ground
      EXPECT_TRUE(upVector(flatSideUpAxis(hard.mesh).axis).isApprox(hard.up))
          << hard.name << ": got " << upAxisName(flatSideUpAxis(hard.mesh).axis);
    }
    const Mesh negY = test::turnedUp(base, -Eigen::Vector3f::UnitY());
    EXPECT_EQ(flatSideUpAxis(negY).axis, UpAxis::NegY) << name;
  }
}

TEST(UpAxis, NoGroundMeansYWithNoConfidence) {
  EXPECT_EQ(flatSideUpAxis(Mesh{}).axis, UpAxis::PosY);
  EXPECT_EQ(flatSideUpAxis(Mesh{}).confidence, 0.0f);
}
