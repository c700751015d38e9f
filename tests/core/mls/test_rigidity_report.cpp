// The rigidity report of issue 3 (the focal falloff; issue 16's is tests/bench/quality_main.cpp): the armadillo posed with
// rigs/armadillo.json, an elbow and a knee bent by 60 degrees, every mode. Prints the table; asserts what must hold.

#include <gtest/gtest.h>

#include <cstdio>
#include <filesystem>
#include <map>

#include "posemls/mesh/mesh_io.h"
#include "posemls/mls/deformation_metrics.h"
#include "posemls/mls/deformer.h"
#include "posemls/rig/rig_io.h"
#include "test_paths.h"

namespace posemls {
namespace {

// A hinge bend: about the axis perpendicular to the bone and its parent (the elbow's or
// knee's own axis), by `degrees`.
void bend(const Rig& rig, Pose& pose, const std::string& name, float degrees) {
  const int i = rig.find(name);
  ASSERT_GE(i, 0) << name;
  const RigHandle& bone = rig.handles[i];
  const RigHandle& parent = rig.handles[bone.parent];
  Eigen::Vector3f axis = (parent.tail - parent.head).cross(bone.tail - bone.head);
  if (axis.norm() < 1e-6f) axis = Eigen::Vector3f::UnitX();
  pose.locals[i].rotation = Eigen::AngleAxisf(degrees * float(M_PI) / 180.0f, axis.normalized());
}

struct Measured {
  EdgeStretch stretch;
  double rotationDeviation;  // degrees from the exact rigid mode's local rotations
  double handFollow;         // mean local rotation of the hand's vertices / the bone's 60 degrees
};

TEST(RigidityReport, ArmadilloElbowAndKneeBentSixtyDegrees) {
  const auto meshPath = test::sharedMesh("armadillo.obj");
  if (!std::filesystem::exists(meshPath)) GTEST_SKIP() << "needs " << meshPath;
  const Mesh mesh = loadMesh(meshPath);
  const Rig rig = loadRig(test::sourceDir() / "rigs" / "armadillo.json");
  Pose pose = Pose::rest(rig.handles.size());
  bend(rig, pose, "forearm.L", 60.0f);
  bend(rig, pose, "shin.R", 60.0f);
  const auto posed = poseRig(rig, pose);

  auto run = [&](TransformMode mode, float alpha, float frameWeight, std::vector<Eigen::Quaternionf>* rotations) {
    DeformOptions options;
    options.mode = mode;
    options.weights.alpha = alpha;
    options.frameWeight = frameWeight;
    options.weights.falloff = Falloff::Focal;  // the paper's weighting: this table predates the surface falloff
    Deformer deformer(mesh, rig.deformationHandles(), options);
    std::vector<Eigen::Vector3f> out(mesh.positions.size());
    deformer.deform(posed, out);
    for (const auto& p : out) EXPECT_TRUE(p.allFinite());
    *rotations = localRotations(mesh.positions, out, mesh.triangles);
    // The hand's vertices: those whose largest weight is the hand's.
    const int hand = rig.find("hand.L");
    double follow = 0.0;
    int count = 0;
    for (std::size_t v = 0; v < mesh.positions.size(); ++v) {
      float best = 0.0f;
      int owner = -1;
      for (std::size_t h = 0; h < rig.handles.size(); ++h)
        if (deformer.weights().weightsOf(h)[v] > best) best = deformer.weights().weightsOf(h)[v], owner = int(h);
      if (owner == hand) follow += (*rotations)[v].angularDistance(Eigen::Quaternionf::Identity()), ++count;
    }
    return std::make_pair(edgeStretch(mesh.positions, out, mesh.triangles), count ? follow / count * 180.0 / M_PI / 60.0 : 0.0);
  };

  // The exact rigid mode's local rotations at each alpha: the reference of that alpha's rows.
  std::map<float, std::vector<Eigen::Quaternionf>> rigidAt;
  for (float alpha : {1.0f, 2.0f, 3.0f}) run(TransformMode::Rigid, alpha, 1.0f, &rigidAt[alpha]);
  std::printf(
      "\n| mode | alpha | frame weight | mean edge change | max edge change | rotation vs exact rigid, same alpha (deg) | hand "
      "follows bend |\n");
  std::printf("|---|---|---|---|---|---|---|\n");
  std::map<std::string, Measured> results;
  for (float alpha : {1.0f, 2.0f}) {
    for (TransformMode mode :
         {TransformMode::Rigid, TransformMode::RigidFast, TransformMode::Similarity, TransformMode::Affine}) {
      std::vector<Eigen::Quaternionf> rotations;
      const auto [stretch, follow] = run(mode, alpha, 1.0f, &rotations);
      const Measured m{stretch, meanRotationDifferenceDegrees(rotations, rigidAt[alpha]), follow};
      results[std::string(modeName(mode)) + "/" + std::to_string(int(alpha))] = m;
      std::printf("| %s | %.0f | 1 | %.4f | %.3f | %.3f | %.0f%% |\n", modeName(mode), alpha, m.stretch.mean, m.stretch.max,
                  m.rotationDeviation, 100.0 * m.handFollow);
    }
  }
  // How alpha and the ellipsoid frame weight trade locality against smoothness (METHOD.md).
  for (float alpha : {1.0f, 2.0f, 3.0f})
    for (float frameWeight : {4.0f, 16.0f}) {
      std::vector<Eigen::Quaternionf> rotations;
      const auto [stretch, follow] = run(TransformMode::Rigid, alpha, frameWeight, &rotations);
      std::printf("| rigid | %.0f | %.0f | %.4f | %.3f | %.3f | %.0f%% |\n", alpha, frameWeight, stretch.mean, stretch.max,
                  meanRotationDifferenceDegrees(rotations, rigidAt[alpha]), 100.0 * follow);
    }
  const Measured& paper = results["rigid/1"];
  const Measured& ours = results["rigid/2"];  // the focal falloff's former default alpha
  EXPECT_NEAR(paper.rotationDeviation, 0.0, 1e-6);
  EXPECT_NEAR(ours.rotationDeviation, 0.0, 1e-6);
  EXPECT_GT(results["rigid-fast/1"].rotationDeviation, 0.0);
  // The exact fit stretches edges no more than the paper's fast fit, and no mode tears the mesh.
  EXPECT_LE(paper.stretch.mean, results["rigid-fast/1"].stretch.mean * 1.05);
  for (const auto& [name, m] : results) EXPECT_LT(m.stretch.mean, 0.1) << name;
  // Why alpha 2 was the focal falloff's default: less distortion and a hand that follows its bone further.
  EXPECT_LT(ours.stretch.mean, paper.stretch.mean);
  EXPECT_GT(ours.handFollow, paper.handFollow);
  EXPECT_GT(ours.handFollow, 0.55);
}

}  // namespace
}  // namespace posemls
