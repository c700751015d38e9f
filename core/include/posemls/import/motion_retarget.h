#pragma once
// Motion capture onto a rig (issue 35): a capture's joints (BVH or a glTF skin: motion_capture.h) mapped onto the rig's
// bones by name (built-in tables for the common schemes, or a mapping file), the rest
// poses matched bone by bone (a T-pose capture drives an A-pose rig: each bone's rest
// direction), root motion scaled by the ratio of leg lengths, and a clip with a key per
// mapped bone and frame at the file's frame rate.

#include <map>
#include <string>
#include <vector>

#include "posemls/animation/animation.h"
#include "posemls/import/motion_capture.h"
#include "posemls/rig/rig.h"

namespace posemls {

struct MotionMapping {
  std::vector<std::pair<std::string, std::string>> pairs;  ///< (rig bone, capture joint), rig order
  std::vector<std::string> droppedJoints;                   ///< capture joints no bone takes (fingers, extra spine)
  std::vector<std::string> unmappedBones;                   ///< rig bones no joint drives (they follow their parent)
};

/// Maps `motion`'s joints onto `rig`'s bones: a bone named as a joint takes it; else the
/// built-in tables (the bundled templates' names against CMU's, Mixamo's `mixamorig:`,
/// `Spine1..3`, `LeftUpLeg`/`RightUpLeg`, `lShldr`-style names; a `prefix:` namespace is
/// ignored, case too). `given` (rig bone -> joint) replaces the tables for the bones it
/// names; it must name existing bones and joints (ProjectError otherwise).
MotionMapping mapMotion(const Rig& rig, const MotionCapture& motion, const std::map<std::string, std::string>& given = {});

/// The clip `name` of `motion` on `rig` through `mapping`: fps from the capture,
/// a rotation key per mapped bone and frame, and the root's translation (relative to the
/// first frame, turned to the rig's heading, scaled by the rig's leg length over the
/// capture's). Throws ProjectError when no bone is mapped.
Clip retargetMotion(const Rig& rig, const MotionCapture& motion, const MotionMapping& mapping, const std::string& name);

/// The mapping file: a JSON object {"rig bone": "capture joint", ...}. Throws ProjectError
/// naming the file.
std::map<std::string, std::string> loadMotionMap(const std::filesystem::path& path);

}  // namespace posemls
