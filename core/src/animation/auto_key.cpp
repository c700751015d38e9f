#include "posemls/animation/auto_key.h"

#include "posemls/base/errors.h"

namespace posemls {

namespace {

bool sameLocal(const LocalTransform& a, const LocalTransform& b) {
  return a.translation == b.translation && a.rotation.coeffs() == b.rotation.coeffs() && a.scale == b.scale;
}

void checkFits(const Rig& rig, const Pose& pose, const char* which) {
  if (pose.locals.size() != rig.handles.size())
    throw SolveError(std::string(which) + " pose has " + std::to_string(pose.locals.size()) + " transforms for a rig of " +
                     std::to_string(rig.handles.size()) + " handles");
}

}  // namespace

std::vector<std::string> changedHandles(const Rig& rig, const Pose& before, const Pose& after) {
  checkFits(rig, before, "the old");
  checkFits(rig, after, "the new");
  std::vector<std::string> out;
  for (std::size_t i = 0; i < rig.handles.size(); ++i)
    if (!sameLocal(before.locals[i], after.locals[i])) out.push_back(rig.handles[i].name);
  return out;
}

std::vector<std::string> autoKey(Clip& clip, const Rig& rig, const Pose& before, const Pose& after, double frame,
                                 Interpolation interpolation) {
  std::vector<std::string> changed = changedHandles(rig, before, after);
  if (!changed.empty()) insertPoseKeys(clip, rig, after, frame, changed, ChannelSet{}, interpolation);
  return changed;
}

}  // namespace posemls
