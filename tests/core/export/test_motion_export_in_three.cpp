// A retargeted motion out to a real viewer (issue 35): the shared CMU walk on the biped
// template fitted to the shared human, feet planted with IK, exported as a skin with
// correctives. The Khronos validator passes it; three.js plays it as a SkinnedMesh of the
// rig's bones for the walk's 4.4 s, and every vertex is within the export's bound of the
// MLS evaluation at the times it baked. (Blender's import of the same walk:
// scripts/check-blender.sh.)

#include <gtest/gtest.h>

#include <filesystem>

#include "gltf_validator.h"
#include "posemls/animation/foot_plant.h"
#include "posemls/animation/pose_evaluation.h"
#include "posemls/export/gltf_export.h"
#include "posemls/import/motion_capture.h"
#include "posemls/import/motion_retarget.h"
#include "posemls/mesh/geometry.h"
#include "posemls/mesh/mesh_io.h"
#include "posemls/rig/rig_fit.h"
#include "posemls/rig/rig_io.h"
#include "test_paths.h"
#include "three_playback.h"

namespace posemls {
namespace {

TEST(MotionExportInThree, ThePlantedCmuWalkPlaysInThreeWithinTheBound) {
  const auto walk = test::sharedMesh("../anim/cmu_12_01_walk.bvh"), man = test::sharedMesh("human_man.obj");
  if (!std::filesystem::exists(walk) || !std::filesystem::exists(man)) GTEST_SKIP() << "needs the shared human and CMU walk";
  const Mesh mesh = loadMesh(man);
  Rig rig = fitRig(loadRig(test::sourceDir() / "rigs" / "biped.json"), mesh).rig;
  const MotionCapture motion = loadMotion(walk);
  Clip clip = retargetMotion(rig, motion, mapMotion(rig, motion), "walk");
  plantFeet(clip, rig);
  const Deformer deformer(mesh, rig.deformationHandles());
  GltfExportOptions options;
  options.skin = {true, 4, Correctives::Compressed};
  options.frameStep = 4;  // 30 fps of the capture's 120
  const auto file = test::scratchDir("three_motion") / "walk.glb";
  const ExportReport report = exportGltf(mesh, deformer, rig, clip, file, options);
  ASSERT_LE(report.maxError, report.errorBound);
  EXPECT_VALID_GLTF(file);

  std::vector<double> times;
  for (double frame = 0.0; frame <= clip.endFrame; frame += 60.0) times.push_back(frame / clip.fps);
  const test::ThreePlayback three = test::playInThree(file, times);
  ASSERT_EQ(three.exitCode, 0) << three.output;
  EXPECT_EQ(three.summary["type"], "SkinnedMesh");
  EXPECT_EQ(three.summary["bones"], rig.handles.size());
  EXPECT_NEAR(double(three.summary["duration"]), clip.endFrame / clip.fps, 1e-3);
  const float diagonal = boundingBox(mesh.positions).diagonal();
  std::vector<Eigen::Vector3f> expected(mesh.vertexCount());
  for (std::size_t i = 0; i < times.size(); ++i) {
    evaluateFrame(deformer, rig, clip, times[i] * clip.fps, expected);
    double worst = 0.0;
    for (std::size_t v = 0; v < expected.size(); ++v) worst = std::max(worst, double((three.positions[i][v] - expected[v]).norm()));
    EXPECT_LE(worst, report.errorBound + 1e-5 * diagonal) << "t " << times[i];
  }
}

}  // namespace
}  // namespace posemls
