#include "timeline/timeline_keying.h"

#include <string>
#include <vector>

#include "posemls/base/errors.h"

namespace posemls::ui {

namespace {

bool sameLocal(const LocalTransform& a, const LocalTransform& b) {
  return a.translation == b.translation && a.rotation.coeffs() == b.rotation.coeffs() && a.scale == b.scale;
}

void checkFits(const Rig& rig, const Pose& pose, const char* which) {
  if (pose.locals.size() != rig.handles.size())
    throw SolveError(std::string(which) + " pose has " + std::to_string(pose.locals.size()) +
                     " transforms for a rig of " + std::to_string(rig.handles.size()) + " handles");
}

}  // namespace

Clip clipWithPoseKeys(const Clip& clip, const Rig& rig, const Pose& pose, double frame, const QStringList& handles,
                      Interpolation interpolation) {
  std::vector<std::string> names;
  names.reserve(static_cast<std::size_t>(handles.size()));
  for (const QString& name : handles) names.push_back(name.toStdString());
  Clip out = clip;
  insertPoseKeys(out, rig, pose, frame, names, ChannelSet{}, interpolation);
  return out;
}

QStringList changedHandles(const Rig& rig, const Pose& before, const Pose& after) {
  checkFits(rig, before, "the old");
  checkFits(rig, after, "the new");
  QStringList out;
  for (std::size_t i = 0; i < rig.handles.size(); ++i)
    if (!sameLocal(before.locals[i], after.locals[i])) out << QString::fromStdString(rig.handles[i].name);
  return out;
}

std::optional<Clip> autoKeyedClip(const Clip& clip, const Rig& rig, const Pose& before, const Pose& after,
                                  double frame, Interpolation interpolation) {
  const QStringList changed = changedHandles(rig, before, after);
  if (changed.isEmpty()) return std::nullopt;
  return clipWithPoseKeys(clip, rig, after, frame, changed, interpolation);
}

}  // namespace posemls::ui
