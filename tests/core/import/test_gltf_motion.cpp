// A glTF skin's animation as a motion to retarget (issue 35: import-motion MOTION.glb).
// CesiumMan's walk put back on CesiumMan's own skin rig gives the clip `--rig skin`
// reads from the file (the bind pose is the rest, each joint's skinning transform its
// turn); the animation is chosen by name; files without a skin or an animation, a name
// not in the file and --clip on a BVH are refused naming the file.

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>

#include "posemls/animation/pose_evaluation.h"
#include "posemls/base/errors.h"
#include "posemls/import/gltf_skin.h"
#include "posemls/import/motion_capture.h"
#include "posemls/import/motion_retarget.h"
#include "posemls/mesh/geometry.h"
#include "posemls/mesh/mesh_io.h"
#include "test_handles.h"
#include "test_paths.h"

namespace posemls {
namespace {

std::filesystem::path cesiumMan() { return test::sharedMesh("../anim/CesiumMan.gltf"); }

std::string errorOf(const std::function<void()>& f) { return test::errorOf<ProjectError>(f); }

TEST(GltfMotion, CesiumMansWalkOnItsOwnSkinIsTheFilesClip) {
  if (!std::filesystem::exists(cesiumMan())) GTEST_SKIP() << "needs " << cesiumMan();
  const SkinImport skin = importGltfSkin(cesiumMan());
  ASSERT_EQ(skin.clips.size(), 1u);
  EXPECT_EQ(gltfAnimationNames(cesiumMan()), std::vector<std::string>{"animation_0"});
  const MotionCapture motion = loadMotion(cesiumMan());
  EXPECT_NEAR(motion.fps, 30.0, 1e-9);
  EXPECT_EQ(double(motion.frames), skin.clips[0].endFrame + 1.0);
  const MotionMapping mapping = mapMotion(skin.rig, motion);
  EXPECT_EQ(mapping.pairs.size(), skin.rig.handles.size()) << "the skin's joints by their names";
  EXPECT_TRUE(mapping.droppedJoints.empty());
  const Clip retargeted = retargetMotion(skin.rig, motion, mapping, "walk");
  const float diagonal = boundingBox(loadMesh(cesiumMan()).positions).diagonal();
  float worst = 0.0f;
  for (double f = 0.0; f <= skin.clips[0].endFrame; f += 5.0) {
    const auto file = poseRig(skin.rig, evaluatePose(skin.clips[0], skin.rig, f));
    const auto ours = poseRig(skin.rig, evaluatePose(retargeted, skin.rig, f));
    for (std::size_t b = 0; b < file.size(); ++b)
      worst = std::max({worst, (file[b].head - ours[b].head).norm(), (file[b].tail - ours[b].tail).norm()});
  }
  EXPECT_LT(worst, 0.01f * diagonal) << "every joint where the file's own clip puts it";
}

TEST(GltfMotion, BadChoicesAndFilesWithoutMotionAreRefused) {
  if (!std::filesystem::exists(cesiumMan())) GTEST_SKIP() << "needs " << cesiumMan();
  EXPECT_NE(errorOf([] { loadMotion(cesiumMan(), "run"); }).find("no animation 'run' (it has animation_0)"), std::string::npos);
  const auto walk = test::sharedMesh("../anim/cmu_12_01_walk.bvh");
  if (std::filesystem::exists(walk)) {
    EXPECT_NE(errorOf([&] { loadMotion(walk, "walk"); }).find("a BVH file holds one motion"), std::string::npos);
  }
  const std::filesystem::path dir = test::scratchDir("gltf_motion");
  nlohmann::json doc = nlohmann::json::parse(std::ifstream(cesiumMan()));
  doc.erase("animations");
  std::ofstream(dir / "still.gltf") << doc.dump();
  const std::string still = errorOf([&] { loadMotion(dir / "still.gltf"); });
  EXPECT_NE(still.find("still.gltf"), std::string::npos) << still;
  EXPECT_NE(still.find("no animation to import"), std::string::npos) << still;
  doc.erase("skins");
  for (auto& node : doc["nodes"]) node.erase("skin");
  std::ofstream(dir / "bare.gltf") << doc.dump();
  EXPECT_NE(errorOf([&] { loadMotion(dir / "bare.gltf"); }).find("no skin"), std::string::npos);
  std::ofstream(dir / "walk.fbx") << "x";
  EXPECT_NE(errorOf([&] { loadMotion(dir / "walk.fbx"); }).find("expected a .bvh, .gltf or .glb file"), std::string::npos);
}

}  // namespace
}  // namespace posemls
