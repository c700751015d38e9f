// Tests of the fit's per-chain report: the chains of a rig and their roles, the checks
// against the mesh's structure (inside, at an extremity of the chain's role, on its side),
// a fit turned around or with its sides crossed caught, a given up axis, inside-out meshes
// and meshes that cannot be rigged.

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <map>

#include <cstdlib>
#include "hard_meshes.h"

#include "posemls/base/errors.h"
#include "posemls/figure/figure.h"
#include "posemls/mesh/mesh_io.h"
#include "posemls/mesh/mesh_orientation.h"
#include "posemls/rig/rig_fit.h"
#include "posemls/rig/rig_io.h"
#include "posemls/shape/shape_analysis.h"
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

TEST(FitReport, ChainsCoverEveryHandleOnceWithTheirRoles) {
  const Rig rig = biped();
  std::vector<int> seen(rig.handles.size(), 0);
  std::map<std::string, std::pair<ChainRole, int>> roles;
  for (const ChainReport& chain : rigChains(rig)) {
    ASSERT_FALSE(chain.handles.empty());
    for (std::size_t i = 1; i < chain.handles.size(); ++i) EXPECT_EQ(rig.handles[chain.handles[i]].parent, chain.handles[i - 1]);
    for (int h : chain.handles) ++seen[h];
    roles[chain.name] = {chain.role, chain.side};
  }
  for (std::size_t h = 0; h < seen.size(); ++h) EXPECT_EQ(seen[h], 1) << rig.handles[h].name;
  EXPECT_EQ(roles["hips"].first, ChainRole::Body);
  EXPECT_EQ(roles["thigh.L"], std::make_pair(ChainRole::Leg, 1));
  EXPECT_EQ(roles["thigh.R"], std::make_pair(ChainRole::Leg, -1));
  EXPECT_EQ(roles["shoulder.L"], std::make_pair(ChainRole::Arm, 1));
  const bool hasHead = std::any_of(roles.begin(), roles.end(), [](const auto& r) { return r.second.first == ChainRole::Head; });
  EXPECT_TRUE(hasHead);
}

TEST(FitReport, TheHumanFitsWithEveryLimbAtItsExtremity) {
  const FitResult fit = fitRig(biped(), human());
  ASSERT_FALSE(fit.chains.empty());
  EXPECT_EQ(fit.failedChains(), 0);
  EXPECT_FALSE(fit.wantsMarkers());
  for (const ChainReport& c : fit.chains) {
    if (c.status == ChainStatus::Failed) ADD_FAILURE() << c.name << ": " << (c.problems.empty() ? "" : c.problems[0]);
    if (c.role == ChainRole::Body) continue;
    EXPECT_FALSE(c.extremity.empty()) << c.name;
    if (c.role == ChainRole::Leg) {
      EXPECT_NE(c.extremity.find("foot"), std::string::npos) << c.name << ": " << c.extremity;
    }
    if (c.role == ChainRole::Head) {
      EXPECT_NE(c.extremity.find("head"), std::string::npos) << c.name << ": " << c.extremity;
    }
    if (c.side != 0) {
      EXPECT_NE(c.extremity.find(c.side > 0 ? "left" : "right"), std::string::npos) << c.name << ": " << c.extremity;
    }
  }
  expectEveryJointInside(fit.rig, human(), "human");
}

/// The chain named `name` in `chains`, with a problem containing `text`.
void expectFailedWith(const std::vector<ChainReport>& chains, const std::string& name, const std::string& text) {
  for (const ChainReport& c : chains) {
    if (c.name != name) continue;
    EXPECT_EQ(c.status, ChainStatus::Failed) << name;
    const bool found = std::any_of(c.problems.begin(), c.problems.end(), [&](const std::string& p) { return p.find(text) != std::string::npos; });
    EXPECT_TRUE(found) << name << ": no problem says '" << text << "'; first: " << (c.problems.empty() ? "none" : c.problems[0]);
    return;
  }
  ADD_FAILURE() << "no chain " << name;
}

TEST(FitReport, ChecksFindAJointOutsideAndAChainAtTheWrongExtremity) {
  const FitResult fit = fitRig(biped(), human());
  const ShapeAnalysis shape = analyseShape(human());
  const TriangleGrid grid(human());
  Rig rig = fit.rig;
  const int hand = rig.find("hand.R");
  ASSERT_GE(hand, 0);
  rig.handles[hand].tail += Eigen::Vector3f(0, 1.0f, 0);  // a metre above the hand: in the air
  auto chains = checkRigChains(rig, shape, grid);
  const ChainReport& arm = chainOf(chains, hand);
  EXPECT_EQ(arm.status, ChainStatus::Failed);
  EXPECT_FALSE(arm.failedJoints.empty());
  expectFailedWith(chains, arm.name, "leaves the mesh");

  // The head chain folded down the left leg to the foot: inside, but at a foot.
  rig = fit.rig;
  const int head = rig.find("head"), footL = rig.find("foot.L");
  ASSERT_GE(head, 0);
  rig.handles[head].tail = rig.handles[footL].tail;
  rig.handles[head].head = 0.5f * (rig.handles[footL].head + rig.handles[rig.find("shin.L")].head);
  chains = checkRigChains(rig, shape, grid);
  expectFailedWith(chains, chainOf(chains, head).name, "not at a head's extremity");
}

TEST(FitReport, AFitTurnedAroundOrWithItsSidesSwappedIsCaught) {
  // What the old alignment did on animals: the rig turned 180 degrees about up (left
  // limbs in the right ones), or left and right crossed. Every limb chain must fail.
  const FitResult fit = fitRig(biped(), human());
  const ShapeAnalysis shape = analyseShape(human());
  const TriangleGrid grid(human());
  Rig turned = fit.rig;
  const Eigen::Vector3f centre = shape.frame.planePoint;
  const Eigen::Matrix3f halfTurn = Eigen::AngleAxisf(float(M_PI), shape.frame.up).toRotationMatrix();
  for (RigHandle& h : turned.handles) h.head = centre + halfTurn * (h.head - centre), h.tail = centre + halfTurn * (h.tail - centre);
  for (const char* name : {"thigh.L", "thigh.R", "shoulder.L", "shoulder.R"})
    expectFailedWith(checkRigChains(turned, shape, grid), name, "side of the symmetry plane");

  Rig swapped = fit.rig;
  for (RigHandle& h : swapped.handles) {
    const int mirror = swapped.find(h.name.ends_with(".L") ? h.name.substr(0, h.name.size() - 2) + ".R" : "");
    if (mirror < 0) continue;
    std::swap(h.head, swapped.handles[mirror].head);
    std::swap(h.tail, swapped.handles[mirror].tail);
  }
  for (const char* name : {"thigh.L", "thigh.R", "shoulder.L", "shoulder.R"})
    expectFailedWith(checkRigChains(swapped, shape, grid), name, "side of the symmetry plane");
}

TEST(FitReport, InsideOutAndTurnedMeshesFitTheSame) {
  const Mesh insideOut = test::mirroredX(human());  // mirrored: every face inside-out
  ASSERT_EQ(analyzeOrientation(insideOut).orientation, SurfaceOrientation::InsideOut);
  const FitResult fit = fitRig(biped(), insideOut);
  EXPECT_EQ(fit.failedChains(), 0);
  expectEveryJointInside(fit.rig, insideOut, "inside-out human");

  // Z-up with the up axis given: the rig comes back in the mesh's frame, up along +Z.
  const Mesh zUp = test::turnedUp(human(), Eigen::Vector3f::UnitZ());
  FitOptions options;
  options.up = UpAxis::PosZ;
  const FitResult turned = fitRig(biped(), zUp, options);
  EXPECT_EQ(turned.failedChains(), 0);
  expectEveryJointInside(turned.rig, zUp, "z-up human");
  EXPECT_GT(turned.frame.up.z(), 0.99f);
  const Rig& r = turned.rig;
  EXPECT_GT(r.handles[r.find("head")].tail.z(), r.handles[r.find("foot.L")].tail.z());
}

TEST(FitReport, MeshesThatCannotBeRiggedSaySoPerChain) {
  // A point cloud, one triangle and a ball: no limbs. Every limb chain fails saying so,
  // the fit asks for markers, and no joint of the body is left outside.
  Mesh cloud;
  cloud.positions = {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}};
  Mesh triangle = cloud;
  triangle.triangles = {{0, 1, 2}};
  const Mesh sheet = test::gridMesh(20, 20, [](float s, float t) { return Eigen::Vector3f(s, t, 0.0f); });
  const Mesh ball = test::sphereMesh(24, 32, 0.5f);
  for (const auto& [what, mesh] : {std::pair<const char*, const Mesh*>{"cloud", &cloud}, {"one triangle", &triangle},
                                   {"ball", &ball}}) {
    SCOPED_TRACE(what);
    const FitResult fit = fitRig(biped(), *mesh);
    EXPECT_EQ(fit.chains.size(), rigChains(biped()).size());
    EXPECT_NE(fit.shapeProblem.find("no limbs found"), std::string::npos) << fit.shapeProblem;
    EXPECT_TRUE(fit.wantsMarkers());
    for (const ChainReport& c : fit.chains) {
      if (c.role != ChainRole::Body) {
        EXPECT_EQ(c.status, ChainStatus::Failed) << c.name;
        EXPECT_FALSE(c.problems.empty()) << c.name;
      }
      for (int h : c.handles) EXPECT_TRUE(fit.rig.handles[h].head.allFinite() && fit.rig.handles[h].tail.allFinite());
    }
  }
  // A sheet has no inside: whatever its corners are read as, no chain is called placed.
  const FitResult sheetFit = fitRig(biped(), sheet);
  EXPECT_EQ(sheetFit.failedChains(), int(sheetFit.chains.size()));
  const TriangleGrid grid(ball);
  const FitResult fit = fitRig(biped(), ball);
  for (const ChainReport& c : fit.chains) {
    if (c.role != ChainRole::Body) continue;
    for (int h : c.handles) EXPECT_TRUE(grid.contains(fit.rig.handles[h].tail)) << c.name << " outside the ball";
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
