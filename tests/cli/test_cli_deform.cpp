// posemls-cli deform end to end: real files in, a deformed mesh out, clear errors.

#include <gtest/gtest.h>

#include <fstream>

#include "bent_bar.h"
#include "cli_runner.h"
#include "posemls/mesh/mesh_io.h"
#include "test_meshes.h"

namespace posemls {
namespace {

using test::kBarRig;
using test::kBend;
const auto write = test::writeText;

struct Files {
  std::filesystem::path dir, mesh, rig, pose;
};

Files barFiles(const std::string& name) {
  Files f;
  f.dir = test::scratchDir(name);
  f.mesh = f.dir / "bar.obj", f.rig = f.dir / "bar.json", f.pose = f.dir / "bend.json";
  Mesh bar = test::barMesh(4.0f, 0.25f, 40);
  bar.positions.push_back({9, 9, 9});  // an unused vertex must survive
  saveMesh(bar, f.mesh);
  write(f.rig, kBarRig);
  write(f.pose, kBend);
  return f;
}

TEST(CliDeform, WritesTheDeformedMeshInTheInputOrder) {
  const Files f = barFiles("cli_deform");
  for (const char* mode : {"rigid", "rigid-fast", "similarity", "affine"}) {
    const auto out = f.dir / (std::string(mode) + ".ply");
    const auto r = test::runCli("deform '" + f.mesh.string() + "' --rig '" + f.rig.string() + "' --pose '" + f.pose.string() +
                                "' --mode " + mode + " -o '" + out.string() + "'");
    ASSERT_EQ(r.exitCode, 0) << r.output;
    const Mesh rest = loadMesh(f.mesh), posed = loadMesh(out);
    ASSERT_EQ(posed.positions.size(), rest.positions.size());
    ASSERT_EQ(posed.triangles, rest.triangles);
    // The far end swung up toward +y; the near end stayed.
    float farY = 0.0f, nearMotion = 0.0f;
    int far = 0, near = 0;
    for (std::size_t v = 0; v + 1 < rest.positions.size(); ++v) {
      if (rest.positions[v].x() > 3.9f) farY += posed.positions[v].y(), ++far;
      if (rest.positions[v].x() < 0.1f) nearMotion += (posed.positions[v] - rest.positions[v]).norm(), ++near;
    }
    EXPECT_GT(farY / float(far), 1.0f) << mode;
    EXPECT_LT(nearMotion / float(near), 0.2f) << mode;
  }
}

TEST(CliDeform, TopologicalDistanceAndAlphaOptions) {
  const Files f = barFiles("cli_deform_topo");
  const auto out = f.dir / "topo.obj";
  const auto r = test::runCli("deform '" + f.mesh.string() + "' --rig '" + f.rig.string() + "' --pose '" + f.pose.string() +
                              "' --distance topological --alpha 1 -o '" + out.string() + "'");
  ASSERT_EQ(r.exitCode, 0) << r.output;
  EXPECT_NE(r.output.find("topological"), std::string::npos);
  EXPECT_EQ(loadMesh(out).positions.size(), loadMesh(f.mesh).positions.size());
}

TEST(CliDeform, ErrorsNameTheFileAndHandle) {
  const Files f = barFiles("cli_deform_errors");
  const std::string base =
      "deform '" + f.mesh.string() + "' --pose '" + f.pose.string() + "' -o '" + (f.dir / "x.obj").string() + "'";

  std::string broken = kBarRig;
  broken.replace(broken.find("\"parent\": \"left\""), 16, "\"parent\": \"lft\"");
  write(f.dir / "broken.json", broken);
  auto r = test::runCli(base + " --rig '" + (f.dir / "broken.json").string() + "'");
  EXPECT_EQ(r.exitCode, 1);
  EXPECT_NE(r.output.find("rig 'broken.json': handle 1 'right': parent 'lft' does not exist"), std::string::npos) << r.output;

  write(f.dir / "badpose.json", R"({"format": "posemls-pose", "version": 1, "handles": {"elbow": {}}})");
  r = test::runCli("deform '" + f.mesh.string() + "' --rig '" + f.rig.string() + "' --pose '" +
                   (f.dir / "badpose.json").string() + "' -o '" + (f.dir / "x.obj").string() + "'");
  EXPECT_EQ(r.exitCode, 1);
  EXPECT_NE(r.output.find("pose 'badpose.json': handle 'elbow': not in the rig 'bar'"), std::string::npos) << r.output;

  r = test::runCli(base + " --rig '" + f.rig.string() + "' --mode wobbly");
  EXPECT_EQ(r.exitCode, 1);
  EXPECT_NE(r.output.find("unknown transform mode 'wobbly'"), std::string::npos) << r.output;

  r = test::runCli(base + " --rig '" + f.rig.string() + "' --alpha abc");
  EXPECT_EQ(r.exitCode, 2);
  EXPECT_NE(r.output.find("--alpha: 'abc' is not a finite number"), std::string::npos) << r.output;

  r = test::runCli("deform '" + f.mesh.string() + "' --pose x -o y.obj");
  EXPECT_EQ(r.exitCode, 2);
  EXPECT_NE(r.output.find("missing required option --rig"), std::string::npos) << r.output;

  EXPECT_FALSE(std::filesystem::exists(f.dir / "x.obj"));  // nothing written on failure
}

}  // namespace
}  // namespace posemls
