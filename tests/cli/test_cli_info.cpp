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

// A triangle soup (as three.js's exporter writes one): every triangle its own vertices.
// `info` counts the surface after welding, and says how many vertices were welded.
TEST(CliInfo, ATriangleSoupIsReportedAsItsWeldedSurface) {
  const fs::path path = posemls::test::scratchDir("cli_info_soup") / "soup.obj";
  {
    std::ofstream out(path);
    // The cube of cube_quads.obj as 12 triangles with 36 vertices of their own.
    const int corners[8][3] = {{0, 0, 0}, {1, 0, 0}, {1, 1, 0}, {0, 1, 0}, {0, 0, 1}, {1, 0, 1}, {1, 1, 1}, {0, 1, 1}};
    const int faces[12][3] = {{0, 2, 1}, {0, 3, 2}, {4, 5, 6}, {4, 6, 7}, {0, 1, 5}, {0, 5, 4},
                              {1, 2, 6}, {1, 6, 5}, {2, 3, 7}, {2, 7, 6}, {3, 0, 4}, {3, 4, 7}};
    for (const auto& f : faces)
      for (int c : f) out << "v " << corners[c][0] << ' ' << corners[c][1] << ' ' << corners[c][2] << '\n';
    for (int f = 0; f < 12; ++f) out << "f " << 3 * f + 1 << ' ' << 3 * f + 2 << ' ' << 3 * f + 3 << '\n';
  }
  const auto text = runCli("info " + quotedPath(path));
  ASSERT_EQ(text.exitCode, 0) << text.output;
  for (const char* line : {"vertices: 36\n", "components: 1\n", "boundary edges: 0\n", "welded vertices: 28\n", "closed: yes\n",
                           "orientation: outward\n"})
    EXPECT_NE(text.output.find(line), std::string::npos) << line << " not in:\n" << text.output;
  EXPECT_EQ(text.output.find("separate pieces"), std::string::npos) << text.output;
  const auto json = nlohmann::json::parse(runCli("info --json " + quotedPath(path)).output);
  EXPECT_EQ(json["vertices"], 36);
  EXPECT_EQ(json["weldedVertices"], 28);
  EXPECT_EQ(json["components"], 1);
}
