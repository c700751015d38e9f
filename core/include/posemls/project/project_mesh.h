#pragma once
// A project's mesh file on open: is it there, is it the file the project was made for,
// and pointing the project at another file when the user locates it.

#include <filesystem>
#include <string>

#include "posemls/project/project.h"

namespace posemls {

enum class ProjectMeshState {
  Builtin,  ///< the bundled figure: nothing to find
  Found,    ///< the file is there, with the content the project was saved with
  Missing,  ///< no file where the project says
  Changed,  ///< a file is there, but its content differs from when the project was saved
};

struct ProjectMeshCheck {
  ProjectMeshState state = ProjectMeshState::Found;
  std::filesystem::path resolved;  ///< where the file was looked for (absolute)
  std::string message;             ///< for the user: what happened, naming the file (empty when Found/Builtin)
};

/// Looks for the project's mesh (a relative path is resolved against `projectPath`'s folder)
/// and compares its content hash with the saved one. Never throws for a missing or changed
/// file; throws ProjectError if the file exists but cannot be read.
ProjectMeshCheck checkProjectMesh(const Project& project, const std::filesystem::path& projectPath);

/// Points `project` at `meshPath` (stored relative to `projectPath`'s folder), recording
/// the file's current content hash and `vertexCount`: the project now opens it without
/// complaint. Throws ProjectError if the file cannot be read.
void relinkProjectMesh(Project& project, const std::filesystem::path& projectPath, const std::filesystem::path& meshPath,
                       std::size_t vertexCount);

}  // namespace posemls
