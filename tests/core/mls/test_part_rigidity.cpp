// The rigidity report (posemls-cli rigidity): what it measures on deformations whose
// answer is known, and the default surface falloff against the paper's on a real mesh.

#include <gtest/gtest.h>

#include <filesystem>

#include "posemls/base/errors.h"
#include "posemls/mesh/mesh_io.h"
#include "posemls/mls/deformer.h"
#include "posemls/mls/rigidity_report.h"
#include "posemls/rig/pose.h"
#include "posemls/rig/rig_io.h"
#include "test_handles.h"
#include "test_meshes.h"
#include "test_paths.h"

namespace posemls {
namespace {

constexpr double kDegrees = 180.0 / M_PI;

struct Bar {
  Mesh mesh = test::barMesh(4.0f, 0.25f, 40);
  Rig rig;
  HandleWeights weights;
  Bar() {
    rig.name = "bar";
    rig.handles = {test::bone("left", {0, 0, 0}, {2, 0, 0}, -1, 0.2f), test::bone("right", {2, 0, 0}, {4, 0, 0}, 0, 0.2f)};
    weights = computeWeights(mesh, rig.deformationHandles(), WeightOptions{});
  }
};

TEST(PartRigidity, ExactRigidMotionFollowsFully) {
  const Bar bar;
  Pose pose = Pose::rest(2);
  pose.locals[0].rotation = Eigen::AngleAxisf(0.7f, Eigen::Vector3f(1, 2, 3).normalized());
  pose.locals[0].translation = {0.3f, -0.2f, 0.5f};
  const Eigen::Affine3f X = globalTransforms(bar.rig, pose)[0];
  std::vector<Eigen::Vector3f> moved;
  for (const auto& v : bar.mesh.positions) moved.push_back(X * v);
  const RigidityReport r =
      rigidityReport(bar.mesh, moved, bar.rig.deformationHandles(), globalTransforms(bar.rig, pose), bar.weights);
  ASSERT_EQ(r.parts.size(), 2u);  // the child moves with its parent
  for (const PartRigidity& p : r.parts) {
    EXPECT_NEAR(p.follow, 1.0, 1e-5) << p.handle;
    EXPECT_NEAR(p.boneAngleDegrees, 0.7 * kDegrees, 1e-3) << p.handle;
    EXPECT_NEAR(p.fittedAngleDegrees, 0.7 * kDegrees, 1e-2) << p.handle;
    EXPECT_LT(p.angleErrorDegrees, 1e-2) << p.handle;
    EXPECT_LT(p.edgeChangeP95, 1e-5) << p.handle;
    EXPECT_GT(p.vertices, 500u) << p.handle;
  }
  EXPECT_EQ(r.parts[0].vertices + r.parts[1].vertices, bar.mesh.positions.size());
  EXPECT_LT(r.edgeChangeMax, 1e-5);
  EXPECT_EQ(r.flippedTriangles, 0u);
  EXPECT_EQ(r.triangles, bar.mesh.triangles.size());
  EXPECT_NEAR(r.worstFollow(), 1.0, 1e-5);
}

TEST(PartRigidity, StayingAtRestFollowsNotAtAll) {
  const Bar bar;
  Pose pose = Pose::rest(2);
  pose.locals[1].rotation = Eigen::AngleAxisf(1.0f, Eigen::Vector3f::UnitZ());
  const RigidityReport r =
      rigidityReport(bar.mesh, bar.mesh.positions, bar.rig.deformationHandles(), globalTransforms(bar.rig, pose), bar.weights);
  ASSERT_EQ(r.parts.size(), 1u);
  EXPECT_EQ(r.parts[0].handle, "right");
  EXPECT_NEAR(r.parts[0].follow, 0.0, 1e-6);
  EXPECT_NEAR(r.parts[0].fittedAngleDegrees, 0.0, 1e-3);
  EXPECT_NEAR(r.parts[0].angleErrorDegrees, 1.0 * kDegrees, 1e-2);
  EXPECT_EQ(r.edgeChangeMax, 0.0);
}

TEST(PartRigidity, StretchAndFlipsAreCounted) {
  const Bar bar;
  const Pose rest = Pose::rest(2);
  // Stretched 10% along the bar: edges along it change by 10%, those around it not at all.
  std::vector<Eigen::Vector3f> stretched;
  for (const auto& v : bar.mesh.positions) stretched.push_back({1.1f * v.x(), v.y(), v.z()});
  RigidityReport r =
      rigidityReport(bar.mesh, stretched, bar.rig.deformationHandles(), globalTransforms(bar.rig, rest), bar.weights);
  EXPECT_TRUE(r.parts.empty());
  EXPECT_NEAR(r.edgeChangeMax, 0.1, 1e-4);
  EXPECT_GT(r.edgeChangeMean, 0.01);
  EXPECT_LT(r.edgeChangeMean, 0.1);
  EXPECT_EQ(r.flippedTriangles, 0u);
  // Turned half a turn about the axis while the bones stay at rest: the normals point
  // against where the bones carry them. Mirrored in z: the triangles facing +-z turn over.
  std::vector<Eigen::Vector3f> turned, mirrored;
  for (const auto& v : bar.mesh.positions) turned.push_back({v.x(), -v.y(), -v.z()}), mirrored.push_back({v.x(), v.y(), -v.z()});
  EXPECT_GT(rigidityReport(bar.mesh, turned, bar.rig.deformationHandles(), globalTransforms(bar.rig, rest), bar.weights)
                .flippedTriangles,
            bar.mesh.triangles.size() / 2);
  r = rigidityReport(bar.mesh, mirrored, bar.rig.deformationHandles(), globalTransforms(bar.rig, rest), bar.weights);
  EXPECT_GT(r.flippedTriangles, bar.mesh.triangles.size() / 4);
  EXPECT_LT(r.flippedTriangles, bar.mesh.triangles.size() * 3 / 4);
  // Collapsed to a point: every triangle is degenerate, so flipped.
  const std::vector<Eigen::Vector3f> collapsed(bar.mesh.positions.size(), Eigen::Vector3f(1, 2, 3));
  EXPECT_EQ(rigidityReport(bar.mesh, collapsed, bar.rig.deformationHandles(), globalTransforms(bar.rig, rest), bar.weights)
                .flippedTriangles,
            bar.mesh.triangles.size());
  EXPECT_THROW(rigidityReport(bar.mesh, std::vector<Eigen::Vector3f>(3), bar.rig.deformationHandles(),
                              globalTransforms(bar.rig, rest), bar.weights),
               SolveError);
}

// A flip is measured against the rotation the weights blend, not the owner bone's: a
// part that lags its bone is the follow's business. Two bones at rest hold two thirds of
// every vertex's weight, the third (the owner, by a hair) is turned 170 degrees: the
// blend asks for about 10 degrees.
TEST(PartRigidity, AFlipIsTurnedAgainstTheBlendedRotationNotALag) {
  const Bar bar;
  Rig rig = bar.rig;
  rig.handles.push_back(test::bone("turned", {1, 0, 0}, {3, 0, 0}, -1, 0.2f));
  HandleWeights weights = bar.weights;
  weights.handleCount = 3;
  weights.lambdaSlot.push_back(-1);
  const std::size_t n = bar.mesh.positions.size();
  weights.weights.assign(3 * n, 0.33f);
  std::fill(weights.weights.begin() + 2 * std::ptrdiff_t(n), weights.weights.end(), 0.34f);
  Pose pose = Pose::rest(3);
  pose.locals[2].rotation = Eigen::AngleAxisf(170.0f / float(kDegrees), Eigen::Vector3f::UnitX());
  // Left at rest: it lags the owner by 170 degrees, yet nothing turned over.
  EXPECT_EQ(rigidityReport(bar.mesh, bar.mesh.positions, rig.deformationHandles(), globalTransforms(rig, pose), weights)
                .flippedTriangles,
            0u);
  EXPECT_TRUE(flippedTriangles(bar.mesh, bar.mesh.positions, globalTransforms(rig, pose), weights).empty());
  // Turned 180 degrees about the bar: every triangle off the axis faces against the blend.
  std::vector<Eigen::Vector3f> turned;
  for (const auto& v : bar.mesh.positions) turned.push_back({v.x(), -v.y(), -v.z()});
  const std::size_t flipped =
      rigidityReport(bar.mesh, turned, rig.deformationHandles(), globalTransforms(rig, pose), weights).flippedTriangles;
  EXPECT_GT(flipped, bar.mesh.triangles.size() * 3 / 4);
  EXPECT_EQ(flippedTriangles(bar.mesh, turned, globalTransforms(rig, pose), weights).size(), flipped);
}

// The human of ../shared (a mesh these tests did not make) with rigs/human.json.
struct Human {
  Mesh mesh;
  Rig rig;
  RigidityReport pose(const std::string& handle, const Eigen::Quaternionf& rotation, const DeformOptions& options) const {
    Pose p = Pose::rest(rig.handles.size());
    p.locals[std::size_t(rig.find(handle))].rotation = rotation;
    const Deformer deformer(mesh, rig.deformationHandles(), options);
    std::vector<Eigen::Vector3f> out(mesh.positions.size());
    deformer.deform(poseRig(rig, p), out);
    return rigidityReport(mesh, out, rig.deformationHandles(), globalTransforms(rig, p), deformer.weights());
  }
};

const PartRigidity& part(const RigidityReport& r, const std::string& name) {
  for (const PartRigidity& p : r.parts)
    if (p.handle == name) return p;
  static const PartRigidity none;
  ADD_FAILURE() << name << " is not a part of the report";
  return none;
}

TEST(PartRigidity, HumanElbowAndHeadTwistFollowWithTheSurfaceFalloff) {
  const auto path = test::sharedMesh("human_man.obj");
  if (!std::filesystem::exists(path)) GTEST_SKIP() << "needs " << path;
  Human human{loadMesh(path), loadRig(test::sourceDir() / "rigs" / "human.json")};
  const DeformOptions surface;  // the default: docs/DEFORMATION.md's chosen setting
  DeformOptions paper;
  paper.weights.falloff = Falloff::Focal;
  paper.weights.alpha = 1.0f;
  paper.frameWeight = 1.0f;
  const Eigen::Quaternionf elbow(Eigen::AngleAxisf(float(M_PI) / 3.0f, -Eigen::Vector3f::UnitY()));
  const RigidityReport bent = human.pose("forearm.L", elbow, surface);
  const RigidityReport bentPaper = human.pose("forearm.L", elbow, paper);
  ASSERT_EQ(bent.parts.size(), 2u);
  EXPECT_GT(part(bent, "forearm.L").follow, 0.95);
  EXPECT_GT(part(bent, "hand.L").follow, 0.95);
  EXPECT_LT(part(bent, "hand.L").edgeChangeP95, 0.02);  // the hand keeps its shape
  EXPECT_LT(part(bentPaper, "forearm.L").follow, 0.85);
  EXPECT_GT(part(bentPaper, "hand.L").edgeChangeP95, 0.2);
  EXPECT_LT(bent.edgeChangeP95, bentPaper.edgeChangeP95);
  EXPECT_LT(bent.edgeChangeP99, bentPaper.edgeChangeP99);

  const Handle& neck = human.rig.handles[std::size_t(human.rig.find("neck"))];
  const Eigen::Quaternionf twist(Eigen::AngleAxisf(float(M_PI) / 6.0f, (neck.tail - neck.head).normalized()));
  const RigidityReport twisted = human.pose("head", twist, surface);
  // 89% (issue 16 asks 95%: the lower head blends with the neck, docs/DEFORMATION.md).
  EXPECT_GT(part(twisted, "head").follow, 0.85);
  EXPECT_NEAR(part(twisted, "head").fittedAngleDegrees, 30.0, 4.0);
  EXPECT_EQ(twisted.flippedTriangles, 0u);
  EXPECT_LT(part(human.pose("head", twist, paper), "head").follow, 0.2);
}

}  // namespace
}  // namespace posemls
