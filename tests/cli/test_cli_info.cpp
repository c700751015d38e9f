// End-to-end tests of `posemls-cli info MESH [--json]`.

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>

#include "cli_runner.h"
#include "test_paths.h"

namespace fs = std::filesystem;
using posemls::test::runCli;

namespace {

std::string quotedPath(const fs::path& path) { return "'" + path.string() + "'"; }

fs::path cube() { return posemls::test::dataDir() / "meshes" / "cube_quads.obj"; }

}  // namespace

TEST(CliInfo, PrintsTheReport) {
  const auto result = runCli("info " + quotedPath(cube()));
  ASSERT_EQ(result.exitCode, 0) << result.output;
  EXPECT_NE(result.output.find("cube_quads.obj"), std::string::npos) << result.output;
  for (const char* line : {"vertices: 8\n", "faces: 12\n", "components: 1\n", "boundary edges: 0\n", "non-manifold edges: 0\n",
                           "degenerate faces: 0\n", "unused vertices: 0\n", "closed: yes\n"})
    EXPECT_NE(result.output.find(line), std::string::npos) << line << " not in:\n" << result.output;
}

TEST(CliInfo, JsonParsesAndHasTheCounts) {
  for (const std::string& args : {"info --json " + quotedPath(cube()), "info " + quotedPath(cube()) + " --json"}) {
    SCOPED_TRACE(args);
    const auto result = runCli(args);
    ASSERT_EQ(result.exitCode, 0) << result.output;
    const auto json = nlohmann::json::parse(result.output);
    EXPECT_EQ(json["file"], cube().string());
    EXPECT_EQ(json["vertices"], 8);
    EXPECT_EQ(json["faces"], 12);
    EXPECT_EQ(json["components"], 1);
    EXPECT_EQ(json["boundaryEdges"], 0);
    EXPECT_EQ(json["unusedVertices"], 0);
    EXPECT_EQ(json["bounds"]["max"], nlohmann::json::array({1, 1, 1}));
  }
}

TEST(CliInfo, SharedBunnyCountsInJson) {
  const fs::path bunny = posemls::test::sharedMesh("bunny.obj");
  if (!fs::exists(bunny)) GTEST_SKIP() << "shared mesh missing: " << bunny;
  const auto result = runCli("info --json " + quotedPath(bunny));
  ASSERT_EQ(result.exitCode, 0) << result.output;
  const auto json = nlohmann::json::parse(result.output);
  EXPECT_EQ(json["vertices"], 35947);
  EXPECT_EQ(json["faces"], 69451);
  EXPECT_EQ(json["boundaryEdges"], 223);
  EXPECT_EQ(json["unusedVertices"], 1113);
  EXPECT_NE(runCli("info " + quotedPath(bunny)).output.find("vertices: 35,947\n"), std::string::npos);
}

TEST(CliInfo, MissingFileExitsNonZeroNamingTheFile) {
  const fs::path missing = posemls::test::scratchDir("cli_info_missing") / "no_such_mesh.obj";
  const auto result = runCli("info " + quotedPath(missing));
  EXPECT_EQ(result.exitCode, 1) << result.output;
  EXPECT_NE(result.output.find("error: mesh '" + missing.string() + "': file not found"), std::string::npos) << result.output;
}

TEST(CliInfo, UnknownExtensionExitsNonZero) {
  const fs::path path = posemls::test::scratchDir("cli_info_extension") / "mesh.xyz";
  std::ofstream(path) << "v 0 0 0\n";
  const auto result = runCli("info " + quotedPath(path));
  EXPECT_EQ(result.exitCode, 1) << result.output;
  EXPECT_NE(result.output.find("mesh.xyz"), std::string::npos) << result.output;
  EXPECT_NE(result.output.find("unknown extension '.xyz'"), std::string::npos) << result.output;
}

TEST(CliInfo, MalformedFileExitsNonZeroWithTheProblem) {
  const fs::path path = posemls::test::scratchDir("cli_info_malformed") / "broken.obj";
  std::ofstream(path) << "v 0 0 0\nv 1 nan 0\n";
  const auto result = runCli("info " + quotedPath(path));
  EXPECT_EQ(result.exitCode, 1) << result.output;
  EXPECT_NE(result.output.find("broken.obj': line 2: coordinate 'nan' is not finite"), std::string::npos) << result.output;
}

TEST(CliInfo, UsageErrors) {
  EXPECT_EQ(runCli("info").exitCode, 2);
  EXPECT_EQ(runCli("info " + quotedPath(cube()) + " extra").exitCode, 2);
  EXPECT_EQ(runCli("info " + quotedPath(cube()) + " --jsno").exitCode, 2);
}
