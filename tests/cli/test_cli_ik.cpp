// IK end to end: a rig file with a chain, target keys with `key`, `sample` and `export`
// agreeing with the core evaluation, `clip --bake-ik`, and bad input.

#include <gtest/gtest.h>

#include <fstream>

#include "cli_runner.h"
#include "gltf_playback.h"
#include "posemls/animation/pose_evaluation.h"
#include "posemls/mesh/mesh_io.h"
#include "posemls/project/project.h"
#include "posemls/rig/rig_io.h"

namespace posemls {
namespace {

std::string quoted(const std::filesystem::path& p) { return "'" + p.string() + "'"; }

TEST(CliIk, PlantedFootThroughKeySampleExportAndBake) {
  const auto dir = test::scratchDir("cli_ik");
  Rig rig = loadRig(test::sourceDir() / "rigs" / "figure.json");
  rig.ikChains.push_back(makeIkChain(rig, rig.find("foot.L")));
  saveRig(rig, dir / "rig.json");
  const auto project = dir / "walk.posemls";
  const auto run = [&](const std::string& args, int expected = 0) {
    const auto r = test::runCli(args);
    EXPECT_EQ(r.exitCode, expected) << args << "\n" << r.output;
    return r.output;
  };
  run("new-project figure --rig " + quoted(dir / "rig.json") + " -o " + quoted(project));
  run("clip " + quoted(project) + " --start 0 --end 10");
  run("key " + quoted(project) + " --handle spine --frame 0 --translate 0 0 0 --interpolation linear");
  run("key " + quoted(project) + " --handle spine --frame 10 --translate 0.03 -0.1 0.06 --interpolation linear");
  // The target keyed where it rests (an absolute position, world space) at both ends, and
  // a pole key and a blend key: the foot is planted.
  const Eigen::Vector3f at = rig.ikChains[0].target;
  const std::string atText = std::to_string(at.x()) + " " + std::to_string(at.y()) + " " + std::to_string(at.z());
  EXPECT_NE(run("key " + quoted(project) + " --handle foot.L.ik --frame 0 --at " + atText + " --blend 1").find("keyed IK"),
            std::string::npos);
  run("key " + quoted(project) + " --handle foot.L.ik --frame 10 --translate 0 0 0");
  run("key " + quoted(project) + " --handle foot.L.ik.pole --frame 0 --translate 0.05 0 0");
  const Project keyed = loadProject(project);
  ASSERT_EQ(keyed.clip().tracks.at("foot.L.ik").translation.size(), 2u);
  EXPECT_LT(keyed.clip().tracks.at("foot.L.ik").translation[0].value.norm(), 1e-6f);
  EXPECT_EQ(keyed.clip().tracks.at("foot.L.ik.blend").translation.at(0).value.x(), 1.0f);
  EXPECT_EQ(keyed.clip().tracks.at("foot.L.ik.pole").translation.at(0).value.x(), 0.05f);

  // sample == the core evaluation, with the foot's mesh planted.
  run("sample " + quoted(project) + " --frame 10 -o " + quoted(dir / "f10.obj"));
  run("sample " + quoted(project) + " --frame 0 -o " + quoted(dir / "f0.obj"));
  const Mesh mesh = loadProjectMesh(keyed, project);
  const Deformer deformer(mesh, keyed.rig.deformationHandles(), keyed.deformation);
  std::vector<Eigen::Vector3f> expected(mesh.vertexCount());
  evaluateFrame(deformer, keyed.rig, keyed.clip(), 10, expected);
  const Mesh f10 = loadMesh(dir / "f10.obj"), f0 = loadMesh(dir / "f0.obj");
  EXPECT_LT(test::maxDistance(f10.positions, expected), 1e-5);
  const Pose pose = evaluatePose(keyed.clip(), keyed.rig, 10);
  const int foot = keyed.rig.find("foot.L");
  EXPECT_LT((globalTransforms(keyed.rig, pose)[foot] * keyed.rig.handles[foot].head - at).norm(), 1e-5f);
  // The body sank with the hips (the ankle joint stayed, above).
  float bodyMove = 0.0f;
  for (std::size_t v = 0; v < mesh.vertexCount(); ++v)
    if (mesh.positions[v].y() > 1.0f) bodyMove = std::max(bodyMove, (f10.positions[v] - f0.positions[v]).norm());
  EXPECT_GT(bodyMove, 0.09f);

  // export (per-frame: exact at baked frames) agrees with sample at frame 10.
  run("export " + quoted(project) + " -o " + quoted(dir / "walk.glb") + " --targets per-frame --no-normals");
  const auto playback = test::loadMorphPlayback(test::loadGltfModel(dir / "walk.glb"));
  EXPECT_LT(test::maxDistance(playback.positionsAt(10.0 / keyed.clip().fps), f10.positions), 1e-4);

  // Bake IK to FK keys: the same shape, now from FK keys with the blend at 0.
  EXPECT_NE(run("clip " + quoted(project) + " --bake-ik").find("baked IK into"), std::string::npos);
  const Project baked = loadProject(project);
  EXPECT_EQ(baked.clip().tracks.at("thigh.L").rotation.size(), 11u);
  run("sample " + quoted(project) + " --frame 10 -o " + quoted(dir / "baked10.obj"));
  EXPECT_LT(test::maxDistance(loadMesh(dir / "baked10.obj").positions, f10.positions), 1e-4);

  // Bad input: usage errors (exit 2) and project errors (exit 1), the file untouched.
  EXPECT_NE(run("key " + quoted(project) + " --handle foot.L.ik --frame 0 --scale 2", 2).find("an IK target is keyed with"),
            std::string::npos);
  EXPECT_NE(run("key " + quoted(project) + " --handle spine --frame 0 --at 0 0 0", 2).find("--at and --blend"),
            std::string::npos);
  EXPECT_NE(
      run("key " + quoted(project) + " --handle foot.L.ik --frame 0 --blend 2", 2).find("--blend: expected a number in [0, 1]"),
      std::string::npos);
  EXPECT_NE(run("key " + quoted(project) + " --handle foot.R.ik --frame 0 --at 0 0 0", 1).find("nor an IK chain's target"),
            std::string::npos);
}

TEST(CliIk, ARigFileWithABadChainIsRefusedByName) {
  const auto dir = test::scratchDir("cli_ik_bad");
  Rig rig = loadRig(test::sourceDir() / "rigs" / "figure.json");
  rig.ikChains.push_back(makeIkChain(rig, rig.find("foot.L")));
  std::string text = rigToJsonText(rig);
  const std::string from = "\"lower\": \"shin.L\"";
  text.replace(text.find(from), from.size(), "\"lower\": \"shin.R\"");
  std::ofstream(dir / "bad.json") << text;
  const auto r = test::runCli("new-project figure --rig " + quoted(dir / "bad.json") + " -o " + quoted(dir / "x.posemls"));
  EXPECT_EQ(r.exitCode, 1) << r.output;
  EXPECT_NE(r.output.find("rig 'bad.json': ik chain 'foot.L.ik': 'shin.R' is not a child of 'thigh.L'"), std::string::npos)
      << r.output;
  EXPECT_FALSE(std::filesystem::exists(dir / "x.posemls"));
}

}  // namespace
}  // namespace posemls
