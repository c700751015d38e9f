#pragma once
// Saving a project without losing another writer's edits: two `posemls-cli key` runs on one
// project, or the GUI's save after the CLI changed the file, must not silently drop one edit.

#include <filesystem>
#include <string>

#include "posemls/project/project.h"

namespace posemls {

/// saveProject, refusing a lost update: `readHash` is currentContentHash (atomic_file.h) of
/// the file taken before the project was read. If the file no longer has it, nothing is
/// written and ProjectError says "cannot write '<path>': the file changed on disk since it
/// was read (another program wrote it); nothing was written".
void saveProjectUnlessChanged(const Project& project, const std::filesystem::path& path, const std::string& readHash);

}  // namespace posemls
