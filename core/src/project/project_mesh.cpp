#include "posemls/project/project_mesh.h"

namespace posemls {

namespace {

std::filesystem::path projectFolder(const std::filesystem::path& projectPath) {
  return std::filesystem::absolute(projectPath).parent_path();
}

}  // namespace

ProjectMeshCheck checkProjectMesh(const Project& project, const std::filesystem::path& projectPath) {
  ProjectMeshCheck check;
  if (project.mesh.builtinFigure) {
    check.state = ProjectMeshState::Builtin;
    return check;
  }
  check.resolved = project.mesh.path;
  if (check.resolved.is_relative()) check.resolved = projectFolder(projectPath) / check.resolved;
  check.resolved = check.resolved.lexically_normal();
  const std::string project_ = "project '" + projectPath.filename().string() + "'";
  if (!std::filesystem::exists(check.resolved)) {
    check.state = ProjectMeshState::Missing;
    check.message = project_ + " uses the mesh '" + project.mesh.path + "', which is not there any more (looked for " +
                    check.resolved.string() + "). It may have been moved or renamed.";
    return check;
  }
  if (!project.mesh.contentHash.empty() && fileContentHash(check.resolved) != project.mesh.contentHash) {
    check.state = ProjectMeshState::Changed;
    check.message = project_ + " was made for a different version of the mesh '" + project.mesh.path +
                    "': the file changed since the project was saved" +
                    (project.mesh.vertexCount ? " (it had " + std::to_string(project.mesh.vertexCount) + " vertices)" : "") +
                    ". The rig and the animation still apply, but the character may not look as it did.";
  }
  return check;
}

void relinkProjectMesh(Project& project, const std::filesystem::path& projectPath, const std::filesystem::path& meshPath,
                       std::size_t vertexCount) {
  project.mesh.builtinFigure = false;
  project.mesh.path = std::filesystem::absolute(meshPath).lexically_relative(projectFolder(projectPath)).generic_string();
  if (project.mesh.path.empty()) project.mesh.path = std::filesystem::absolute(meshPath).generic_string();
  project.mesh.contentHash = fileContentHash(meshPath);
  project.mesh.vertexCount = vertexCount;
}

}  // namespace posemls
