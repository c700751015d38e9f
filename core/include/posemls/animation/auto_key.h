#pragma once
// Auto keying: a committed pose change keys the handles it changed at the current frame
// (as Blender with the record button down). The one implementation: the window's document
// calls it on every pose commit.

#include <string>
#include <vector>

#include "posemls/animation/animation.h"
#include "posemls/rig/pose.h"
#include "posemls/rig/rig.h"

namespace posemls {

/// The names of the handles whose local transform differs (exactly) between `before` and
/// `after`, in rig order. Throws SolveError unless both poses fit the rig.
std::vector<std::string> changedHandles(const Rig& rig, const Pose& before, const Pose& after);

/// Keys at `frame` every handle that changed from `before` to `after`, with the values of
/// `after` (insertPoseKeys: all three channels, replacing keys at that frame). Returns the
/// handles keyed (none: the clip is unchanged). Throws as changedHandles and insertPoseKeys.
std::vector<std::string> autoKey(Clip& clip, const Rig& rig, const Pose& before, const Pose& after, double frame,
                                 Interpolation interpolation = Interpolation::Bezier);

}  // namespace posemls
