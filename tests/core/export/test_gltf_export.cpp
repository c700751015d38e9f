// glTF export: every file passes the Khronos validator and plays back (as a viewer
// samples it) what PoseMLS evaluates: exactly at baked frames for per-frame targets,
// within the error bound at every frame for compressed ones. Edge cases give a clear
// result or error, and a failed export never leaves a half-written file.

#include <gtest/gtest.h>

#include <fstream>

#include "figure_scene.h"
#include "gltf_playback.h"
#include "gltf_validator.h"
#include "posemls/animation/pose_evaluation.h"
#include "posemls/base/atomic_file.h"
#include "posemls/base/errors.h"
#include "posemls/export/gltf_export.h"
#include "posemls/figure/figure.h"
#include "posemls/project/project.h"
#include "posemls/rig/rig_io.h"
#include "test_clips.h"
#include "test_handles.h"
#include "test_meshes.h"
#include "test_paths.h"

namespace posemls {
namespace {

using Scene = test::FigureScene;
const Scene& figureScene() { return test::smallFigureScene(); }

/// What PoseMLS shows at `frame`.
std::vector<Eigen::Vector3f> evaluated(const Deformer& deformer, const Rig& rig, const Clip& clip, double frame) {
  std::vector<Eigen::Vector3f> out(deformer.vertexCount());
  evaluateFrame(deformer, rig, clip, frame, out);
  return out;
}

TEST(GltfExport, PerFrameTargetsPlayBackExactlyAtBakedFrames) {
  const Scene& s = figureScene();
  const Clip clip = test::swingClip(s.rig, 31, 3);
  GltfExportOptions options;
  options.targets = TargetEncoding::PerFrame;
  const auto file = test::scratchDir("gltf_per_frame") / "figure.glb";
  const ExportReport report = exportGltf(s.mesh, *s.deformer, s.rig, clip, file, options);
  EXPECT_EQ(report.frames, 31u);
  EXPECT_EQ(report.targets, 31u);
  EXPECT_LE(report.maxError, 2e-6 * s.diagonal);
  EXPECT_EQ(report.bytes, std::filesystem::file_size(file));
  EXPECT_VALID_GLTF(file);

  const auto model = test::loadGltfModel(file);
  const auto playback = test::loadMorphPlayback(model);
  ASSERT_EQ(playback.targets.size(), 31u);
  ASSERT_EQ(playback.times.size(), 31u);
  for (int frame = 0; frame <= 30; ++frame) {
    EXPECT_FLOAT_EQ(playback.times[std::size_t(frame)], float(frame / 30.0));
    EXPECT_LE(test::maxDistance(playback.positionsAt(frame / 30.0), evaluated(*s.deformer, s.rig, clip, frame)),
              2e-6 * s.diagonal)
        << "frame " << frame;
  }
  // The file is a proper scene: a named node with the mesh, extras naming each target.
  ASSERT_EQ(model.nodes.size(), 1u);
  EXPECT_EQ(model.nodes[0].name, "character");
  EXPECT_EQ(model.meshes[0].extras.Get("targetNames").ArrayLen(), 31u);
  EXPECT_EQ(model.animations.at(0).name, "swing");
  EXPECT_EQ(model.animations[0].samplers.at(0).interpolation, "LINEAR");
  EXPECT_TRUE(model.meshes[0].primitives[0].targets[0].count("NORMAL"));
}

TEST(GltfExport, CompressedTargetsStayWithinTheBoundAtEveryFrame) {
  const Scene& s = figureScene();
  const Clip clip = test::swingClip(s.rig, 61, 4);
  for (double bound : {1e-3, 1e-4}) {
    GltfExportOptions options;
    options.maxError = bound;
    const auto file = test::scratchDir("gltf_compressed_" + std::to_string(int(-std::log10(bound)))) / "figure.glb";
    const ExportReport report = exportGltf(s.mesh, *s.deformer, s.rig, clip, file, options);
    EXPECT_NEAR(report.errorBound, bound * s.diagonal, 1e-9);
    EXPECT_LE(report.maxError, report.errorBound);
    EXPECT_GT(report.targets, 0u);
    EXPECT_LT(report.targets, 61u) << "a compressed basis must be smaller than one target per frame";
    EXPECT_VALID_GLTF(file);
    const auto playback = test::loadMorphPlayback(test::loadGltfModel(file));
    double worst = 0.0;
    for (int frame = 0; frame <= 60; ++frame)
      worst = std::max(worst, test::maxDistance(playback.positionsAt(frame / 30.0), evaluated(*s.deformer, s.rig, clip, frame)));
    EXPECT_LE(worst, report.errorBound * 1.001 + 1e-6 * s.diagonal) << "bound " << bound;
    EXPECT_NEAR(worst, report.maxError, 1e-5 * s.diagonal) << "the reported error is the error of the file";
  }
}

TEST(GltfExport, TighterBoundsNeedMoreTargets) {
  const Scene& s = figureScene();
  const Clip clip = test::swingClip(s.rig, 41, 5);
  const auto dir = test::scratchDir("gltf_bound_order");
  std::size_t previous = 0;
  for (double bound : {1e-2, 1e-3, 1e-4}) {
    GltfExportOptions options;
    options.maxError = bound;
    const auto report = exportGltf(s.mesh, *s.deformer, s.rig, clip, dir / "figure.glb", options);
    EXPECT_GE(report.targets, previous) << "bound " << bound;
    previous = report.targets;
  }
  EXPECT_GT(previous, 1u);
}

TEST(GltfExport, EveryClipIsAnAnimationOverOneSetOfTargets) {
  const Scene& s = figureScene();
  Clip wave = test::swingClip(s.rig, 21, 14);
  wave.name = "wave";
  Clip walk = test::swingClip(s.rig, 31, 15);
  walk.name = "walk";
  walk.startFrame = 100;  // times restart at 0 for each clip
  walk.endFrame = 130;
  for (auto& [name, track] : walk.tracks)
    for (auto& key : track.rotation) key.frame += 100;
  Clip idle;
  idle.name = "idle";  // no keys: left out
  const auto dir = test::scratchDir("gltf_clips");
  for (TargetEncoding encoding : {TargetEncoding::Compressed, TargetEncoding::PerFrame}) {
    GltfExportOptions options;
    options.targets = encoding;
    const auto file = dir / (std::string(targetEncodingName(encoding)) + ".glb");
    const auto report = exportGltf(s.mesh, *s.deformer, s.rig, {&wave, &walk, &idle}, file, options);
    EXPECT_EQ(report.animations, 2u);
    EXPECT_EQ(report.frames, 21u + 31u);
    if (encoding == TargetEncoding::PerFrame) {
      EXPECT_EQ(report.targets, 52u);
    }
    ASSERT_EQ(report.warnings.size(), 1u);
    EXPECT_NE(report.warnings[0].find("'idle' has no keys: left out"), std::string::npos) << report.warnings[0];
    EXPECT_VALID_GLTF(file);
    const auto model = test::loadGltfModel(file);
    ASSERT_EQ(model.animations.size(), 2u);
    EXPECT_EQ(model.animations[0].name, "wave");
    EXPECT_EQ(model.animations[1].name, "walk");
    // Play the second animation as a viewer would: its own sampler, times from 0.
    auto playback = test::loadMorphPlayback(model);
    const auto& sampler = model.animations[1].samplers.at(0);
    playback.times = test::readFloats(model, sampler.input);
    playback.weights = test::readFloats(model, sampler.output);
    EXPECT_FLOAT_EQ(playback.times.front(), 0.0f);
    std::vector<Eigen::Vector3f> expected(s.mesh.vertexCount());
    evaluateFrame(*s.deformer, s.rig, walk, 112.0, expected);
    EXPECT_LE(test::maxDistance(playback.positionsAt(12.0 / 30.0), expected), report.errorBound * 1.001 + 1e-6 * s.diagonal);
  }
}

TEST(GltfExport, GltfWithBinaryBesideItMatchesTheGlb) {
  const Scene& s = figureScene();
  const Clip clip = test::swingClip(s.rig, 21, 6);
  const auto dir = test::scratchDir("gltf_text form");  // a space: the uri must be encoded
  const auto text = exportGltf(s.mesh, *s.deformer, s.rig, clip, dir / "my figure.gltf");
  ASSERT_EQ(text.files.size(), 2u);
  EXPECT_EQ(text.files[1], dir / "my figure.bin");
  EXPECT_TRUE(std::filesystem::exists(dir / "my figure.bin"));
  EXPECT_VALID_GLTF(dir / "my figure.gltf");
  exportGltf(s.mesh, *s.deformer, s.rig, clip, dir / "figure.glb");
  const auto a = test::loadMorphPlayback(test::loadGltfModel(dir / "my figure.gltf"));
  const auto b = test::loadMorphPlayback(test::loadGltfModel(dir / "figure.glb"));
  for (double t : {0.0, 0.25, 0.5}) EXPECT_EQ(test::maxDistance(a.positionsAt(t), b.positionsAt(t)), 0.0);
}

/// Two bars far apart: a point handle in the first, three in the second (which pin its
/// rotation); the clip moves only the first.
struct TwoBars {
  Mesh mesh;
  Rig rig;
  Clip clip;
};

TwoBars twoBars(int segments = 40) {
  TwoBars scene;
  scene.mesh = test::barMesh(4.0f, 0.25f, segments);
  const std::size_t n = scene.mesh.positions.size();
  for (std::size_t v = 0; v < n; ++v) scene.mesh.positions.push_back(scene.mesh.positions[v] + Eigen::Vector3f(0, 0, 100));
  for (std::size_t t = 0, count = scene.mesh.triangles.size(); t < count; ++t) {
    auto tri = scene.mesh.triangles[t];
    for (auto& i : tri) i += std::uint32_t(n);
    scene.mesh.triangles.push_back(tri);
  }
  scene.rig.handles = {test::point("a", {2, 0, 0}, -1), test::point("b", {0, 0, 100}, -1), test::point("c", {4, 0, 100}, -1),
                       test::point("d", {2, 0.25f, 100}, -1)};
  scene.clip.name = "nudge";
  scene.clip.endFrame = 10;
  insertKey(scene.clip, "a", TranslationKey{0.0, Eigen::Vector3f::Zero()});
  insertKey(scene.clip, "a", TranslationKey{10.0, Eigen::Vector3f(0, 0.5f, 0)});
  return scene;
}

TEST(GltfExport, TargetsThatMoveFewVerticesAreSparse) {
  const TwoBars scene = twoBars();
  // The focal falloff: the surface falloff's weight floor moves every vertex a little
  // with every handle (docs/DEFORMATION.md), so its targets are dense.
  const Deformer deformer(scene.mesh, scene.rig.deformationHandles(), deformOptionsBeforeSurfaceFalloff());
  GltfExportOptions options;
  options.targets = TargetEncoding::PerFrame;
  options.normals = false;
  const auto file = test::scratchDir("gltf_sparse") / "bars.glb";
  const auto report = exportGltf(scene.mesh, deformer, scene.rig, scene.clip, file, options);
  EXPECT_GE(report.sparseAccessors, 10u) << "every moving frame moves only the first bar";
  EXPECT_VALID_GLTF(file);
  const auto model = test::loadGltfModel(file);
  const auto& target = model.accessors.at(std::size_t(model.meshes[0].primitives[0].targets[5].at("POSITION")));
  EXPECT_TRUE(target.sparse.isSparse);
  EXPECT_EQ(std::size_t(target.sparse.count), scene.mesh.vertexCount() / 2);
  EXPECT_FALSE(model.meshes[0].primitives[0].targets[5].count("NORMAL")) << "--no-normals";
  const auto playback = test::loadMorphPlayback(model);
  for (int frame = 0; frame <= 10; ++frame)
    EXPECT_LE(test::maxDistance(playback.positionsAt(frame / 30.0), evaluated(deformer, scene.rig, scene.clip, frame)), 2e-4);
}

TEST(GltfExport, HandlesBecomeAnimatedEmptyNodes) {
  const Scene& s = figureScene();
  const Clip clip = test::swingClip(s.rig, 11, 8);
  GltfExportOptions options;
  options.handles = true;
  const auto file = test::scratchDir("gltf_handles") / "figure.glb";
  exportGltf(s.mesh, *s.deformer, s.rig, clip, file, options);
  EXPECT_VALID_GLTF(file);
  const auto model = test::loadGltfModel(file);
  ASSERT_EQ(model.nodes.size(), 2 + s.rig.handles.size());
  EXPECT_EQ(model.nodes[1].name, "rig");
  EXPECT_EQ(model.nodes[1].children.size(), s.rig.handles.size());
  const auto& animation = model.animations.at(0);
  EXPECT_EQ(animation.channels.size(), 1 + 3 * s.rig.handles.size());
  // The translation channel of each handle node follows the posed head.
  const auto globals = globalTransforms(s.rig, sampleClip(clip, s.rig, 10.0));
  for (const auto& channel : animation.channels) {
    if (channel.target_path != "translation") continue;
    const int handle = s.rig.find(model.nodes[std::size_t(channel.target_node)].name);
    ASSERT_GE(handle, 0);
    const auto values = test::readFloats(model, animation.samplers[std::size_t(channel.sampler)].output);
    const Eigen::Vector3f last(values[values.size() - 3], values[values.size() - 2], values[values.size() - 1]);
    EXPECT_LE((last - globals[std::size_t(handle)] * s.rig.handles[std::size_t(handle)].head).norm(), 1e-5f);
  }
}

TEST(GltfExport, AClipWithoutKeysWritesTheRestPose) {
  const Scene& s = figureScene();
  Clip empty;
  empty.name = "empty";
  const auto file = test::scratchDir("gltf_empty_clip") / "rest.glb";
  const auto report = exportGltf(s.mesh, *s.deformer, s.rig, empty, file);
  EXPECT_EQ(report.targets, 0u);
  ASSERT_EQ(report.warnings.size(), 1u);
  EXPECT_NE(report.warnings[0].find("has no keys"), std::string::npos) << report.warnings[0];
  EXPECT_VALID_GLTF(file);
  const auto model = test::loadGltfModel(file);
  EXPECT_TRUE(model.animations.empty());
  EXPECT_EQ(test::maxDistance(test::loadMorphPlayback(model).positionsAt(0.0), s.mesh.positions), 0.0);
}

TEST(GltfExport, ASingleFrameClipIsOneKeyframe) {
  const Scene& s = figureScene();
  Clip clip = test::swingClip(s.rig, 11, 9);
  clip.startFrame = clip.endFrame = 5.0;
  const auto file = test::scratchDir("gltf_single_frame") / "pose.glb";
  const auto report = exportGltf(s.mesh, *s.deformer, s.rig, clip, file);
  EXPECT_EQ(report.frames, 1u);
  EXPECT_EQ(report.targets, 1u);
  EXPECT_VALID_GLTF(file);
  const auto playback = test::loadMorphPlayback(test::loadGltfModel(file));
  EXPECT_LE(test::maxDistance(playback.positionsAt(0.0), evaluated(*s.deformer, s.rig, clip, 5.0)), 1e-5 * s.diagonal);
}

TEST(GltfExport, AMeshWithoutFacesIsWrittenAsPoints) {
  TwoBars scene = twoBars();
  scene.mesh.triangles.clear();
  const Deformer deformer(scene.mesh, scene.rig.deformationHandles());
  const auto file = test::scratchDir("gltf_points") / "cloud.glb";
  const auto report = exportGltf(scene.mesh, deformer, scene.rig, scene.clip, file);
  ASSERT_FALSE(report.warnings.empty());
  EXPECT_NE(report.warnings[0].find("no faces"), std::string::npos);
  EXPECT_VALID_GLTF(file);
  const auto model = test::loadGltfModel(file);
  EXPECT_EQ(model.meshes[0].primitives[0].mode, TINYGLTF_MODE_POINTS);
  EXPECT_FALSE(model.meshes[0].primitives[0].attributes.count("NORMAL"));
}

TEST(GltfExport, PerFrameRespectsTheTargetLimitUnlessLifted) {
  const TwoBars scene = twoBars(4);  // 300 targets: keep the mesh tiny (the sanitizer run is slow)
  const Deformer deformer(scene.mesh, scene.rig.deformationHandles());
  Clip clip = scene.clip;
  clip.endFrame = 299;  // 300 frames
  insertKey(clip, "a", TranslationKey{299.0, Eigen::Vector3f(0, 1, 0)});
  GltfExportOptions options;
  options.targets = TargetEncoding::PerFrame;
  options.normals = false;
  const auto dir = test::scratchDir("gltf_target_limit");
  const auto limited = exportGltf(scene.mesh, deformer, scene.rig, clip, dir / "limited.glb", options);
  EXPECT_EQ(limited.frameStep, 2);
  EXPECT_LE(limited.targets, 256u);
  ASSERT_FALSE(limited.warnings.empty());
  EXPECT_NE(limited.warnings[0].find("256"), std::string::npos) << limited.warnings[0];
  EXPECT_NE(limited.warnings[0].find("compressed"), std::string::npos);
  EXPECT_VALID_GLTF(dir / "limited.glb");
  options.maxTargets = 0;
  const auto lifted = exportGltf(scene.mesh, deformer, scene.rig, clip, dir / "lifted.glb", options);
  EXPECT_EQ(lifted.targets, 300u);
  EXPECT_TRUE(lifted.warnings.empty());
}

TEST(GltfExport, FrameStepBakesEveryNthFrameAndTheEnd) {
  Clip clip;
  clip.startFrame = 0;
  clip.endFrame = 10;
  EXPECT_EQ(bakeFrames(clip, 3), (std::vector<double>{0, 3, 6, 9, 10}));
  EXPECT_EQ(bakeFrames(clip, 5), (std::vector<double>{0, 5, 10}));
  clip.endFrame = 0;
  EXPECT_EQ(bakeFrames(clip, 1), (std::vector<double>{0}));
  EXPECT_THROW(bakeFrames(clip, 0), ExportError);
}

TEST(GltfExport, CancellingLeavesNoFileAndTheOldOneIntact) {
  const Scene& s = figureScene();
  const Clip clip = test::swingClip(s.rig, 31, 10);
  const auto file = test::scratchDir("gltf_cancel") / "figure.glb";
  std::ofstream(file) << "previous";
  int calls = 0;
  EXPECT_THROW(exportGltf(s.mesh, *s.deformer, s.rig, clip, file, {}, [&](double) { return ++calls < 5; }), Cancelled);
  std::ifstream in(file);
  std::string content((std::istreambuf_iterator<char>(in)), {});
  EXPECT_EQ(content, "previous");
  EXPECT_EQ(std::distance(std::filesystem::directory_iterator(file.parent_path()), {}), 1) << "no temporary left";
}

TEST(GltfExport, AFailedWriteKeepsThePreviousFile) {
  const Scene& s = figureScene();
  const Clip clip = test::swingClip(s.rig, 11, 11);
  const auto file = test::scratchDir("gltf_write_fault") / "figure.glb";
  exportGltf(s.mesh, *s.deformer, s.rig, clip, file);
  const auto before = std::filesystem::file_size(file);
  setWriteFaultForTesting(1000);
  const std::string message =
      test::errorOf([&] { exportGltf(s.mesh, *s.deformer, s.rig, test::swingClip(s.rig, 21, 12), file); });
  setWriteFaultForTesting(std::nullopt);
  EXPECT_NE(message.find(file.string()), std::string::npos) << message;
  EXPECT_EQ(std::filesystem::file_size(file), before);
  EXPECT_VALID_GLTF(file);
}

TEST(GltfExport, BadOptionsAreClearErrors) {
  const Scene& s = figureScene();
  const Clip clip = test::swingClip(s.rig, 11, 13);
  const auto dir = test::scratchDir("gltf_bad_options");
  EXPECT_NE(test::errorOf([&] { exportGltf(s.mesh, *s.deformer, s.rig, clip, dir / "x.fbx"); }).find("expected .glb or .gltf"),
            std::string::npos);
  GltfExportOptions options;
  options.frameStep = 0;
  EXPECT_NE(test::errorOf([&] { exportGltf(s.mesh, *s.deformer, s.rig, clip, dir / "x.glb", options); }).find("frame step"),
            std::string::npos);
  options = {};
  options.maxError = -1;
  EXPECT_NE(test::errorOf([&] { exportGltf(s.mesh, *s.deformer, s.rig, clip, dir / "x.glb", options); }).find("error bound"),
            std::string::npos);
  EXPECT_FALSE(std::filesystem::exists(dir / "x.glb"));
}

}  // namespace
}  // namespace posemls
