// The pose evaluation every consumer calls: IK control tracks, baking IK to FK keys,
// and the chains in rig and project files.

#include <gtest/gtest.h>

#include <fstream>

#include "posemls/animation/pose_evaluation.h"
#include "posemls/base/errors.h"
#include "posemls/project/project.h"
#include "posemls/rig/rig_io.h"
#include "test_handles.h"
#include "test_paths.h"

namespace posemls {
namespace {

Rig figureWithLegChain() {
  Rig rig = loadRig(test::sourceDir() / "rigs" / "figure.json");
  rig.ikChains.push_back(makeIkChain(rig, rig.find("foot.L")));
  return rig;
}

Eigen::Vector3f footPivot(const Rig& rig, const Pose& pose) {
  const int i = rig.find("foot.L");
  return globalTransforms(rig, pose)[i] * rig.handles[i].pivot();
}

TEST(PoseEvaluation, TargetPoleAndBlendTracksDriveTheChain) {
  const Rig rig = figureWithLegChain();
  const IkChain& chain = rig.ikChains[0];
  Clip clip;
  insertKey(clip, chain.name, TranslationKey{0, {0, 0.1f, 0}, Interpolation::Linear});
  insertKey(clip, chain.name, TranslationKey{10, {0, 0.3f, 0.2f}, Interpolation::Linear});
  insertKey(clip, ikPoleTrack(chain), TranslationKey{0, {0.2f, 0, 0}});
  insertKey(clip, ikBlendTrack(chain), TranslationKey{0, {1, 0, 0}, Interpolation::Linear});
  insertKey(clip, ikBlendTrack(chain), TranslationKey{10, {0, 0, 0}});
  const auto controls = sampleIkControls(clip, rig, 5);
  ASSERT_EQ(controls.size(), 1u);
  EXPECT_TRUE(controls[0].targetOffset.isApprox(Eigen::Vector3f(0, 0.2f, 0.1f)));
  EXPECT_TRUE(controls[0].poleOffset.isApprox(Eigen::Vector3f(0.2f, 0, 0)));
  EXPECT_NEAR(controls[0].blend, 0.5f, 1e-6f);
  // Blend 1 at frame 0: on the target; blend 0 at frame 10: plain FK (the rest pose).
  EXPECT_LT((footPivot(rig, evaluatePose(clip, rig, 0)) - (chain.target + Eigen::Vector3f(0, 0.1f, 0))).norm(), 1e-5f);
  EXPECT_LT((footPivot(rig, evaluatePose(clip, rig, 10)) - chain.target).norm(), 1e-6f);
}

TEST(PoseEvaluation, BakingIkToFkKeysReproducesThePoses) {
  const Rig rig = figureWithLegChain();
  const IkChain& chain = rig.ikChains[0];
  Clip clip;
  clip.endFrame = 12;
  insertKey(clip, "spine", TranslationKey{0, {0, 0, 0}, Interpolation::Linear});
  insertKey(clip, "spine", TranslationKey{12, {0.04f, -0.1f, 0.05f}, Interpolation::Linear});
  insertKey(clip, chain.name, TranslationKey{6, {0, 0.1f, 0.1f}});
  std::vector<Pose> before;
  for (int f = 0; f <= 12; ++f) before.push_back(evaluatePose(clip, rig, f));
  const std::size_t written = bakeIkToFk(clip, rig, 1);
  EXPECT_LE(written, 3u * 13u + 1u) << "at most a key per bone and frame";
  EXPECT_GE(clip.tracks.at("thigh.L").rotation.size(), 2u);
  EXPECT_NEAR(sampleIkControls(clip, rig, 7)[0].blend, 0.0f, 0.0f);
  Rig fkOnly = rig;
  fkOnly.ikChains.clear();
  for (int f = 0; f <= 12; ++f) {
    const Pose after = evaluatePose(clip, rig, f);
    EXPECT_LT((footPivot(rig, after) - footPivot(rig, before[f])).norm(), 1e-5f) << "frame " << f;
    // With the chain gone the baked keys alone give the same pose.
    EXPECT_LT((footPivot(fkOnly, sampleClip(clip, fkOnly, f)) - footPivot(rig, before[f])).norm(), 1e-4f) << "frame " << f;
  }
  EXPECT_THROW(bakeIkToFk(clip, rig, 0), ProjectError);
}

// Issue 37: `clip --bake-ik` on a 300,001-frame clip wrote a 334 MB project no command could
// open. Keys go only where the IK turns a bone: a target that holds still between two keys
// far apart costs a key every kBakeIkLongestGap frames, and the pose stays the IK's.
TEST(PoseEvaluation, BakingALongClipKeysSparsely) {
  const Rig rig = figureWithLegChain();
  const IkChain& chain = rig.ikChains[0];
  Clip clip;
  clip.endFrame = 300000;
  insertKey(clip, chain.name, TranslationKey{0, {0, 0.1f, 0.1f}, Interpolation::Linear});
  insertKey(clip, chain.name, TranslationKey{300000, {0, 0.1f, 0.1f}, Interpolation::Linear});
  insertKey(clip, "spine", TranslationKey{1000, {0, 0, 0}, Interpolation::Linear});
  insertKey(clip, "spine", TranslationKey{1100, {0.04f, -0.1f, 0.05f}, Interpolation::Linear});
  std::vector<Eigen::Vector3f> before;
  for (double f : {0.0, 1050.0, 1100.0, 150000.0, 300000.0}) before.push_back(footPivot(rig, evaluatePose(clip, rig, f)));
  const std::size_t written = bakeIkToFk(clip, rig, 1);
  EXPECT_LT(written, 3u * (300000u / kBakeIkLongestGap + 300u)) << "not a key per frame";
  Rig fkOnly = rig;
  fkOnly.ikChains.clear();
  std::size_t i = 0;
  for (double f : {0.0, 1050.0, 1100.0, 150000.0, 300000.0})
    EXPECT_LT((footPivot(fkOnly, sampleClip(clip, fkOnly, f)) - before[i++]).norm(), 1e-4f) << "frame " << f;
}

TEST(PoseEvaluation, ChainsRoundTripThroughRigAndProjectFiles) {
  Rig rig = figureWithLegChain();
  rig.ikChains.push_back(makeIkChain(rig, rig.find("hand.R")));
  rig.ikChains[1].targetParent = "chest";
  rig.ikChains[1].blend = 0.25f;
  const auto dir = test::scratchDir("ik_round_trip");
  saveRig(rig, dir / "rig.json");
  const Rig again = loadRig(dir / "rig.json");
  EXPECT_EQ(again.ikChains, rig.ikChains);
  Project project = newProject(again);
  project.mesh.builtinFigure = true;
  insertKey(project.clip(), rig.ikChains[0].name, TranslationKey{3, {0, 0.1f, 0}});
  saveProject(project, dir / "shot.posemls");
  const Project loaded = loadProject(dir / "shot.posemls");
  EXPECT_EQ(loaded.rig.ikChains, rig.ikChains);
  EXPECT_TRUE(clipsEqual(loaded.clip(), project.clip()));
  // A rig without chains is written without the field: old files are written unchanged.
  const Rig plain = loadRig(test::sourceDir() / "rigs" / "figure.json");
  EXPECT_EQ(rigToJsonText(plain).find("\"ik\""), std::string::npos);
}

TEST(PoseEvaluation, OldProjectsLoadAndPlayUnchanged) {
  const Project project = loadProject(test::sourceDir() / "examples" / "01_figure_wave" / "figure_wave.posemls");
  EXPECT_TRUE(project.rig.ikChains.empty());
  for (double f : {0.0, 7.5, 20.0}) {
    const Pose a = evaluatePose(project.clip(), project.rig, f), b = sampleClip(project.clip(), project.rig, f);
    for (std::size_t i = 0; i < a.locals.size(); ++i) EXPECT_EQ(a.locals[i].rotation.coeffs(), b.locals[i].rotation.coeffs());
  }
}

TEST(PoseEvaluation, BadChainsInARigFile) {
  const std::string base = rigToJsonText(figureWithLegChain());
  const auto error = [&](const std::string& from, const std::string& to) {
    std::string text = base;
    const std::size_t at = text.find(from);
    EXPECT_NE(at, std::string::npos) << from;
    if (at != std::string::npos) text.replace(at, from.size(), to);
    return test::errorOf<RigError>([&] { rigFromJsonText(text, "f.json"); });
  };
  EXPECT_EQ(error("\"upper\": \"thigh.L\"", "\"upper\": \"hip.L\""),
            "rig 'f.json': ik chain 'foot.L.ik': upper bone 'hip.L' does not exist");
  EXPECT_EQ(
      error("\"lower\": \"shin.L\"", "\"lower\": \"tail\""),
      "rig 'f.json': ik chain 'foot.L.ik': 'tail' is not a child of 'thigh.L' (a chain is upper, its child, its grandchild)");
  EXPECT_EQ(error("\"upper\": \"thigh.L\"", "\"upper\": 3"),
            "rig 'f.json': ik chain 0 'foot.L.ik': field 'upper': expected a string");
  EXPECT_EQ(error("\"ik\": [", "\"ik\": [3, "), "rig 'f.json': ik chain 0: expected an object");
  EXPECT_EQ(error("\"pole\": {", "\"pole\": {\"handle\": 7, "),
            "rig 'f.json': ik chain 0 'foot.L.ik': pole: field 'handle': expected a handle name or null");
}

}  // namespace
}  // namespace posemls
