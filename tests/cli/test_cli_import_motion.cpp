// `posemls-cli import-motion` end to end (issue 35): the shared CMU walk onto a project of
// the shared human fitted with the human template: the mapping printed, the clip added at
// the file's 120 fps and saved, sampled by `sample --clip`; a bad mapping file, a clip
// name taken and a broken BVH refused with the project left as it was. Then the walk with
// --plant-feet on the biped template, exported as a skinned GLB and imported back from it
// (--clip) onto a fresh project: the same pose at the same time.

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>

#include "cli_runner.h"
#include "posemls/mesh/geometry.h"
#include "posemls/mesh/mesh_io.h"
#include "posemls/project/project.h"
#include "test_paths.h"

namespace fs = std::filesystem;
using posemls::test::runCli;

namespace {

std::string quoted(const fs::path& p) { return "'" + p.string() + "'"; }

std::string bytesOf(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  return {std::istreambuf_iterator<char>(in), {}};
}

TEST(CliImportMotion, TheCmuWalkBecomesAClipOfTheHumansProject) {
  const fs::path walk = posemls::test::sharedMesh("../anim/cmu_12_01_walk.bvh"), man = posemls::test::sharedMesh("human_man.obj");
  if (!fs::exists(walk) || !fs::exists(man)) GTEST_SKIP() << "needs the shared human and CMU walk";
  const fs::path dir = posemls::test::scratchDir("cli_import_motion");
  const fs::path rig = dir / "rig.json", project = dir / "man.posemls";
  ASSERT_EQ(runCli("fit-rig " + quoted(man) + " --template " + quoted(posemls::test::sourceDir() / "rigs" / "human.json") + " -o " +
                   quoted(rig))
                .exitCode,
            0);
  ASSERT_EQ(runCli("new-project " + quoted(man) + " --rig " + quoted(rig) + " -o " + quoted(project)).exitCode, 0);

  const auto imported = runCli("import-motion " + quoted(project) + " " + quoted(walk) + " --name walk");
  ASSERT_EQ(imported.exitCode, 0) << imported.output;
  EXPECT_NE(imported.output.find("added clip 'walk'"), std::string::npos) << imported.output;
  EXPECT_NE(imported.output.find("524 frames at 120 fps, 19 of 19 bones mapped"), std::string::npos) << imported.output;
  EXPECT_NE(imported.output.find("  thigh.L <- LeftUpLeg\n"), std::string::npos) << imported.output;
  EXPECT_NE(imported.output.find("joints dropped:"), std::string::npos) << imported.output;
  const posemls::Project p = posemls::loadProject(project);
  ASSERT_EQ(p.clips.size(), 2u);
  EXPECT_EQ(p.clips[1].name, "walk");
  EXPECT_EQ(p.activeClip, 1);
  EXPECT_NEAR(p.clips[1].fps, 120.0, 0.01);

  const auto sampled = runCli("sample " + quoted(project) + " --clip walk --frame 260 -o " + quoted(dir / "mid.obj"));
  ASSERT_EQ(sampled.exitCode, 0) << sampled.output;
  EXPECT_EQ(posemls::loadMesh(dir / "mid.obj").vertexCount(), posemls::loadMesh(man).vertexCount());

  const std::string saved = bytesOf(project);
  const auto again = runCli("import-motion " + quoted(project) + " " + quoted(walk) + " --name walk");
  EXPECT_NE(again.exitCode, 0);
  EXPECT_NE(again.output.find("has a clip 'walk' already"), std::string::npos) << again.output;
  std::ofstream(dir / "map.json") << R"({"wing.L": "LeftArm"})";
  const auto badMap = runCli("import-motion " + quoted(project) + " " + quoted(walk) + " --map " + quoted(dir / "map.json"));
  EXPECT_NE(badMap.exitCode, 0);
  EXPECT_NE(badMap.output.find("the mapping names bone 'wing.L', which the rig does not have"), std::string::npos) << badMap.output;
  std::ofstream(dir / "broken.bvh") << "HIERARCHY\nROOT a\n{\n";
  const auto broken = runCli("import-motion " + quoted(project) + " " + quoted(dir / "broken.bvh"));
  EXPECT_NE(broken.exitCode, 0);
  EXPECT_NE(broken.output.find("broken.bvh"), std::string::npos) << broken.output;
  EXPECT_EQ(bytesOf(project), saved) << "a refused import leaves the project as it was";
}

TEST(CliImportMotion, APlantedWalkGoesOutAsASkinAndComesBackAsTheSameMotion) {
  const fs::path walk = posemls::test::sharedMesh("../anim/cmu_12_01_walk.bvh"), man = posemls::test::sharedMesh("human_man.obj");
  if (!fs::exists(walk) || !fs::exists(man)) GTEST_SKIP() << "needs the shared human and CMU walk";
  const fs::path dir = posemls::test::scratchDir("cli_import_motion_gltf");
  const fs::path rig = dir / "rig.json", source = dir / "source.posemls", target = dir / "target.posemls";
  ASSERT_EQ(runCli("fit-rig " + quoted(man) + " --template " + quoted(posemls::test::sourceDir() / "rigs" / "biped.json") + " -o " +
                   quoted(rig))
                .exitCode,
            0);
  for (const fs::path& p : {source, target})
    ASSERT_EQ(runCli("new-project " + quoted(man) + " --rig " + quoted(rig) + " -o " + quoted(p)).exitCode, 0);
  const auto planted = runCli("import-motion " + quoted(source) + " " + quoted(walk) + " --name walk --plant-feet");
  ASSERT_EQ(planted.exitCode, 0) << planted.output;
  EXPECT_NE(planted.output.find("IK chains added for the feet: foot.L.ik foot.R.ik"), std::string::npos) << planted.output;
  EXPECT_NE(planted.output.find("planted foot.L.ik: "), std::string::npos) << planted.output;
  EXPECT_EQ(posemls::loadProject(source).rig.ikChains.size(), 2u);

  const auto exported = runCli("export " + quoted(source) + " --skin -o " + quoted(dir / "walk.glb"));
  ASSERT_EQ(exported.exitCode, 0) << exported.output;
  const auto wrongClip = runCli("import-motion " + quoted(target) + " " + quoted(dir / "walk.glb") + " --clip run");
  EXPECT_NE(wrongClip.exitCode, 0);
  EXPECT_NE(wrongClip.output.find("no animation 'run'"), std::string::npos) << wrongClip.output;
  const auto back = runCli("import-motion " + quoted(target) + " " + quoted(dir / "walk.glb") + " --clip walk");
  ASSERT_EQ(back.exitCode, 0) << back.output;
  EXPECT_NE(back.output.find("added clip 'walk'"), std::string::npos) << back.output;
  EXPECT_NE(back.output.find("19 of 19 bones mapped"), std::string::npos) << "the skin's joints are the rig's bones" << back.output;
  const auto bvhClip = runCli("import-motion " + quoted(target) + " " + quoted(walk) + " --clip walk --name other");
  EXPECT_NE(bvhClip.exitCode, 0);
  EXPECT_NE(bvhClip.output.find("a BVH file holds one motion"), std::string::npos) << bvhClip.output;

  // The same time of both clips (120 and 30 fps): the same mesh, to 1% of its diagonal.
  ASSERT_EQ(runCli("sample " + quoted(source) + " --clip walk --time 1.5 -o " + quoted(dir / "source.obj")).exitCode, 0);
  ASSERT_EQ(runCli("sample " + quoted(target) + " --clip walk --time 1.5 -o " + quoted(dir / "target.obj")).exitCode, 0);
  const posemls::Mesh a = posemls::loadMesh(dir / "source.obj"), b = posemls::loadMesh(dir / "target.obj");
  ASSERT_EQ(a.vertexCount(), b.vertexCount());
  double sum = 0.0;
  for (std::size_t v = 0; v < a.vertexCount(); ++v) sum += (a.positions[v] - b.positions[v]).norm();
  EXPECT_LT(sum / double(a.vertexCount()), 0.01 * posemls::boundingBox(a.positions).diagonal());
}

}  // namespace
