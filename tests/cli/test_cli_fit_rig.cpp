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
  for (const char* said : {"fitted template 'biped'", "up (0.000, 1.000, 0.000)", "chains: 7 placed, 0 with warnings, 0 failed",
                           "neck           head   placed at the head", "thigh.L        leg    placed at the foot, left",
                           "shoulder.R     arm    placed at the hand, right", "wrote "})
    EXPECT_NE(r.output.find(said), std::string::npos) << said << " in:\n" << r.output;
  EXPECT_EQ(r.output.find("hint:"), std::string::npos) << r.output;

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

TEST(CliFitRig, OptionsUpMarkersAndName) {
  const auto dir = test::scratchDir("cli_fit_rig_options");
  const auto out = dir / "r.json";
  const auto human = quoted(test::sharedMesh("human_man.obj"));
  auto r = test::runCli("fit-rig " + human + " --template " + quoted(kBiped) + " --up +y --name adam -o " + quoted(out));
  ASSERT_EQ(r.exitCode, 0) << r.output;
  EXPECT_EQ(loadRig(out).name, "adam");
  EXPECT_NE(r.output.find("up (0.000, 1.000, 0.000) (given)"), std::string::npos) << r.output;
  const auto bad = test::runCli("fit-rig " + human + " --template " + quoted(kBiped) + " --up sideways -o " + quoted(out));
  EXPECT_EQ(bad.exitCode, 2);
  EXPECT_NE(bad.output.find("option --up: expected auto, +x, -x, +y, -y, +z or -z, got 'sideways'"), std::string::npos)
      << bad.output;
  const auto missing = test::runCli("fit-rig " + human + " -o " + quoted(out));
  EXPECT_EQ(missing.exitCode, 2) << missing.output;

  // A markers file: the left wrist put where the user clicked.
  const auto markers = dir / "markers.json";
  std::ofstream(markers) << R"({"format": "posemls-markers", "version": 1, "markers": {"wrist.L": [0.6, 1.43, -0.03]}})";
  r = test::runCli("fit-rig " + human + " --template " + quoted(kBiped) + " --markers " + quoted(markers) + " -o " + quoted(out));
  ASSERT_EQ(r.exitCode, 0) << r.output;
  EXPECT_NE(r.output.find("with 1 markers"), std::string::npos) << r.output;
  const Rig rig = loadRig(out);
  EXPECT_LT((rig.handles[std::size_t(rig.find("hand.L"))].head - Eigen::Vector3f(0.6f, 1.43f, -0.03f)).norm(), 0.03f);
  // A broken one: named, nothing written.
  std::filesystem::remove(out);
  std::ofstream(markers) << R"({"format": "posemls-markers", "version": 1, "markers": {"elbow.X": [0, 1, 0]}})";
  r = test::runCli("fit-rig " + human + " --template " + quoted(kBiped) + " --markers " + quoted(markers) + " -o " + quoted(out));
  EXPECT_EQ(r.exitCode, 1);
  EXPECT_NE(r.output.find("markers.json"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("elbow.X"), std::string::npos) << r.output;
  EXPECT_FALSE(std::filesystem::exists(out));
}

TEST(CliFitRig, TheQuadrupedOnTheShippedAnimalsSaysWhereEachChainWent) {
  // The horse and the camel nobody made for this project: every limb at an extremity of
  // its own role and side, the head forward, the hind legs behind the front ones.
  const auto dir = test::scratchDir("cli_fit_rig_animals");
  const auto quadruped = test::sourceDir() / "rigs" / "quadruped.json";
  for (const char* animal : {"horse_sumner.obj", "camel_sumner.obj"}) {
    SCOPED_TRACE(animal);
    const auto out = dir / (std::string(animal) + ".json");
    const auto r = test::runCli("fit-rig " + quoted(test::sharedMesh(animal)) + " --template " + quoted(quadruped) + " -o " + quoted(out));
    ASSERT_EQ(r.exitCode, 0) << r.output;
    for (const char* said : {"0 failed", "neck           head   placed", "at the head", "upper_arm.L    arm    placed",
                             "at the foot, left, front", "thigh.R        leg    placed", "at the foot, right"})
      EXPECT_NE(r.output.find(said), std::string::npos) << said << " in:\n" << r.output;
    const Rig rig = loadRig(out);
    const auto tailOf = [&](const char* name) { return rig.handles[std::size_t(rig.find(name))].tail; };
    EXPECT_GT(tailOf("head").z(), tailOf("chest").z()) << "the head is ahead (+Z)";
    EXPECT_GT(tailOf("hand.L").z(), tailOf("foot.L").z()) << "forelegs ahead of the hind legs";
    EXPECT_GT(tailOf("hand.L").x(), 0.0f) << "left is +X";
  }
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
