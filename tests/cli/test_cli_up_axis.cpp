// posemls-cli end to end on a Z-up, inside-out scan: info reports the orientation and the
// up axis, fit-rig fits along the detected up and prints the per-chain report.

#include <gtest/gtest.h>

#include <fstream>
#include <nlohmann/json.hpp>

#include "cli_runner.h"
#include "gltf_validator.h"
#include "hard_meshes.h"
#include "posemls/mesh/mesh_io.h"
#include "posemls/mesh/mesh_orientation.h"
#include "posemls/mesh/mesh_queries.h"
#include "posemls/rig/rig_io.h"

namespace posemls {
namespace {

std::string quoted(const std::filesystem::path& p) { return "'" + p.string() + "'"; }

const std::filesystem::path kBiped = test::sourceDir() / "rigs" / "biped.json";

/// The human turned Z-up and mirrored (so wound inside-out), written as OBJ.
std::filesystem::path zUpInsideOutHuman(const std::filesystem::path& dir) {
  const Mesh human = loadMesh(test::sharedMesh("human_man.obj"));
  const auto path = dir / "human_zup_inverted.obj";
  saveMesh(test::mirroredX(test::turnedUp(human, Eigen::Vector3f::UnitZ())), path);
  return path;
}

TEST(CliUpAxis, InfoReportsOrientationUpAxisAndWarnings) {
  const auto dir = test::scratchDir("cli_up_axis_info");
  const auto mesh = zUpInsideOutHuman(dir);
  const auto text = test::runCli("info " + quoted(mesh));
  ASSERT_EQ(text.exitCode, 0) << text.output;
  for (const char* said : {"orientation: inside-out", "up axis: +z", "warning: orientation inside-out"})
    EXPECT_NE(text.output.find(said), std::string::npos) << said << " in:\n" << text.output;
  const auto json = test::runCli("info --json " + quoted(mesh));
  ASSERT_EQ(json.exitCode, 0) << json.output;
  const auto doc = nlohmann::json::parse(json.output);
  EXPECT_EQ(doc["orientation"], "inside-out");
  EXPECT_EQ(doc["upAxis"], "+z");
  EXPECT_EQ(doc["orientationPieces"]["insideOut"], 1);
  EXPECT_FALSE(doc["warnings"].empty());
  // The human as it is: outward, +y, no warnings.
  const auto plain = test::runCli("info --json " + quoted(test::sharedMesh("human_man.obj")));
  const auto plainDoc = nlohmann::json::parse(plain.output);
  EXPECT_EQ(plainDoc["orientation"], "outward");
  EXPECT_EQ(plainDoc["upAxis"], "+y");
  EXPECT_TRUE(plainDoc["warnings"].empty());
}

TEST(CliUpAxis, FitRigAndNewProjectOnAZUpInsideOutScan) {
  const auto dir = test::scratchDir("cli_up_axis_fit");
  const auto mesh = zUpInsideOutHuman(dir);
  const auto rigPath = dir / "rig.json";
  const auto fit = test::runCli("fit-rig " + quoted(mesh) + " --template " + quoted(kBiped) + " -o " + quoted(rigPath));
  ASSERT_EQ(fit.exitCode, 0) << fit.output;
  for (const char* said : {"up (0.000, 0.000, 1.000) (detected)", "chains: 7 placed", " 0 failed"})
    EXPECT_NE(fit.output.find(said), std::string::npos) << said << " in:\n" << fit.output;
  const Rig rig = loadRig(rigPath);
  Mesh outward = loadMesh(mesh);
  orientOutward(outward);
  for (const RigHandle& h : rig.handles) EXPECT_GT(windingNumber(outward, h.tail.cast<double>()), 0.5) << h.name;
  EXPECT_GT(rig.handles[rig.find("head")].tail.z(), rig.handles[rig.find("foot.L")].tail.z());

  const auto given =
      test::runCli("fit-rig " + quoted(mesh) + " --template " + quoted(kBiped) + " --up +z -o " + quoted(dir / "given.json"));
  EXPECT_NE(given.output.find("up (0.000, 0.000, 1.000) (given)"), std::string::npos) << given.output;
  const auto bad =
      test::runCli("fit-rig " + quoted(mesh) + " --template " + quoted(kBiped) + " --up sideways -o " + quoted(dir / "bad.json"));
  EXPECT_NE(bad.exitCode, 0);
  EXPECT_NE(bad.output.find("option --up: expected auto, +x, -x, +y, -y, +z or -z, got 'sideways'"), std::string::npos)
      << bad.output;

  // new-project over the scan with the rig in the file's frame: +z detected, faces flipped,
  // the rig turned into the +Y-up working frame; a keyed bend exports as a +Y-up glTF.
  const auto project = dir / "scan.posemls";
  const auto made = test::runCli("new-project " + quoted(mesh) + " --rig " + quoted(rigPath) + " -o " + quoted(project));
  ASSERT_EQ(made.exitCode, 0) << made.output;
  EXPECT_NE(made.output.find("mesh up axis +z (detected); faces flipped"), std::string::npos) << made.output;
  const auto projectJson = nlohmann::json::parse(std::ifstream(project));
  EXPECT_EQ(projectJson["mesh"]["up"], "+z");
  EXPECT_EQ(projectJson["mesh"]["flipWinding"], true);
  for (const char* frame : {"0", "20"})
    ASSERT_EQ(test::runCli("key " + quoted(project) + " --handle shin.L --frame " + frame + " --rotate-deg " +
                           (frame[0] == '0' ? "0 0 0" : "60 0 0"))
                  .exitCode,
              0);
  const auto posed = dir / "posed.obj";
  ASSERT_EQ(test::runCli("sample " + quoted(project) + " --frame 20 -o " + quoted(posed)).exitCode, 0);
  const Mesh sampled = loadMesh(posed);
  const BoundingBox box = boundingBox(sampled.positions);
  EXPECT_GT(box.max.y() - box.min.y(), 2.0f * (box.max.z() - box.min.z())) << "sampled in the +Y-up working frame";
  const auto glb = dir / "scan.glb";
  const auto exported = test::runCli("export " + quoted(project) + " -o " + quoted(glb));
  ASSERT_EQ(exported.exitCode, 0) << exported.output;
  EXPECT_VALID_GLTF(glb);
  const auto explicitUp = test::runCli("new-project " + quoted(mesh) + " --rig " + quoted(rigPath) + " --up +y --flip no -o " +
                                       quoted(dir / "asis.posemls"));
  EXPECT_NE(explicitUp.output.find("mesh up axis +y (given)"), std::string::npos) << explicitUp.output;
  EXPECT_EQ(nlohmann::json::parse(std::ifstream(dir / "asis.posemls"))["mesh"]["flipWinding"], false);
  const auto badFlip = test::runCli("new-project " + quoted(mesh) + " --rig " + quoted(rigPath) + " --flip maybe -o " +
                                    quoted(dir / "bad.posemls"));
  EXPECT_NE(badFlip.exitCode, 0);
  EXPECT_NE(badFlip.output.find("option --flip: expected auto, yes or no, got 'maybe'"), std::string::npos) << badFlip.output;
}

}  // namespace
}  // namespace posemls
