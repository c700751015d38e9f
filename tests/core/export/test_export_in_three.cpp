// The exported files in a real client: three.js (tools/three-sample.mjs) loads them,
// plays their animation and draws every vertex where PoseMLS put it. The skinned file
// is a SkinnedMesh whose bones are the rig's handles; at the baked frames' times it is
// within the export's bound of the MLS evaluation, and at any time it agrees with the
// file as this project's own playback reads it (tests/support/gltf_skin_playback.h).

#include <gtest/gtest.h>

#include "figure_wave_project.h"
#include "gltf_skin_playback.h"
#include "posemls/animation/pose_evaluation.h"
#include "posemls/export/gltf_export.h"
#include "posemls/project/project.h"
#include "test_paths.h"
#include "three_playback.h"

namespace posemls {
namespace {

/// A node name as three.js keeps it (PropertyBinding.sanitizeNodeName): white space
/// becomes '_', and [ ] . : / are dropped, since its animation paths reserve them.
std::string threeNodeName(const std::string& name) {
  std::string out;
  for (char c : name) {
    if (c == ' ' || c == '\t' || c == '\n') out += '_';
    else if (std::string_view("[].:/").find(c) == std::string_view::npos)
      out += c;
  }
  return out;
}

double largestDistance(const std::vector<Eigen::Vector3f>& a, const std::vector<Eigen::Vector3f>& b) {
  double largest = 0.0;
  for (std::size_t v = 0; v < a.size() && v < b.size(); ++v) largest = std::max(largest, double((a[v] - b[v]).norm()));
  return largest;
}

/// The clip's baked frames at `step`, and a time between each pair of them.
struct SampleTimes {
  std::vector<double> onFrames, between;
};
SampleTimes sampleTimes(const Clip& clip, int step) {
  SampleTimes times;
  const auto frames = bakeFrames(clip, step);
  for (std::size_t i = 0; i < frames.size(); i += 6) {
    times.onFrames.push_back((frames[i] - clip.startFrame) / clip.fps);
    if (i + 1 < frames.size()) times.between.push_back((0.37 * frames[i] + 0.63 * frames[i + 1] - clip.startFrame) / clip.fps);
  }
  return times;
}

TEST(ExportInThree, TheSkinnedFigureWaveIsASkinnedMeshWithinTheBound) {
  const test::FigureWaveProject& w = test::figureWaveProject();
  const Clip& clip = w.project.clip();
  GltfExportOptions options;
  options.skin = {true, 4, Correctives::Compressed};
  const auto file = test::scratchDir("three_skin") / "figure_wave.glb";
  const ExportReport report = exportGltf(w.mesh, *w.deformer, w.project.rig, clip, file, options);
  ASSERT_GT(report.targets, 0u);
  ASSERT_LE(report.maxError, report.errorBound);

  const SampleTimes times = sampleTimes(clip, 1);
  std::vector<double> all = times.onFrames;
  all.insert(all.end(), times.between.begin(), times.between.end());
  const test::ThreePlayback three = test::playInThree(file, all);
  ASSERT_EQ(three.exitCode, 0) << three.output;
  EXPECT_EQ(three.summary["type"], "SkinnedMesh");
  EXPECT_EQ(three.summary["vertices"], w.mesh.vertexCount());
  EXPECT_EQ(three.summary["morphTargets"], report.targets);
  ASSERT_EQ(three.summary["bones"], w.project.rig.handles.size());
  for (std::size_t j = 0; j < w.project.rig.handles.size(); ++j)
    EXPECT_EQ(three.summary["boneNames"][j], threeNodeName(w.project.rig.handles[j].name));
  EXPECT_NEAR(double(three.summary["duration"]), (clip.endFrame - clip.startFrame) / clip.fps, 1e-4);

  // At the baked frames: what PoseMLS evaluates, within the bound (float rounding apart).
  std::vector<Eigen::Vector3f> expected(w.mesh.vertexCount());
  for (std::size_t i = 0; i < times.onFrames.size(); ++i) {
    evaluateFrame(*w.deformer, w.project.rig, clip, clip.startFrame + times.onFrames[i] * clip.fps, expected);
    EXPECT_LE(largestDistance(three.positions[i], expected), report.errorBound + 1e-5 * w.diagonal) << "t " << times.onFrames[i];
  }
  // At any time: the file as this project's playback reads it (joints interpolated, the
  // same targets), so the two clients read the same file the same way.
  const auto model = test::loadGltfModel(file);
  const auto playback = test::loadSkinnedPlayback(model);
  for (std::size_t i = 0; i < all.size(); ++i)
    EXPECT_LE(largestDistance(three.positions[i], playback.positionsAt(all[i])), 1e-5 * w.diagonal) << "t " << all[i];

  // Between baked frames a viewer interpolates, which costs what sampling the motion
  // costs (a per-frame bake, exact at the frames, is off there too: up to 1.5x the bound
  // on figure_wave); the skin adds at most its bound to that.
  GltfExportOptions perFrame;
  perFrame.targets = TargetEncoding::PerFrame;
  const auto reference = test::scratchDir("three_skin") / "figure_wave_per_frame.glb";
  exportGltf(w.mesh, *w.deformer, w.project.rig, clip, reference, perFrame);
  const test::ThreePlayback sampled = test::playInThree(reference, times.between);
  ASSERT_EQ(sampled.exitCode, 0) << sampled.output;
  for (std::size_t i = 0; i < times.between.size(); ++i) {
    evaluateFrame(*w.deformer, w.project.rig, clip, clip.startFrame + times.between[i] * clip.fps, expected);
    const double sampling = largestDistance(sampled.positions[i], expected);
    const double skinned = largestDistance(three.positions[times.onFrames.size() + i], expected);
    EXPECT_LE(skinned, sampling + report.errorBound) << "t " << times.between[i] << ", sampling error " << sampling;
  }
}

TEST(ExportInThree, TheCompressedMorphFigureWaveIsWithinTheBound) {
  const test::FigureWaveProject& w = test::figureWaveProject();
  const Clip& clip = w.project.clip();
  const auto file = test::scratchDir("three_morph") / "figure_wave.glb";
  const ExportReport report = exportGltf(w.mesh, *w.deformer, w.project.rig, clip, file, {});
  const SampleTimes times = sampleTimes(clip, 1);
  const test::ThreePlayback three = test::playInThree(file, times.onFrames);
  ASSERT_EQ(three.exitCode, 0) << three.output;
  EXPECT_EQ(three.summary["type"], "Mesh");
  EXPECT_EQ(three.summary["morphTargets"], report.targets);
  std::vector<Eigen::Vector3f> expected(w.mesh.vertexCount());
  for (std::size_t i = 0; i < times.onFrames.size(); ++i) {
    evaluateFrame(*w.deformer, w.project.rig, clip, clip.startFrame + times.onFrames[i] * clip.fps, expected);
    EXPECT_LE(largestDistance(three.positions[i], expected), report.errorBound + 1e-5 * w.diagonal) << "t " << times.onFrames[i];
  }
}

}  // namespace
}  // namespace posemls
