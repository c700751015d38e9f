// Skinned glTF export: the rig's handles as a joint hierarchy, fitted LBS weights and
// corrective targets. Each file passes the Khronos validator and, read back with
// tinygltf and skinned as a viewer does, reproduces what the export reports; with
// correctives every baked frame is within the bound. Bad input gives clear errors.

#include <gtest/gtest.h>

#include <numbers>

#include "figure_scene.h"
#include "gltf_skin_playback.h"
#include "gltf_validator.h"
#include "hard_meshes.h"
#include "posemls/animation/pose_evaluation.h"
#include "posemls/base/errors.h"
#include "posemls/export/gltf_export.h"
#include "posemls/project/project.h"
#include "posemls/rig/rig_limits.h"
#include "test_clips.h"
#include "test_handles.h"
#include "test_meshes.h"
#include "test_paths.h"

namespace posemls {
namespace {

const test::FigureScene& figureScene() { return test::smallFigureScene(); }

std::vector<Eigen::Vector3f> evaluated(const Deformer& deformer, const Rig& rig, const Clip& clip, double frame) {
  std::vector<Eigen::Vector3f> out(deformer.vertexCount());
  evaluateFrame(deformer, rig, clip, frame, out);
  return out;
}

/// The largest distance, over the baked frames of `clip`, between the file skinned at the
/// frame's time and PoseMLS's own evaluation.
double playbackError(const std::filesystem::path& file, const Deformer& deformer, const Rig& rig, const Clip& clip, int step,
                     int animation = 0) {
  const auto model = test::loadGltfModel(file);
  const auto playback = test::loadSkinnedPlayback(model, animation);
  std::vector<Eigen::Vector3f> expected(deformer.vertexCount());
  double worst = 0.0;
  for (double frame : bakeFrames(clip, step)) {
    evaluateFrame(deformer, rig, clip, frame, expected);
    worst = std::max(worst, test::maxDistance(playback.positionsAt((frame - clip.startFrame) / clip.fps), expected));
  }
  return worst;
}

TEST(SkinnedExport, JointsWeightsAndAnimationPlayBackAsReported) {
  const auto& s = figureScene();
  const Clip clip = test::swingClip(s.rig, 21, 5, 25.0f);
  GltfExportOptions options;
  options.skin.enabled = true;
  const auto file = test::scratchDir("skin_plain") / "figure.glb";
  const ExportReport report = exportGltf(s.mesh, *s.deformer, s.rig, clip, file, options);
  EXPECT_EQ(report.joints, s.rig.handles.size());
  EXPECT_EQ(report.influences, 4);
  EXPECT_EQ(report.targets, 0u);
  EXPECT_GT(report.maxError, 0.0);
  EXPECT_LE(report.rmsError, report.maxError);
  EXPECT_EQ(report.bytes, std::filesystem::file_size(file));
  EXPECT_VALID_GLTF(file);

  const auto model = test::loadGltfModel(file);
  ASSERT_EQ(model.skins.size(), 1u);
  ASSERT_EQ(model.skins[0].joints.size(), s.rig.handles.size());
  for (std::size_t j = 0; j < s.rig.handles.size(); ++j) {  // names kept, hierarchy kept
    const auto& node = model.nodes.at(std::size_t(model.skins[0].joints[j]));
    EXPECT_EQ(node.name, s.rig.handles[j].name);
    const int parent = s.rig.handles[j].parent;
    if (parent >= 0) {
      const auto& children = model.nodes.at(std::size_t(model.skins[0].joints[std::size_t(parent)])).children;
      EXPECT_NE(std::find(children.begin(), children.end(), model.skins[0].joints[j]), children.end()) << node.name;
    }
  }
  const auto& attributes = model.meshes[0].primitives[0].attributes;
  EXPECT_TRUE(attributes.count("JOINTS_0") && attributes.count("WEIGHTS_0"));
  EXPECT_FALSE(attributes.count("JOINTS_1"));
  // The file, skinned as a viewer does, is what the export measured (float rounding apart).
  EXPECT_NEAR(playbackError(file, *s.deformer, s.rig, clip, 1), report.maxError, 1e-4 * s.diagonal);
  // At the rest pose (before any key moves it) the skin is the identity.
  const auto playback = test::loadSkinnedPlayback(model);
  EXPECT_LE(test::maxDistance(playback.positionsAt(-1.0), evaluated(*s.deformer, s.rig, clip, clip.startFrame)),
            report.maxError + 1e-5);
}

TEST(SkinnedExport, CorrectivesBringEveryFrameWithinTheBound) {
  const auto& s = figureScene();
  const Clip clip = test::swingClip(s.rig, 21, 6, 30.0f);
  for (double bound : {1e-3, 3e-4}) {
    GltfExportOptions options;
    options.skin.enabled = true;
    options.skin.correctives = Correctives::Compressed;
    options.maxError = bound;
    const auto file = test::scratchDir("skin_correctives") / ("figure_" + std::to_string(int(bound * 1e4)) + ".glb");
    const ExportReport report = exportGltf(s.mesh, *s.deformer, s.rig, clip, file, options);
    EXPECT_GT(report.targets, 0u);
    EXPECT_LE(report.maxError, bound * s.diagonal);
    EXPECT_TRUE(report.warnings.empty()) << report.warnings.front();
    EXPECT_VALID_GLTF(file);
    EXPECT_LE(playbackError(file, *s.deformer, s.rig, clip, 1), bound * s.diagonal * 1.01) << bound;
  }
}

TEST(SkinnedExport, EightInfluencesWriteASecondSetAndFitNoWorse) {
  const auto& s = figureScene();
  const Clip clip = test::swingClip(s.rig, 21, 7, 30.0f);
  GltfExportOptions options;
  options.skin.enabled = true;
  const auto dir = test::scratchDir("skin_eight");
  const ExportReport four = exportGltf(s.mesh, *s.deformer, s.rig, clip, dir / "four.glb", options);
  options.skin.influences = 8;
  const ExportReport eight = exportGltf(s.mesh, *s.deformer, s.rig, clip, dir / "eight.glb", options);
  EXPECT_LE(eight.rmsError, four.rmsError * 1.001);
  EXPECT_VALID_GLTF(dir / "eight.glb");
  const auto model = test::loadGltfModel(dir / "eight.glb");
  EXPECT_TRUE(model.meshes[0].primitives[0].attributes.count("WEIGHTS_1"));
  EXPECT_NEAR(playbackError(dir / "eight.glb", *s.deformer, s.rig, clip, 1), eight.maxError, 1e-4 * s.diagonal);
}

TEST(SkinnedExport, EveryClipIsAnAnimationOfTheSameSkin) {
  const auto& s = figureScene();
  const Clip a = test::swingClip(s.rig, 11, 8, 25.0f);
  Clip b = test::swingClip(s.rig, 16, 9, 25.0f);
  b.name = "second";
  GltfExportOptions options;
  options.skin.enabled = true;
  options.skin.correctives = Correctives::Compressed;
  const auto file = test::scratchDir("skin_clips") / "figure.glb";
  const ExportReport report = exportGltf(s.mesh, *s.deformer, s.rig, std::vector<const Clip*>{&a, &b}, file, options);
  EXPECT_EQ(report.animations, 2u);
  EXPECT_VALID_GLTF(file);
  EXPECT_LE(playbackError(file, *s.deformer, s.rig, a, 1, 0), 1e-3 * s.diagonal * 1.01);
  EXPECT_LE(playbackError(file, *s.deformer, s.rig, b, 1, 1), 1e-3 * s.diagonal * 1.01);
}

TEST(SkinnedExport, AnUnmeetableBoundWritesWhatItReachedWithAWarning) {
  const auto& s = figureScene();
  const Clip clip = test::swingClip(s.rig, 21, 10, 30.0f);
  GltfExportOptions options;
  options.skin.enabled = true;
  options.skin.correctives = Correctives::Compressed;
  options.maxError = 1e-6;
  options.maxTargets = 2;
  const auto file = test::scratchDir("skin_unmeetable") / "figure.glb";
  const ExportReport report = exportGltf(s.mesh, *s.deformer, s.rig, clip, file, options);
  EXPECT_EQ(report.targets, 2u);
  EXPECT_GT(report.maxError, report.errorBound);
  ASSERT_EQ(report.warnings.size(), 1u);
  EXPECT_NE(report.warnings[0].find("the limit of 2 corrective targets (--max-targets) reaches an error of"), std::string::npos) << report.warnings[0];
  EXPECT_VALID_GLTF(file);
}

TEST(SkinnedExport, AFigureInMillimetresAndZUpMeetsTheSameRelativeBound) {
  // Not our units or axes: the figure x 1000 (millimetres), turned Z up, its rig with it.
  // Its correctives move more than one unit, beyond a normalized short: float deltas.
  const auto& s = figureScene();
  const Eigen::Matrix3f turn = Eigen::AngleAxisf(float(std::numbers::pi / 2), Eigen::Vector3f::UnitX()).toRotationMatrix();
  const auto toMillimetresZUp = [&](const Eigen::Vector3f& p) -> Eigen::Vector3f { return 1000.0f * (turn * p); };
  const Mesh mesh = test::transformed(s.mesh, toMillimetresZUp);
  Rig rig = s.rig;
  for (RigHandle& h : rig.handles) {
    h.head = toMillimetresZUp(h.head);
    h.tail = toMillimetresZUp(h.tail);
    h.radius *= 1000.0f;
  }
  const Deformer deformer(mesh, rig.deformationHandles());
  const Clip clip = test::swingClip(rig, 21, 5, 25.0f);
  GltfExportOptions options;
  options.skin = {true, 4, Correctives::Compressed};
  const auto file = test::scratchDir("skin_millimetres") / "figure_mm.glb";
  const ExportReport report = exportGltf(mesh, deformer, rig, clip, file, options);
  EXPECT_NEAR(report.diagonal, 1000.0 * s.diagonal, 1e-3 * report.diagonal);
  EXPECT_GT(report.targets, 0u);
  EXPECT_LE(report.maxError, report.errorBound);
  EXPECT_VALID_GLTF(file);
  EXPECT_NEAR(playbackError(file, deformer, rig, clip, 1), report.maxError, 1e-4 * report.diagonal);
  const auto model = test::loadGltfModel(file);
  bool floatDeltas = false;
  for (const auto& target : model.meshes[0].primitives[0].targets)
    floatDeltas |= model.accessors.at(std::size_t(target.at("POSITION"))).componentType == TINYGLTF_COMPONENT_TYPE_FLOAT;
  EXPECT_TRUE(floatDeltas) << "correctives of millimetres fit no normalized short";
}

TEST(SkinnedExport, BadInputIsAClearError) {
  const auto& s = figureScene();
  const auto dir = test::scratchDir("skin_bad_input");
  GltfExportOptions options;
  options.skin.enabled = true;
  Clip still;  // no keys: nothing to fit to
  still.name = "still";
  EXPECT_NE(
      test::errorOf([&] { exportGltf(s.mesh, *s.deformer, s.rig, still, dir / "x.glb", options); }).find("no clip has keys"),
      std::string::npos);

  const Mesh bar = test::barMesh(4.0f, 0.3f, 8);
  Rig one;
  one.handles.push_back(test::bone("only", {0, 0, 0}, {4, 0, 0}, -1, 0.5f));
  const Deformer single(bar, one.deformationHandles());
  const std::string message =
      test::errorOf([&] { exportGltf(bar, single, one, test::swingClip(one, 5, 1), dir / "x.glb", options); });
  EXPECT_NE(message.find("at least 2 handles, this one has 1"), std::string::npos) << message;
  EXPECT_NE(message.find((dir / "x.glb").string()), std::string::npos) << message;

  options.skin.influences = 5;
  EXPECT_NE(test::errorOf([&] {
              exportGltf(s.mesh, *s.deformer, s.rig, test::swingClip(s.rig, 5, 1), dir / "x.glb", options);
            }).find("4 or 8 influences"),
            std::string::npos);
  EXPECT_FALSE(std::filesystem::exists(dir / "x.glb"));
}

TEST(SkinnedExport, MoreHandlesThanAVertexCanReferenceNeverReachTheExport) {
  // JOINTS_n are unsigned shorts; a rig of more handles is refused where every rig is
  // checked, with the limit named, so no export meets one.
  Mesh tri;
  tri.positions = {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}};
  tri.triangles = {{0, 1, 2}};
  Rig crowd;
  for (std::size_t i = 0; i <= kMaxSkinJoints; ++i)
    crowd.handles.push_back(test::point("p" + std::to_string(i), {float(i % 97), float(i / 97), 1.0f}, -1));
  const std::string message = test::errorOf([&] { const Deformer deformer(tri, crowd.deformationHandles()); });
  EXPECT_NE(message.find("65537 handles, more than the limit of " + std::to_string(kMaxRigHandles)), std::string::npos)
      << message;
}

}  // namespace
}  // namespace posemls
