// posemls-cli rigidity end to end: the report of a bent bar and of the human rig on a
// shared mesh, text and JSON, the deformer options, clear errors.

#include <gtest/gtest.h>

#include <fstream>
#include <nlohmann/json.hpp>

#include "bent_bar.h"
#include "cli_runner.h"
#include "posemls/mesh/mesh_io.h"
#include "test_meshes.h"

namespace posemls {
namespace {

using test::kBarRig;
using test::kBend;
const auto write = test::writeText;

// The default's surface falloff with a narrow band: the middle of a bent bone stays rigid
// (at the default band 1 it stretches 5%, the old focal default 8%; docs/DEFORMATION.md).
const char* kSurface = " --band 0.5";

struct Files {
  std::filesystem::path dir, mesh, rig, pose;
  std::string command(bool surface = true) const {
    return "rigidity '" + mesh.string() + "' --rig '" + rig.string() + "' --pose '" + pose.string() + "'" +
           (surface ? kSurface : "");
  }
};

Files barFiles(const std::string& name) {
  Files f;
  f.dir = test::scratchDir(name);
  f.mesh = f.dir / "bar.obj", f.rig = f.dir / "bar.json", f.pose = f.dir / "bend.json";
  saveMesh(test::barMesh(4.0f, 0.25f, 40), f.mesh);
  write(f.rig, kBarRig);
  write(f.pose, kBend);
  return f;
}

nlohmann::json partNamed(const nlohmann::json& report, const std::string& name) {
  for (const auto& p : report["parts"])
    if (p["handle"] == name) return p;
  return {};
}

TEST(CliRigidity, JsonReportOfABentBar) {
  const Files f = barFiles("cli_rigidity_json");
  const auto r = test::runCli(f.command() + " --json");
  ASSERT_EQ(r.exitCode, 0) << r.output;
  const auto report = nlohmann::json::parse(r.output);
  EXPECT_EQ(report["settings"]["mode"], "rigid");
  EXPECT_EQ(report["settings"]["falloff"], "surface");  // the default since issue 16
  EXPECT_EQ(report["settings"]["alpha"], 4.0);
  ASSERT_EQ(report["parts"].size(), 1u) << r.output;  // the pose moves only the right half
  const auto right = partNamed(report, "right");
  ASSERT_FALSE(right.is_null());
  EXPECT_GT(right["vertices"].get<int>(), 100);
  EXPECT_NEAR(right["boneAngleDeg"].get<double>(), 90.0, 1e-3);
  EXPECT_NEAR(right["fittedAngleDeg"].get<double>(), 90.0, 10.0);
  EXPECT_GT(right["follow"].get<double>(), 0.9);
  EXPECT_LT(right["midEdgeChangeP95"].get<double>(), 0.02);  // the middle of the bent half stays rigid
  EXPECT_GE(right["edgeChangeP95"].get<double>(), right["midEdgeChangeP95"].get<double>());
  const auto& edges = report["edges"];
  EXPECT_GT(edges["count"].get<int>(), 1000);
  EXPECT_LE(edges["mean"].get<double>(), edges["p95"].get<double>() + 1e-12);
  EXPECT_LE(edges["p95"].get<double>(), edges["p99"].get<double>());
  EXPECT_LE(edges["p99"].get<double>(), edges["max"].get<double>());
  const int triangles = int(loadMesh(f.mesh).triangles.size());
  EXPECT_EQ(report["triangles"].get<int>(), triangles);
  EXPECT_LT(report["flippedTriangles"].get<int>(), triangles / 50);

  // The paper's settings: the same bend, followed less far.
  const auto paper = test::runCli(f.command(false) + " --json --falloff focal --alpha 1 --frame-weight 1");
  ASSERT_EQ(paper.exitCode, 0) << paper.output;
  const auto old = nlohmann::json::parse(paper.output);
  EXPECT_EQ(old["settings"]["falloff"], "focal");
  EXPECT_EQ(old["settings"]["alpha"], 1.0);
  EXPECT_EQ(old["settings"]["reach"], 0.0);
  EXPECT_LT(partNamed(old, "right")["follow"].get<double>(), right["follow"].get<double>() - 0.02);
}

TEST(CliRigidity, TextReportNamesThePartsAndTheMesh) {
  const Files f = barFiles("cli_rigidity_text");
  const auto r = test::runCli(f.command(false) + " --mode similarity --distance topological --band 0.5 --reach 1.5");
  ASSERT_EQ(r.exitCode, 0) << r.output;
  EXPECT_NE(r.output.find("rigidity (similarity, topological, surface falloff"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("band 0.5"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("reach 1.5, cutoff 0)"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("\nright "), std::string::npos) << r.output;
  EXPECT_EQ(r.output.find("\nleft "), std::string::npos) << r.output;  // not moved: not a part
  EXPECT_NE(r.output.find("flipped triangles: "), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("edges ("), std::string::npos) << r.output;
}

// `rigidity --json` of the shared human with its left elbow bent 60 degrees about -y (the
// forearm swings forward), or "" without the shared meshes.
std::string humanElbowCommand(const std::string& scratch) {
  const auto mesh = test::sharedMesh("human_man.obj");
  if (!std::filesystem::exists(mesh)) return "";
  const auto dir = test::scratchDir(scratch);
  write(dir / "elbow.json", R"({"format": "posemls-pose", "version": 1, "handles": {
    "forearm.L": {"rotation": [0, -0.5, 0, 0.8660254]}}})");
  return "rigidity '" + mesh.string() + "' --rig '" + (test::sourceDir() / "rigs" / "human.json").string() + "' --pose '" +
         (dir / "elbow.json").string() + "' --json";
}

TEST(CliRigidity, HumanElbowOnASharedMesh) {
  const std::string command = humanElbowCommand("cli_rigidity_human");
  if (command.empty()) GTEST_SKIP() << "needs the shared human_man.obj";
  const auto r = test::runCli(command);  // the defaults
  ASSERT_EQ(r.exitCode, 0) << r.output;
  const auto report = nlohmann::json::parse(test::jsonPart(r.output));
  const auto forearm = partNamed(report, "forearm.L"), hand = partNamed(report, "hand.L");
  ASSERT_FALSE(forearm.is_null()) << r.output;
  ASSERT_FALSE(hand.is_null()) << r.output;  // moved by its parent
  EXPECT_EQ(report["parts"].size(), 2u);
  EXPECT_GT(forearm["follow"].get<double>(), 0.9);
  EXPECT_GT(hand["follow"].get<double>(), 0.9);
  EXPECT_NEAR(hand["boneAngleDeg"].get<double>(), 60.0, 1e-3);
  EXPECT_LT(hand["edgeChangeP95"].get<double>(), 0.02);  // the hand keeps its shape
  EXPECT_LT(report["flippedTriangles"].get<int>(), report["triangles"].get<int>() / 100);
}

TEST(CliRigidity, BoneHeatWithACutoffMovesAHandExactlyWithItsBone) {
  // Blender's automatic weights as MLS weights (issue 33): with the cutoff, the vertices the
  // forearm holds alone follow it exactly, and the hand keeps its shape.
  const std::string command = humanElbowCommand("cli_rigidity_heat");
  if (command.empty()) GTEST_SKIP() << "needs the shared human_man.obj";
  const std::string base = command + " --falloff heat --alpha 2";
  const auto soft = test::runCli(base), cut = test::runCli(base + " --cutoff 0.025");
  ASSERT_EQ(soft.exitCode, 0) << soft.output;
  ASSERT_EQ(cut.exitCode, 0) << cut.output;
  const auto a = nlohmann::json::parse(test::jsonPart(soft.output)), b = nlohmann::json::parse(test::jsonPart(cut.output));
  EXPECT_EQ(b["settings"]["falloff"], "heat");
  EXPECT_FLOAT_EQ(b["settings"]["cutoff"].get<float>(), 0.025f);
  EXPECT_GT(partNamed(b, "hand.L")["follow"].get<double>(), 0.99);
  EXPECT_GE(partNamed(b, "forearm.L")["follow"].get<double>(), partNamed(a, "forearm.L")["follow"].get<double>());
  // Away from the elbow nothing moves at all: most edges keep their length exactly.
  EXPECT_LT(b["edges"]["p95"].get<double>(), a["edges"]["p95"].get<double>());
  EXPECT_LT(b["edges"]["p95"].get<double>(), 1e-3);
}

TEST(CliRigidity, ErrorsNameTheProblem) {
  const Files f = barFiles("cli_rigidity_errors");
  auto r = test::runCli(f.command(false) + " --falloff wobbly");
  EXPECT_EQ(r.exitCode, 1);
  EXPECT_NE(r.output.find("unknown falloff 'wobbly' (expected focal, surface or heat)"), std::string::npos) << r.output;
  r = test::runCli(f.command(false) + " --band 0");
  EXPECT_EQ(r.exitCode, 1);
  EXPECT_NE(r.output.find("weights: band must be a finite number > 0"), std::string::npos) << r.output;
  r = test::runCli(f.command(false) + " --reach -1");
  EXPECT_EQ(r.exitCode, 1);
  EXPECT_NE(r.output.find("weights: reach must be a finite number >= 0"), std::string::npos) << r.output;
  r = test::runCli(f.command(false) + " --cutoff 0.5");
  EXPECT_EQ(r.exitCode, 1);
  EXPECT_NE(r.output.find("weights: cutoff must be a number in [0, 0.5), got 0.5"), std::string::npos) << r.output;
  r = test::runCli(f.command(false) + " --band x");
  EXPECT_EQ(r.exitCode, 2);
  EXPECT_NE(r.output.find("--band: 'x' is not a finite number"), std::string::npos) << r.output;
  r = test::runCli("rigidity '" + f.mesh.string() + "' --rig '" + f.rig.string() + "'");
  EXPECT_EQ(r.exitCode, 2);
  EXPECT_NE(r.output.find("missing required option --pose"), std::string::npos) << r.output;
  r = test::runCli(f.command() + " --wobble");
  EXPECT_EQ(r.exitCode, 2);
  r = test::runCli("rigidity '" + (f.dir / "none.obj").string() + "' --rig '" + f.rig.string() + "' --pose '" + f.pose.string() +
                   "'");
  EXPECT_EQ(r.exitCode, 1);
  EXPECT_NE(r.output.find("none.obj"), std::string::npos) << r.output;
}

}  // namespace
}  // namespace posemls
