// posemls-cli export end to end: the bundled example and the armadillo example export in
// both encodings, pass the Khronos validator and play back what PoseMLS evaluates; bad
// input gives clear errors.

#include <gtest/gtest.h>

#include <fstream>

#include "cli_runner.h"
#include "gltf_playback.h"
#include "gltf_validator.h"
#include "posemls/animation/pose_evaluation.h"
#include "posemls/project/project.h"

namespace posemls {
namespace {

std::string quoted(const std::filesystem::path& p) { return "'" + p.string() + "'"; }

/// The largest distance, over every frame of the project's clip, between the file played
/// back at that frame's time and PoseMLS's own evaluation.
double playbackError(const std::filesystem::path& projectPath, const std::filesystem::path& file) {
  const Project project = loadProject(projectPath);
  const Mesh mesh = loadProjectMesh(project, projectPath);
  const Deformer deformer(mesh, project.rig.deformationHandles(), project.deformation);
  const auto playback = test::loadMorphPlayback(test::loadGltfModel(file));
  const Clip& clip = project.clip();
  std::vector<Eigen::Vector3f> expected(mesh.vertexCount());
  double worst = 0.0;
  for (double frame = clip.startFrame; frame <= clip.endFrame; frame += 1.0) {
    evaluateFrame(deformer, project.rig, clip, frame, expected);
    worst = std::max(worst, test::maxDistance(playback.positionsAt((frame - clip.startFrame) / clip.fps), expected));
  }
  return worst;
}

double diagonalOf(const std::filesystem::path& projectPath) {
  const Project project = loadProject(projectPath);
  const auto box = boundingBox(loadProjectMesh(project, projectPath).positions);
  return double((box.max - box.min).norm());
}

struct ExampleCase {
  const char* project;
  const char* encoding;
  const char* extension;
};

class CliExportExamples : public ::testing::TestWithParam<ExampleCase> {};

TEST_P(CliExportExamples, ExportValidatesAndPlaysBackTheProject) {
  const ExampleCase c = GetParam();
  const auto project = test::sourceDir() / "examples" / c.project;
  if (!std::filesystem::exists(project)) GTEST_SKIP() << project << " missing";
  const std::string name = std::filesystem::path(c.project).stem().string() + "_" + c.encoding;
  const auto out = test::scratchDir("cli_export_" + name) / (name + c.extension);
  const auto r = test::runCli("export " + quoted(project) + " -o " + quoted(out) + " --targets " + c.encoding);
  ASSERT_EQ(r.exitCode, 0) << r.output;
  for (const char* line : {"frames", "targets", "error", "bytes", "time"})
    EXPECT_NE(r.output.find(line), std::string::npos) << r.output;
  EXPECT_VALID_GLTF(out);
  const double diagonal = diagonalOf(project);
  const double bound = std::string(c.encoding) == "per-frame" ? 2e-6 : 1e-3;
  EXPECT_LE(playbackError(project, out), bound * diagonal * 1.001) << r.output;
}

INSTANTIATE_TEST_SUITE_P(Examples, CliExportExamples,
                         ::testing::Values(ExampleCase{"01_figure_wave/figure_wave.posemls", "compressed", ".glb"},
                                           ExampleCase{"01_figure_wave/figure_wave.posemls", "per-frame", ".gltf"},
                                           ExampleCase{"02_armadillo_pose/armadillo_pose.posemls", "compressed", ".gltf"},
                                           ExampleCase{"02_armadillo_pose/armadillo_pose.posemls", "per-frame", ".glb"}),
                         [](const auto& info) {
                           return std::string(info.param.project).substr(0, 2) + "_" +
                                  (std::string(info.param.encoding) == "per-frame" ? "per_frame" : "compressed");
                         });

TEST(CliExport, OptionsReachTheFile) {
  const auto project = test::sourceDir() / "examples" / "01_figure_wave" / "figure_wave.posemls";
  const auto out = test::scratchDir("cli_export_options") / "wave.glb";
  const auto r = test::runCli("export " + quoted(project) + " -o " + quoted(out) +
                              " --targets per-frame --frame-step 4 --no-normals --handles");
  ASSERT_EQ(r.exitCode, 0) << r.output;
  EXPECT_NE(r.output.find("every 4"), std::string::npos) << r.output;
  EXPECT_VALID_GLTF(out);
  const auto model = test::loadGltfModel(out);
  const auto& primitive = model.meshes.at(0).primitives.at(0);
  EXPECT_EQ(primitive.targets.size(), 16u) << "frames 0, 4, ..., 60";
  EXPECT_FALSE(primitive.targets[0].count("NORMAL"));
  EXPECT_TRUE(primitive.attributes.count("NORMAL")) << "the rest mesh keeps its normals";
  EXPECT_GT(model.nodes.size(), 2u) << "the handles as nodes";
}

TEST(CliExport, AMissingMeshIsAClearError) {
  const auto dir = test::scratchDir("cli_export_missing_mesh");
  Project project = loadProject(test::sourceDir() / "examples" / "01_figure_wave" / "figure_wave.posemls");
  project.mesh.builtinFigure = false;
  project.mesh.path = "gone.obj";
  saveProject(project, dir / "lost.posemls");
  const auto r = test::runCli("export " + quoted(dir / "lost.posemls") + " -o " + quoted(dir / "out.glb"));
  EXPECT_EQ(r.exitCode, 1) << r.output;
  EXPECT_NE(r.output.find("gone.obj"), std::string::npos) << r.output;
  EXPECT_FALSE(std::filesystem::exists(dir / "out.glb"));
}

TEST(CliExport, BadArgumentsAreUsageErrors) {
  const auto project = test::sourceDir() / "examples" / "01_figure_wave" / "figure_wave.posemls";
  const auto out = test::scratchDir("cli_export_usage") / "x.glb";
  for (const std::string args : {"--targets frames", "--frame-step 0", "--max-error -1", "--max-targets many"}) {
    const auto r = test::runCli("export " + quoted(project) + " -o " + quoted(out) + " " + args);
    EXPECT_EQ(r.exitCode, 2) << args << "\n" << r.output;
  }
  const auto r = test::runCli("export " + quoted(project) + " -o " + quoted(out.parent_path() / "x.fbx"));
  EXPECT_EQ(r.exitCode, 1);
  EXPECT_NE(r.output.find("expected .glb or .gltf"), std::string::npos) << r.output;
  EXPECT_FALSE(std::filesystem::exists(out));
}

}  // namespace
}  // namespace posemls
