#pragma once
// The clip side of Insert key (I) and auto-key: the clip with keys from a pose. The
// caller (the document or main window) has the rig, the pose and the selected handles,
// and routes the result through a ClipEditor so it is one undo step.

#include <QStringList>
#include <optional>

#include "posemls/animation/animation.h"
#include "posemls/rig/pose.h"
#include "posemls/rig/rig.h"

namespace posemls::ui {

/// `clip` with translation, rotation and scale keys at `frame` for the named handles,
/// their values from `pose` (a Pose of `rig`); empty `handles` keys every handle. Keys
/// already at `frame` are replaced and keep nothing of the old ones. Throws RigError for
/// a name the rig lacks, SolveError if the pose does not fit the rig, ProjectError on a
/// non-finite frame or value (as insertPoseKeys).
Clip clipWithPoseKeys(const Clip& clip, const Rig& rig, const Pose& pose, double frame, const QStringList& handles,
                      Interpolation interpolation = Interpolation::Bezier);

/// The names of the handles whose local transform differs (exactly) between `before`
/// and `after`, in rig order. Throws SolveError unless both poses fit the rig.
QStringList changedHandles(const Rig& rig, const Pose& before, const Pose& after);

/// Auto-key: `clip` with keys at `frame` for every handle that changed from `before` to
/// `after` (values from `after`), or nullopt when none changed. Throws as clipWithPoseKeys.
std::optional<Clip> autoKeyedClip(const Clip& clip, const Rig& rig, const Pose& before, const Pose& after,
                                  double frame, Interpolation interpolation = Interpolation::Bezier);

}  // namespace posemls::ui
