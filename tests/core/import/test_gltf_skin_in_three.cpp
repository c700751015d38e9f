// A rigged glTF posed by MLS against the file's own skinning as a viewer plays it (issue
// 35): the shared CesiumMan's walk through `--rig skin` (its skeleton the rig, its walk
// the clip, the mesh deformed by MLS, not by the file's weights) beside three.js playing
// the file with its weights, at ten times of the walk: the mean distance under 2% of the
// diagonal at each.

#include <gtest/gtest.h>

#include <filesystem>

#include "posemls/animation/pose_evaluation.h"
#include "posemls/import/gltf_skin.h"
#include "posemls/mesh/geometry.h"
#include "posemls/mesh/mesh_io.h"
#include "test_paths.h"
#include "three_playback.h"

namespace posemls {
namespace {

TEST(GltfSkinInThree, CesiumMansWalkByMlsFollowsTheFilesOwnSkinning) {
  const auto file = test::sharedMesh("../anim/CesiumMan.gltf");
  if (!std::filesystem::exists(file)) GTEST_SKIP() << "needs " << file;
  const SkinImport skin = importGltfSkin(file);
  ASSERT_EQ(skin.clips.size(), 1u);
  const Clip& walk = skin.clips[0];
  const Mesh mesh = loadMesh(file);
  const Deformer deformer(mesh, skin.rig.deformationHandles());
  std::vector<double> times;
  for (int k = 0; k < 10; ++k) times.push_back(walk.endFrame / walk.fps * (0.05 + 0.1 * k));
  const test::ThreePlayback three = test::playInThree(file, times);
  ASSERT_EQ(three.exitCode, 0) << three.output;
  EXPECT_EQ(three.summary["type"], "SkinnedMesh");
  ASSERT_EQ(three.summary["vertices"], mesh.vertexCount()) << "the file's own vertices, in its order";
  const float diagonal = boundingBox(mesh.positions).diagonal();
  std::vector<Eigen::Vector3f> ours(mesh.vertexCount());
  for (std::size_t i = 0; i < times.size(); ++i) {
    evaluateFrame(deformer, skin.rig, walk, times[i] * walk.fps, ours);
    double sum = 0.0;
    for (std::size_t v = 0; v < ours.size(); ++v) sum += (three.positions[i][v] - ours[v]).norm();
    const double mean = sum / double(ours.size()) / diagonal;
    std::cout << "t " << times[i] << " s: mean " << 100.0 * mean << "% of the diagonal\n";
    EXPECT_LT(mean, 0.02) << "t " << times[i];
  }
}

}  // namespace
}  // namespace posemls
