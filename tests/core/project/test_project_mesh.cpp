// A project's mesh on open: found, missing, changed, and relinked to a located file.

#include <gtest/gtest.h>

#include <fstream>

#include "posemls/mesh/mesh_io.h"
#include "posemls/project/project_mesh.h"
#include "posemls/rig/rig.h"
#include "test_meshes.h"
#include "test_paths.h"

namespace posemls {
namespace {

Project projectOver(const std::filesystem::path& dir) {
  saveMesh(test::barMesh(4.0f, 0.25f, 10), dir / "meshes" / "bar.obj");
  return newProject(dir / "meshes" / "bar.obj", Rig{}, dir / "shot.posemls");
}

TEST(ProjectMesh, FoundMissingAndChanged) {
  const auto dir = test::scratchDir("project_mesh_states");
  std::filesystem::create_directories(dir / "meshes");
  const Project project = projectOver(dir);
  EXPECT_EQ(checkProjectMesh(project, dir / "shot.posemls").state, ProjectMeshState::Found);

  saveMesh(test::barMesh(5.0f, 0.25f, 12), dir / "meshes" / "bar.obj");
  const auto changed = checkProjectMesh(project, dir / "shot.posemls");
  EXPECT_EQ(changed.state, ProjectMeshState::Changed);
  EXPECT_NE(changed.message.find("bar.obj"), std::string::npos) << changed.message;
  EXPECT_NE(changed.message.find("changed"), std::string::npos);

  std::filesystem::rename(dir / "meshes" / "bar.obj", dir / "bar_moved.obj");
  const auto missing = checkProjectMesh(project, dir / "shot.posemls");
  EXPECT_EQ(missing.state, ProjectMeshState::Missing);
  EXPECT_EQ(missing.resolved, (dir / "meshes" / "bar.obj").lexically_normal());
  EXPECT_NE(missing.message.find("not there"), std::string::npos) << missing.message;

  Project builtin;
  builtin.mesh.builtinFigure = true;
  EXPECT_EQ(checkProjectMesh(builtin, dir / "x.posemls").state, ProjectMeshState::Builtin);
}

TEST(ProjectMesh, RelinkingMakesTheProjectOpenTheLocatedFile) {
  const auto dir = test::scratchDir("project_mesh_relink");
  std::filesystem::create_directories(dir / "meshes");
  Project project = projectOver(dir);
  std::filesystem::create_directories(dir / "elsewhere");
  std::filesystem::rename(dir / "meshes" / "bar.obj", dir / "elsewhere" / "bar.obj");
  ASSERT_EQ(checkProjectMesh(project, dir / "shot.posemls").state, ProjectMeshState::Missing);
  const Mesh located = loadMesh(dir / "elsewhere" / "bar.obj");
  relinkProjectMesh(project, dir / "shot.posemls", dir / "elsewhere" / "bar.obj", located.vertexCount());
  EXPECT_EQ(project.mesh.path, "elsewhere/bar.obj");
  EXPECT_EQ(checkProjectMesh(project, dir / "shot.posemls").state, ProjectMeshState::Found);
  EXPECT_EQ(loadProjectMesh(project, dir / "shot.posemls").vertexCount(), located.vertexCount());
}

}  // namespace
}  // namespace posemls
