// posemls-cli fit-rig end to end: the biped template into the human scan, and clear errors.

#include <gtest/gtest.h>

#include <fstream>

#include "cli_runner.h"
#include "posemls/mesh/mesh_io.h"
#include "posemls/mesh/mesh_queries.h"
#include "posemls/rig/rig_io.h"

namespace posemls {
namespace {

std::string quoted(const std::filesystem::path& p) {
  std::string out = "'";
  out += p.string();
  out += '\'';
  return out;
}

const std::filesystem::path kBiped = test::sourceDir() / "rigs" / "biped.json";

TEST(CliFitRig, FitsTheBipedIntoTheHuman) {
  const auto dir = test::scratchDir("cli_fit_rig");
  const auto out = dir / "human_rig.json";
  const auto human = test::sharedMesh("human_man.obj");
  const auto r = test::runCli("fit-rig " + quoted(human) + " --template " + quoted(kBiped) + " -o " + quoted(out));
  ASSERT_EQ(r.exitCode, 0) << r.output;
  for (const char* said : {"fitted template 'biped'", "scale ", "joints moved", "every joint inside", "wrote "})
    EXPECT_NE(r.output.find(said), std::string::npos) << said << " in:\n" << r.output;

  const Rig rig = loadRig(out);
  EXPECT_EQ(rig.name, "human_rig");
  EXPECT_EQ(rig.handles.size(), loadRig(kBiped).handles.size());
  const Mesh mesh = loadMesh(human);
  for (const RigHandle& h : rig.handles)
    for (const Eigen::Vector3f& p : {h.head, h.tail})
      EXPECT_GT(windingNumber(mesh, p.cast<double>()), 0.5) << h.name << " at " << p.transpose() << " is outside";
  // The rig deforms the mesh it was fitted to.
  const auto pose = dir / "wave.json";
  std::ofstream(pose)
      << R"({"format": "posemls-pose", "version": 1, "handles": {"forearm.L": {"rotation": [0, 0, 0.38, 0.92]}}})";
  const auto posed = dir / "posed.obj";
  const auto d =
      test::runCli("deform " + quoted(human) + " --rig " + quoted(out) + " --pose " + quoted(pose) + " -o " + quoted(posed));
  EXPECT_EQ(d.exitCode, 0) << d.output;
}

TEST(CliFitRig, OptionsNameAndOrientation) {
  const auto dir = test::scratchDir("cli_fit_rig_options");
  const auto out = dir / "r.json";
  const auto r = test::runCli("fit-rig " + quoted(test::sharedMesh("human_man.obj")) + " --template " + quoted(kBiped) +
                              " --orientation y-up --name adam -o " + quoted(out));
  ASSERT_EQ(r.exitCode, 0) << r.output;
  EXPECT_EQ(loadRig(out).name, "adam");
  const auto bad = test::runCli("fit-rig " + quoted(test::sharedMesh("human_man.obj")) + " --template " + quoted(kBiped) +
                                " --orientation sideways -o " + quoted(out));
  EXPECT_EQ(bad.exitCode, 2);
  EXPECT_NE(bad.output.find("option --orientation: expected auto or y-up, got 'sideways'"), std::string::npos) << bad.output;
  const auto missing = test::runCli("fit-rig " + quoted(test::sharedMesh("human_man.obj")) + " -o " + quoted(out));
  EXPECT_EQ(missing.exitCode, 2) << missing.output;
}

TEST(CliFitRig, ErrorsNameTheFile) {
  const auto dir = test::scratchDir("cli_fit_rig_errors");
  const auto out = dir / "r.json";
  const auto human = test::sharedMesh("human_man.obj");

  auto r =
      test::runCli("fit-rig " + quoted(human) + " --template " + quoted(dir / "no_such_template.json") + " -o " + quoted(out));
  EXPECT_EQ(r.exitCode, 1);
  EXPECT_NE(r.output.find("rig 'no_such_template.json': cannot open file"), std::string::npos) << r.output;

  std::ofstream(dir / "broken.json") << R"({"format": "posemls-rig", "version": 1, "handles": [
    {"name": "a", "type": "ellipsoid", "head": [0,0,0], "tail": [0,1,0], "radius": 0.1, "parent": "b"}]})";
  r = test::runCli("fit-rig " + quoted(human) + " --template " + quoted(dir / "broken.json") + " -o " + quoted(out));
  EXPECT_EQ(r.exitCode, 1);
  EXPECT_NE(r.output.find("rig 'broken.json': handle 0 'a': parent 'b' does not exist"), std::string::npos) << r.output;

  std::ofstream(dir / "bad.obj") << "v 0 0 0\nv 1 0 0\nf 1 2 7\n";
  r = test::runCli("fit-rig " + quoted(dir / "bad.obj") + " --template " + quoted(kBiped) + " -o " + quoted(out));
  EXPECT_EQ(r.exitCode, 1);
  EXPECT_NE(r.output.find("bad.obj"), std::string::npos) << r.output;

  std::ofstream(dir / "points.obj") << "v 0 0 0\nv 1 0 0\nv 0 1 0\n";
  r = test::runCli("fit-rig " + quoted(dir / "points.obj") + " --template " + quoted(kBiped) + " -o " + quoted(out));
  EXPECT_EQ(r.exitCode, 1);
  EXPECT_NE(r.output.find("mesh 'points.obj': has no triangles to fit a rig into"), std::string::npos) << r.output;
  EXPECT_FALSE(std::filesystem::exists(out)) << "nothing written on an error";
}

TEST(CliRigSettings, DeformTakesTheRigsSettingsUnlessTheCommandLineSaysOtherwise) {
  const auto dir = test::scratchDir("cli_rig_settings");
  const auto mesh = dir / "bar.obj";
  Mesh bar;
  for (int i = 0; i <= 8; ++i)
    for (int k = 0; k < 4; ++k) bar.positions.emplace_back(0.5f * float(i), float(k & 1), float(k >> 1));
  for (std::uint32_t i = 0; i < 8; ++i) {
    const std::uint32_t a = 4 * i, b = 4 * (i + 1);
    bar.triangles.push_back({a, b, a + 1});
    bar.triangles.push_back({b, b + 1, a + 1});
  }
  saveMesh(bar, mesh);
  const auto rig = dir / "bar.json";
  std::ofstream(rig) << R"({"format": "posemls-rig", "version": 1, "settings": {"alpha": 1, "distance": "topological"},
    "handles": [{"name": "a", "type": "ellipsoid", "head": [0,0,0], "tail": [2,0,0], "radius": 0.2, "parent": null},
                {"name": "b", "type": "ellipsoid", "head": [2,0,0], "tail": [4,0,0], "radius": 0.2, "parent": "a"}]})";
  const auto pose = dir / "p.json";
  std::ofstream(pose) << R"({"format": "posemls-pose", "version": 1, "handles": {"b": {"rotation": [0, 0, 0.38, 0.92]}}})";
  const std::string base =
      "deform " + quoted(mesh) + " --rig " + quoted(rig) + " --pose " + quoted(pose) + " -o " + quoted(dir / "o.obj");
  auto r = test::runCli(base);
  ASSERT_EQ(r.exitCode, 0) << r.output;
  // The rig sets alpha and distance; the falloff it leaves to the default (the surface one).
  EXPECT_NE(r.output.find("topological, surface falloff, alpha 1)"), std::string::npos) << r.output;
  r = test::runCli(base + " --alpha 3 --distance euclidean");
  ASSERT_EQ(r.exitCode, 0) << r.output;
  EXPECT_NE(r.output.find("euclidean, surface falloff, alpha 3)"), std::string::npos) << r.output;
}

}  // namespace
}  // namespace posemls
