// posemls-cli new-project, key, clip and sample end to end, and the bundled example.

#include <gtest/gtest.h>

#include <fstream>

#include "cli_runner.h"
#include "posemls/mesh/mesh_io.h"
#include "posemls/project/project.h"
#include "test_meshes.h"

namespace posemls {
namespace {

std::string quoted(const std::filesystem::path& p) { return "'" + p.string() + "'"; }

TEST(CliProject, SampleRunsOnTheBundledExampleOutOfTheBox) {
  const auto example = test::sourceDir() / "examples" / "01_figure_wave" / "figure_wave.posemls";
  const auto out = test::scratchDir("cli_sample_example") / "wave.obj";
  const auto r = test::runCli("sample " + quoted(example) + " --time 0.5 -o " + quoted(out));
  ASSERT_EQ(r.exitCode, 0) << r.output;
  const Mesh posed = loadMesh(out);
  const Project project = loadProject(example);
  const Mesh rest = loadProjectMesh(project, example);
  ASSERT_EQ(posed.vertexCount(), rest.vertexCount());
  // Half a second in, the left arm is raised: its hand is far above where it rests.
  float restTop = -1e9f, posedTop = -1e9f;
  for (std::size_t v = 0; v < rest.vertexCount(); ++v)
    if (rest.positions[v].x() > 0.6f)
      restTop = std::max(restTop, rest.positions[v].y()), posedTop = std::max(posedTop, posed.positions[v].y());
  EXPECT_GT(posedTop, restTop + 0.2f);
}

TEST(CliProject, ScriptedProjectFromMeshToSample) {
  const auto dir = test::scratchDir("cli_project_script");
  saveMesh(test::barMesh(4.0f, 0.25f, 40), dir / "bar.obj");
  std::ofstream(dir / "bar.json") << R"({"format": "posemls-rig", "version": 1, "name": "bar", "handles": [
    {"name": "left", "type": "ellipsoid", "head": [0,0,0], "tail": [2,0,0], "radius": 0.2, "parent": null},
    {"name": "right", "type": "ellipsoid", "head": [2,0,0], "tail": [4,0,0], "radius": 0.2, "parent": "left"}]})";
  const auto project = dir / "bar.posemls";
  auto run = [&](const std::string& args) {
    const auto r = test::runCli(args);
    EXPECT_EQ(r.exitCode, 0) << args << "\n" << r.output;
    return r.output;
  };
  run("new-project " + quoted(dir / "bar.obj") + " --rig " + quoted(dir / "bar.json") + " -o " + quoted(project));
  run("clip " + quoted(project) + " --fps 24 --start 0 --end 48 --loop on");
  run("key " + quoted(project) + " --handle right --frame 0 --rotate-deg 0 0 0 --interpolation linear");
  run("key " + quoted(project) + " --handle right --frame 24 --rotate-deg 0 0 90 --interpolation linear");
  const Project p = loadProject(project);
  EXPECT_EQ(p.clip().fps, 24);
  EXPECT_TRUE(p.clip().loop);
  ASSERT_EQ(p.clip().tracks.at("right").rotation.size(), 2u);

  // Half-way (frame 12, 0.5 s at 24 fps) the far end has turned about 45 degrees.
  run("sample " + quoted(project) + " --time 0.5 -o " + quoted(dir / "half.obj"));
  run("sample " + quoted(project) + " --frame 24 -o " + quoted(dir / "full.obj"));
  const Mesh rest = loadMesh(dir / "bar.obj"), half = loadMesh(dir / "half.obj"), full = loadMesh(dir / "full.obj");
  float halfY = 0, fullY = 0;
  int count = 0;
  for (std::size_t v = 0; v < rest.vertexCount(); ++v)
    if (rest.positions[v].x() > 3.9f) halfY += half.positions[v].y(), fullY += full.positions[v].y(), ++count;
  EXPECT_GT(fullY / count, 1.4f);
  EXPECT_GT(halfY / count, 0.5f);
  EXPECT_LT(halfY / count, fullY / count);

  run("key " + quoted(project) + " --handle right --frame 24 --delete");
  EXPECT_EQ(loadProject(project).clip().tracks.at("right").rotation.size(), 1u);
}

TEST(CliProject, ErrorsAreClear) {
  const auto dir = test::scratchDir("cli_project_errors");
  const auto example = test::sourceDir() / "examples" / "01_figure_wave" / "figure_wave.posemls";
  std::filesystem::copy_file(example, dir / "wave.posemls");
  const std::string project = quoted(dir / "wave.posemls");
  auto r = test::runCli("key " + project + " --handle elbow --frame 3 --rotate-deg 0 0 10");
  EXPECT_EQ(r.exitCode, 1);
  EXPECT_NE(r.output.find("handle 'elbow' is not in the rig"), std::string::npos) << r.output;
  r = test::runCli("key " + project + " --handle head --frame 3 --rotate-deg 0 0 10 --interpolation cubic");
  EXPECT_EQ(r.exitCode, 2);
  EXPECT_NE(r.output.find("--interpolation: expected constant, linear or bezier"), std::string::npos) << r.output;
  r = test::runCli("key " + project + " --handle head --frame 3");
  EXPECT_EQ(r.exitCode, 2);
  r = test::runCli("sample " + project + " --time 1 --frame 2 -o x.obj");
  EXPECT_EQ(r.exitCode, 2);
  EXPECT_NE(r.output.find("exactly one of --time"), std::string::npos) << r.output;
  r = test::runCli("sample " + quoted(dir / "none.posemls") + " --time 1 -o x.obj");
  EXPECT_EQ(r.exitCode, 1);
  EXPECT_NE(r.output.find("project 'none.posemls'"), std::string::npos) << r.output;
  r = test::runCli("clip " + project + " --start 50 --end 10");
  EXPECT_EQ(r.exitCode, 1);
  EXPECT_NE(r.output.find("clip"), std::string::npos) << r.output;
}

}  // namespace
}  // namespace posemls
