// posemls-cli import-motion PROJECT MOTION.(bvh|glb|gltf) [--clip NAME] [--map MAP.json]
// [--name CLIP] [--plant-feet]: a motion capture, or a glTF skin's animation, onto the
// project's rig as a new clip (core/import/motion_retarget.h), the feet planted with IK
// when asked (core/animation/foot_plant.h); the project saved in place, atomically, and
// the mapping printed after.

#include <iostream>

#include "commands.h"
#include "posemls/animation/foot_plant.h"
#include "posemls/import/motion_capture.h"
#include "posemls/import/motion_retarget.h"
#include "posemls/project/project.h"
#include "posemls/project/project_save.h"

namespace posemls::cli {

namespace {

void printList(const char* title, const std::vector<std::string>& names) {
  if (names.empty()) return;
  std::cout << "  " << title << ":";
  for (const auto& n : names) std::cout << " " << n;
  std::cout << "\n";
}

}  // namespace

int runImportMotion(Args& args) {
  const auto mapPath = args.option("--map");
  const auto clipName = args.option("--name");
  const auto animation = args.option("--clip");
  const bool plant = args.flag("--plant-feet");
  const std::string projectPath = args.positional("PROJECT");
  const std::string motionPath = args.positional("MOTION (a .bvh, .gltf or .glb file)");
  args.finish();
  Project project = loadProject(projectPath);
  if (project.rig.handles.empty()) throw UsageError("project '" + projectPath + "' has no rig to put the motion on");
  const MotionCapture motion = loadMotion(motionPath, animation.value_or(""));
  const MotionMapping mapping = mapMotion(project.rig, motion, mapPath ? loadMotionMap(*mapPath) : std::map<std::string, std::string>{});
  const std::string name = clipName.value_or(animation.value_or(std::filesystem::path(motionPath).stem().string()));
  for (const Clip& clip : project.clips)
    if (clip.name == name) throw UsageError("the project has a clip '" + name + "' already: give another with --name");
  Clip clip = retargetMotion(project.rig, motion, mapping, name);
  FootPlanting planting;
  if (plant) planting = plantFeet(clip, project.rig);
  project.clips.push_back(std::move(clip));
  project.activeClip = int(project.clips.size()) - 1;
  saveProject(project, projectPath);
  std::cout << "added clip '" << name << "' to " << projectPath << ": " << motion.frames << " frames at " << project.clips.back().fps
            << " fps, " << mapping.pairs.size() << " of " << project.rig.handles.size() << " bones mapped\n";
  for (const auto& [bone, joint] : mapping.pairs) std::cout << "  " << bone << " <- " << joint << "\n";
  printList("not mapped (they follow their parents)", mapping.unmappedBones);
  printList("joints dropped", mapping.droppedJoints);
  printList("IK chains added for the feet", planting.chainsAdded);
  for (const PlantedFoot& foot : planting.feet)
    std::cout << "  planted " << foot.chain << ": " << foot.contacts << " contacts, " << foot.plantedFrames << " frames held\n";
  return 0;
}

}  // namespace posemls::cli
