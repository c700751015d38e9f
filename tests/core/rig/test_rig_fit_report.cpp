// Tests of the fit's per-chain report: the chains of a rig, the checks (inside, own limb,
// limb's end), the mirror retry, a given up axis, inside-out meshes and meshes that cannot
// be rigged.

#include <gtest/gtest.h>

#include <algorithm>

#include <cstdlib>
#include "hard_meshes.h"

#include "posemls/base/errors.h"
#include "posemls/figure/figure.h"
#include "posemls/mesh/mesh_io.h"
#include "posemls/mesh/mesh_orientation.h"
#include "posemls/rig/rig_fit.h"
#include "posemls/rig/rig_io.h"
#include "rig/rig_fit_internal.h"
#include "test_meshes.h"
#include "test_paths.h"

using namespace posemls;

namespace {

Rig biped() { return loadRig(test::sourceDir() / "rigs" / "biped.json"); }
const Mesh& human() {
  static const Mesh mesh = loadMesh(test::sharedMesh("human_man.obj"));
  return mesh;
}
const ChainReport& chainOf(const std::vector<ChainReport>& chains, int handle) {
  for (const ChainReport& c : chains)
    if (std::find(c.handles.begin(), c.handles.end(), handle) != c.handles.end()) return c;
  throw std::runtime_error("handle in no chain");
}
void expectEveryJointInside(const Rig& rig, const Mesh& mesh, const std::string& what) {
  Mesh outward = mesh;
  orientOutward(outward);
  for (const RigHandle& h : rig.handles)
    for (const Eigen::Vector3f& p : {h.head, h.tail})
      EXPECT_GT(windingNumber(outward, p.cast<double>()), 0.5) << what << ": " << h.name << " outside";
}

}  // namespace

TEST(FitReport, ChainsCoverEveryHandleOnce) {
  const Rig rig = biped();
  std::vector<int> seen(rig.handles.size(), 0);
  for (const auto& chain : rigChains(rig)) {
    ASSERT_FALSE(chain.empty());
    for (std::size_t i = 1; i < chain.size(); ++i) EXPECT_EQ(rig.handles[chain[i]].parent, chain[i - 1]);
    for (int h : chain) ++seen[h];
  }
  for (std::size_t h = 0; h < seen.size(); ++h) EXPECT_EQ(seen[h], 1) << rig.handles[h].name;
}

TEST(FitReport, TheHumanFitsWithEveryChainPlaced) {
  const FitResult fit = fitRig(biped(), human());
  ASSERT_FALSE(fit.chains.empty());
  EXPECT_EQ(fit.failedChains(), 0);
  for (const ChainReport& c : fit.chains)
    if (c.status == ChainStatus::Failed) ADD_FAILURE() << c.name << ": " << (c.problems.empty() ? "" : c.problems[0]);
  expectEveryJointInside(fit.rig, human(), "human");
}

TEST(FitReport, ChecksFindAJointOutsideAndAChainInAnotherLimb) {
  FitResult fit = fitRig(biped(), human());
  const TriangleGrid grid(human());
  Rig rig = fit.rig;
  const int hand = rig.find("hand.R");
  ASSERT_GE(hand, 0);
  rig.handles[hand].tail += Eigen::Vector3f(0, 1.0f, 0);  // a metre above the hand: in the air
  auto chains = checkRigChains(rig, grid);
  const ChainReport& arm = chainOf(chains, hand);
  EXPECT_EQ(arm.status, ChainStatus::Failed);
  EXPECT_NE(std::find(arm.failedJoints.begin(), arm.failedJoints.end(), "hand.R tail"), arm.failedJoints.end());
  EXPECT_NE(arm.problems.front().find("outside the mesh"), std::string::npos) << arm.problems.front();

  // The right arm folded into the head: inside the mesh, but in another chain's limb.
  rig = fit.rig;
  const int head = rig.find("head");
  ASSERT_GE(head, 0);
  const Eigen::Vector3f headMiddle = 0.5f * (rig.handles[head].head + rig.handles[head].tail);
  rig.handles[hand].tail = headMiddle;
  chains = checkRigChains(rig, grid);
  const ChainReport& folded = chainOf(chains, hand);
  EXPECT_EQ(folded.status, ChainStatus::Failed);
  const bool shares = std::any_of(folded.problems.begin(), folded.problems.end(),
                                  [](const std::string& p) { return p.find("shares a limb with chain") != std::string::npos; });
  EXPECT_TRUE(shares) << folded.problems.front();

  // The retry puts it back as the left arm's mirror image.
  const int fixed = fit_detail::mirrorFailedChains(rig, chains, grid, 0.6f);
  EXPECT_GE(fixed, 1);
  const ChainReport& retried = chainOf(chains, hand);
  EXPECT_NE(retried.status, ChainStatus::Failed);
  EXPECT_NE(retried.retry.find("mirrored from"), std::string::npos);
  EXPECT_LT((rig.handles[hand].tail - rig.symmetry.reflect(rig.handles[rig.find("hand.L")].tail)).norm(), 1e-5f);
}

TEST(FitReport, InsideOutAndTurnedMeshesFitTheSame) {
  const Mesh insideOut = test::mirroredX(human());  // mirrored: every face inside-out
  ASSERT_EQ(analyzeOrientation(insideOut).orientation, SurfaceOrientation::InsideOut);
  const FitResult fit = fitRig(biped(), insideOut);
  EXPECT_EQ(fit.failedChains(), 0);
  EXPECT_TRUE(fit.outside.empty());
  expectEveryJointInside(fit.rig, insideOut, "inside-out human");

  // Z-up with the up axis given: the rig comes back in the mesh's frame, up along +Z.
  const Mesh zUp = test::turnedUp(human(), Eigen::Vector3f::UnitZ());
  FitOptions options;
  options.up = UpAxis::PosZ;
  const FitResult turned = fitRig(biped(), zUp, options);
  EXPECT_EQ(turned.failedChains(), 0);
  expectEveryJointInside(turned.rig, zUp, "z-up human");
  EXPECT_GT((turned.rotation * Eigen::Vector3f::UnitY()).z(), 0.99f);
  const Rig& r = turned.rig;
  EXPECT_GT(r.handles[r.find("head")].tail.z(), r.handles[r.find("foot.L")].tail.z());
}

TEST(FitReport, MeshesThatCannotBeRiggedSaySoPerChain) {
  // No faces: an error naming the problem.
  Mesh cloud;
  cloud.positions = {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}};
  try {
    fitRig(biped(), cloud);
    ADD_FAILURE() << "no error for a point cloud";
  } catch (const RigError& e) {
    EXPECT_NE(std::string(e.what()).find("no triangles"), std::string::npos) << e.what();
  }
  // A flat sheet: an error (nothing to stand in), or every chain failed; never a joint outside reported as placed.
  const Mesh sheet = test::gridMesh(20, 20, [](float s, float t) { return Eigen::Vector3f(s, t, 0.0f); });
  try {
    const FitResult fit = fitRig(biped(), sheet);
    EXPECT_EQ(fit.failedChains(), int(fit.chains.size()));
  } catch (const RigError& e) {
    EXPECT_FALSE(std::string(e.what()).empty());
  }
  // A single sphere: a report for every chain; those placed are inside and their end in no other chain's limb.
  const Mesh ball = test::sphereMesh(24, 32, 0.5f);
  const FitResult fit = fitRig(biped(), ball);
  EXPECT_EQ(fit.chains.size(), rigChains(biped()).size());
  EXPECT_GT(fit.failedChains(), 0) << "a whole biped cannot have every limb in its own part of a ball";
  const TriangleGrid grid(ball);
  for (const ChainReport& c : fit.chains) {
    if (c.status == ChainStatus::Failed) {
      EXPECT_FALSE(c.problems.empty()) << c.name;
      continue;
    }
    for (int h : c.handles) EXPECT_TRUE(grid.contains(fit.rig.handles[h].tail)) << c.name;
  }
}

TEST(FitReport, FigureTemplateAtResolution400KeepsTheRightArmOutOfTheEar) {
  // Without the report the right arm chain went into the ear at this resolution (128-300 fit).
  if (!std::getenv("POSEMLS_LARGE_TESTS")) GTEST_SKIP() << "set POSEMLS_LARGE_TESTS=1 (the figure at 400 takes 15 s)";
  FigureOptions options;
  options.resolution = 400;
  const Mesh figure = makeFigure(options);
  const FitResult fit = fitRig(loadRig(test::sourceDir() / "rigs" / "figure.json"), figure);
  EXPECT_EQ(fit.failedChains(), 0);
  const Rig& rig = fit.rig;
  const Eigen::Vector3f left = rig.handles[rig.find("hand.L")].tail, right = rig.handles[rig.find("hand.R")].tail;
  EXPECT_LT((rig.symmetry.reflect(right) - left).norm(), 0.1f) << "hand.R at " << right.transpose();
}
