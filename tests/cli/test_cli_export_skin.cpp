// posemls-cli export --skin end to end on the bundled example figure_wave: the file passes
// the Khronos validator and, skinned as a viewer does, meets the goals (RMS error
// at most 1e-3 of the diagonal with 4 influences and no correctives; every vertex of every
// baked frame within 1e-3 with correctives); bad input gives clear errors.

#include <gtest/gtest.h>

#include "cli_runner.h"
#include "gltf_skin_playback.h"
#include "gltf_validator.h"
#include "posemls/animation/bake.h"
#include "posemls/animation/pose_evaluation.h"
#include "posemls/project/project.h"

namespace posemls {
namespace {

std::string quoted(const std::filesystem::path& p) { return "'" + p.string() + "'"; }

const std::filesystem::path& waveProject() {
  static const auto path = test::sourceDir() / "examples" / "01_figure_wave" / "figure_wave.posemls";
  return path;
}

struct PlaybackError {
  double rms = 0.0, largest = 0.0, diagonal = 0.0;
};

/// The file skinned as a viewer does at every baked frame of the project's clip, against
/// PoseMLS's own evaluation.
PlaybackError playbackError(const std::filesystem::path& file) {
  const Project project = loadProject(waveProject());
  const Mesh mesh = loadProjectMesh(project, waveProject());
  const Deformer deformer(mesh, project.rig.deformationHandles(), project.deformation);
  const auto model = test::loadGltfModel(file);
  const auto playback = test::loadSkinnedPlayback(model);
  const Clip& clip = project.clip();
  std::vector<Eigen::Vector3f> expected(mesh.vertexCount());
  PlaybackError error;
  double squares = 0.0;
  std::size_t count = 0;
  for (double frame : bakeFrames(clip, 1)) {
    evaluateFrame(deformer, project.rig, clip, frame, expected);
    const auto played = playback.positionsAt((frame - clip.startFrame) / clip.fps);
    for (std::size_t v = 0; v < expected.size(); ++v) {
      const double d = double((played[v] - expected[v]).norm());
      squares += d * d;
      error.largest = std::max(error.largest, d);
      ++count;
    }
  }
  error.rms = std::sqrt(squares / double(count));
  const auto box = boundingBox(mesh.positions);
  error.diagonal = double((box.max - box.min).norm());
  return error;
}

TEST(CliExportSkin, FourInfluencesMeetTheRmsGoalOnFigureWave) {
  const auto out = test::scratchDir("cli_export_skin4") / "wave.glb";
  const auto r = test::runCli("export " + quoted(waveProject()) + " -o " + quoted(out) + " --skin");
  ASSERT_EQ(r.exitCode, 0) << r.output;
  for (const char* line : {"skin, correctives none", "joints   22, 4 influences", "rms", "fit", "error", "bytes"})
    EXPECT_NE(r.output.find(line), std::string::npos) << line << "\n" << r.output;
  EXPECT_VALID_GLTF(out);
  const PlaybackError error = playbackError(out);
  EXPECT_LE(error.rms, 1e-3 * error.diagonal);
}

TEST(CliExportSkin, CorrectivesBringEveryVertexWithinTheBoundOnFigureWave) {
  const auto out = test::scratchDir("cli_export_skin_correctives") / "wave.gltf";
  const auto r = test::runCli("export " + quoted(waveProject()) + " -o " + quoted(out) +
                              " --skin --correctives compressed --max-error 1e-3");
  ASSERT_EQ(r.exitCode, 0) << r.output;
  EXPECT_EQ(r.output.find("warning"), std::string::npos) << r.output;
  EXPECT_VALID_GLTF(out);
  const PlaybackError error = playbackError(out);
  EXPECT_LE(error.largest, 1e-3 * error.diagonal);
  EXPECT_GT(test::loadGltfModel(out).meshes[0].primitives[0].targets.size(), 0u);
}

TEST(CliExportSkin, BadInputIsAClearError) {
  const auto dir = test::scratchDir("cli_export_skin_bad");
  for (const std::string args : {"--skin --influences 5", "--skin --correctives all", "--influences 8", "--correctives none"}) {
    const auto r = test::runCli("export " + quoted(waveProject()) + " -o " + quoted(dir / "x.glb") + " " + args);
    EXPECT_EQ(r.exitCode, 2) << args << "\n" << r.output;
  }
  // A project whose clip has no keys: nothing to fit the weights to.
  Project project = loadProject(waveProject());
  for (auto& [name, track] : project.clips.at(0).tracks) track = {};
  saveProject(project, dir / "still.posemls");
  const auto r = test::runCli("export " + quoted(dir / "still.posemls") + " -o " + quoted(dir / "x.glb") + " --skin");
  EXPECT_EQ(r.exitCode, 1) << r.output;
  EXPECT_NE(r.output.find("a skin is fitted to the clips' frames, and no clip has keys"), std::string::npos) << r.output;
  EXPECT_FALSE(std::filesystem::exists(dir / "x.glb"));
}

}  // namespace
}  // namespace posemls
