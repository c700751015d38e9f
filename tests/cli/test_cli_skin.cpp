// `posemls-cli new-project FILE.gltf --rig skin` end to end (issue 35) on the shared
// CesiumMan: the skin becomes the rig and the walk a clip; `sample --clip` poses it by
// MLS in the file's own vertex order and count; `export` bakes the clip into a glTF the
// Khronos validator passes.

#include <gtest/gtest.h>

#include <filesystem>

#include "cli_runner.h"
#include "gltf_validator.h"
#include "posemls/mesh/mesh_io.h"
#include "posemls/mesh/mesh_queries.h"
#include "posemls/project/project.h"
#include "test_paths.h"

namespace fs = std::filesystem;
using posemls::test::runCli;

namespace {

std::string quoted(const fs::path& p) { return "'" + p.string() + "'"; }

TEST(CliSkin, ARiggedGltfBecomesAProjectThatSamplesAndExportsItsWalk) {
  const fs::path source = posemls::test::sharedMesh("../anim/CesiumMan.gltf");
  if (!fs::exists(source)) GTEST_SKIP() << "needs " << source;
  const fs::path dir = posemls::test::scratchDir("cli_skin");
  const fs::path project = dir / "cesium.posemls";
  const auto made = runCli("new-project " + quoted(source) + " --rig skin -o " + quoted(project));
  ASSERT_EQ(made.exitCode, 0) << made.output;
  EXPECT_NE(made.output.find("rig 'Armature' from its skin: 19 bones"), std::string::npos) << made.output;
  EXPECT_NE(made.output.find("clip 'animation_0': frames 0 to 60 at 30 fps, 19 tracks"), std::string::npos) << made.output;
  const posemls::Project p = posemls::loadProject(project);
  EXPECT_EQ(p.rig.handles.size(), 19u);
  ASSERT_EQ(p.clips.size(), 1u);

  const auto sampled = runCli("sample " + quoted(project) + " --clip animation_0 --frame 15 -o " + quoted(dir / "f15.obj"));
  ASSERT_EQ(sampled.exitCode, 0) << sampled.output;
  const posemls::Mesh rest = posemls::loadMesh(source), posed = posemls::loadMesh(dir / "f15.obj");
  ASSERT_EQ(posed.vertexCount(), rest.vertexCount()) << "the file's own vertices, welded or not";
  EXPECT_EQ(posed.triangles, rest.triangles) << "in the file's order";
  float moved = 0.0f;
  for (std::size_t v = 0; v < rest.vertexCount(); ++v) moved = std::max(moved, (posed.positions[v] - rest.positions[v]).norm());
  EXPECT_GT(moved, 0.1f) << "the walk moves the limbs";
  const float height = posemls::boundingBox(rest.positions).max.y() - posemls::boundingBox(rest.positions).min.y();
  const posemls::BoundingBox box = posemls::boundingBox(posed.positions);
  EXPECT_NEAR(box.max.y() - box.min.y(), height, 0.1f * height) << "still a standing man";

  const auto unknown = runCli("sample " + quoted(project) + " --clip run --frame 15 -o " + quoted(dir / "x.obj"));
  EXPECT_NE(unknown.exitCode, 0);
  EXPECT_NE(unknown.output.find("no clip 'run' in the project (its clips: 'animation_0')"), std::string::npos) << unknown.output;

  const auto exported = runCli("export " + quoted(project) + " -o " + quoted(dir / "walk.glb"));
  ASSERT_EQ(exported.exitCode, 0) << exported.output;
  EXPECT_VALID_GLTF(dir / "walk.glb");

  const fs::path obj = dir / "tri.obj";
  posemls::Mesh triangle;
  triangle.positions = {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}};
  triangle.triangles = {{0, 1, 2}};
  posemls::saveMesh(triangle, obj);
  const auto notRigged = runCli("new-project " + quoted(obj) + " --rig skin -o " + quoted(dir / "tri.posemls"));
  EXPECT_NE(notRigged.exitCode, 0);
  EXPECT_NE(notRigged.output.find("a skin is read from a .gltf or .glb file"), std::string::npos) << notRigged.output;
  EXPECT_FALSE(fs::exists(dir / "tri.posemls")) << "nothing written";
}

}  // namespace
