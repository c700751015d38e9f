// posemls-cli import-motion PROJECT MOTION.bvh [--map MAP.json] [--name CLIP]: a motion
// capture onto the project's rig as a new clip (core/import/motion_retarget.h), the
// mapping printed; the project saved in place, atomically.

#include <algorithm>
#include <iostream>

#include "commands.h"
#include "posemls/import/bvh.h"
#include "posemls/import/motion_retarget.h"
#include "posemls/project/project.h"
#include "posemls/project/project_save.h"

namespace posemls::cli {

int runImportMotion(Args& args) {
  const auto mapPath = args.option("--map");
  const auto clipName = args.option("--name");
  const std::string projectPath = args.positional("PROJECT");
  const std::string motionPath = args.positional("MOTION (a .bvh file)");
  args.finish();
  std::string ext = std::filesystem::path(motionPath).extension().string();
  std::transform(ext.begin(), ext.end(), ext.begin(), [](unsigned char c) { return char(std::tolower(c)); });
  if (ext != ".bvh") throw UsageError("MOTION: expected a .bvh file, got '" + motionPath + "'");
  Project project = loadProject(projectPath);
  if (project.rig.handles.empty()) throw UsageError("project '" + projectPath + "' has no rig to put the motion on");
  const BvhMotion motion = loadBvh(motionPath);
  const MotionMapping mapping = mapMotion(project.rig, motion, mapPath ? loadMotionMap(*mapPath) : std::map<std::string, std::string>{});
  const std::string name = clipName.value_or(std::filesystem::path(motionPath).stem().string());
  for (const Clip& clip : project.clips)
    if (clip.name == name) throw UsageError("the project has a clip '" + name + "' already: give another with --name");
  project.clips.push_back(retargetMotion(project.rig, motion, mapping, name));
  project.activeClip = int(project.clips.size()) - 1;
  saveProject(project, projectPath);
  const Clip& clip = project.clips.back();
  std::cout << "added clip '" << name << "' to " << projectPath << ": " << motion.frames << " frames at " << clip.fps << " fps, "
            << mapping.pairs.size() << " of " << project.rig.handles.size() << " bones mapped\n";
  for (const auto& [bone, joint] : mapping.pairs) std::cout << "  " << bone << " <- " << joint << "\n";
  if (!mapping.unmappedBones.empty()) {
    std::cout << "  not mapped (they follow their parents):";
    for (const auto& b : mapping.unmappedBones) std::cout << " " << b;
    std::cout << "\n";
  }
  if (!mapping.droppedJoints.empty()) {
    std::cout << "  joints dropped:";
    for (const auto& j : mapping.droppedJoints) std::cout << " " << j;
    std::cout << "\n";
  }
  return 0;
}

}  // namespace posemls::cli
