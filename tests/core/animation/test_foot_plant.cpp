// Planted feet (issue 35): the shared CMU walk on the biped template fitted to the shared
// human. With plantFeet the ankles hold still while down (slide under 2% of the height,
// where the plain retarget slides more), nothing goes below the floor by more than 1%, and
// off the ground the IK pose is the FK one.

#include <gtest/gtest.h>

#include <filesystem>

#include "posemls/animation/foot_plant.h"
#include "posemls/animation/pose_evaluation.h"
#include "posemls/base/errors.h"
#include "posemls/import/motion_capture.h"
#include "posemls/import/motion_retarget.h"
#include "posemls/mesh/geometry.h"
#include "posemls/mesh/mesh_io.h"
#include "posemls/rig/rig_fit.h"
#include "posemls/rig/rig_io.h"
#include "test_handles.h"
#include "test_paths.h"

namespace posemls {
namespace {

std::vector<Eigen::Vector3f> ankles(const Clip& clip, const Rig& rig, const std::string& foot) {
  const int index = rig.find(foot);
  std::vector<Eigen::Vector3f> out;
  for (double f = clip.startFrame; f <= clip.endFrame; f += 1.0)
    out.push_back(globalTransforms(rig, evaluatePose(clip, rig, f))[std::size_t(index)] * rig.handles[std::size_t(index)].pivot());
  return out;
}

/// The most an ankle of `clip` moves across the ground during one contact of the plain
/// retarget `fk`: the frames where its ankle is within 3% of the height above its lowest
/// and slower than a quarter height a second (a rule of its own, not the planter's).
float worstSlide(const Clip& clip, const Rig& rig, const Clip& fk, const Rig& fkRig, const std::string& foot, float height) {
  const std::vector<Eigen::Vector3f> reference = ankles(fk, fkRig, foot), ankle = ankles(clip, rig, foot);
  float lowest = 1e30f;
  for (const Eigen::Vector3f& a : reference) lowest = std::min(lowest, a.y());
  float worst = 0.0f;
  Eigen::Vector3f start = Eigen::Vector3f::Zero();
  bool down = false;
  for (std::size_t f = 1; f < ankle.size(); ++f) {
    Eigen::Vector3f step = reference[f] - reference[f - 1];
    step.y() = 0.0f;
    if (reference[f].y() > lowest + 0.03f * height || step.norm() * float(fk.fps) > 0.25f * height) {
      down = false;
      continue;
    }
    if (!down) start = ankle[f], down = true;
    Eigen::Vector3f moved = ankle[f] - start;
    moved.y() = 0.0f;
    worst = std::max(worst, moved.norm());
  }
  return worst;
}

TEST(FootPlant, TheCmuWalksPlantedFeetHoldStill) {
  const auto walk = test::sharedMesh("../anim/cmu_12_01_walk.bvh"), man = test::sharedMesh("human_man.obj");
  if (!std::filesystem::exists(walk) || !std::filesystem::exists(man)) GTEST_SKIP() << "needs the shared human and CMU walk";
  const Mesh mesh = loadMesh(man);
  const Rig fkRig = fitRig(loadRig(test::sourceDir() / "rigs" / "biped.json"), mesh).rig;
  ASSERT_TRUE(fkRig.ikChains.empty());
  Rig rig = fkRig;
  const MotionCapture motion = loadMotion(walk);
  const Clip sliding = retargetMotion(rig, motion, mapMotion(rig, motion), "walk");
  Clip planted = sliding;
  const FootPlanting report = plantFeet(planted, rig);
  ASSERT_EQ(report.chainsAdded.size(), 2u) << "the biped's two feet get chains";
  ASSERT_EQ(report.feet.size(), 2u);
  for (const PlantedFoot& f : report.feet) EXPECT_GE(f.contacts, 3u) << f.chain << ": a 4 s walk puts each foot down 3 times";

  const BoundingBox box = boundingBox(mesh.positions);
  const float height = box.max.y() - box.min.y();
  for (const char* foot : {"foot.L", "foot.R"}) {
    const float before = worstSlide(sliding, fkRig, sliding, fkRig, foot, height), after = worstSlide(planted, rig, sliding, fkRig, foot, height);
    std::cout << foot << " slide while down: " << 100.0f * before / height << "% of the height retargeted, " << 100.0f * after / height
              << "% planted\n";
    EXPECT_LT(after, 0.02f * height) << foot;
    EXPECT_LT(after, before) << foot << ": planting holds the foot stiller than the plain retarget";
  }
  // Off the ground IK gives the FK pose: the hands and the head go where they went.
  for (double f : {40.0, 200.0, 400.0}) {
    const auto fk = poseRig(fkRig, evaluatePose(sliding, fkRig, f)), ik = poseRig(rig, evaluatePose(planted, rig, f));
    EXPECT_LT((fk[std::size_t(rig.find("head"))].head - ik[std::size_t(rig.find("head"))].head).norm(), 1e-4f * height);
  }
  // Nothing below the floor by more than 1% of the height, at every tenth frame.
  const Deformer deformer(mesh, rig.deformationHandles());
  std::vector<Eigen::Vector3f> posed(mesh.vertexCount());
  float lowest = 1e30f, lowestFk = 1e30f;
  for (double f = planted.startFrame; f <= planted.endFrame; f += 10.0) {
    evaluateFrame(deformer, rig, planted, f, posed);
    for (const Eigen::Vector3f& p : posed) lowest = std::min(lowest, p.y());
    evaluateFrame(deformer, fkRig, sliding, f, posed);
    for (const Eigen::Vector3f& p : posed) lowestFk = std::min(lowestFk, p.y());
  }
  std::cout << "lowest vertex below the floor: " << 100.0f * (box.min.y() - lowestFk) / height << "% of the height retargeted, "
            << 100.0f * (box.min.y() - lowest) / height << "% planted\n";
  EXPECT_GT(lowest, box.min.y() - 0.01f * height) << "the feet stay on the floor";
}

TEST(FootPlant, ARigWithoutLegsIsRefused) {
  Rig rig;
  rig.name = "stick";
  rig.handles.push_back(test::bone("only", {0, 0, 0}, {0, 1, 0}, -1));
  Clip clip;
  clip.name = "c";
  clip.endFrame = 10.0;
  EXPECT_THROW(plantFeet(clip, rig), ProjectError);
  clip.endFrame = std::numeric_limits<double>::infinity();
  EXPECT_THROW(plantFeet(clip, rig), ProjectError);
}

}  // namespace
}  // namespace posemls
