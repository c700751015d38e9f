#pragma once
// The one pose evaluation every consumer calls (bake, export, the CLI, the GUI): the
// clip's FK pose at a frame, then the rig's IK chains solved on it with the controls
// the clip keys.
//
// IK controls are keyed in ordinary tracks (so key editing, the dope sheet, copy and
// paste and the clip JSON handle them unchanged), named after the chain:
// - "<chain>": translation = the target's offset from its rest position (in its space's
//   rest axes: world for a world-space target), rotation = the end bone's turn;
// - "<chain>.pole": translation = the pole point's offset (a pole handle is keyed as a handle);
// - "<chain>.blend": the x of the translation channel is the IK/FK blend (1 IK, 0 FK;
//   without keys, the chain's own `blend`).

#include <vector>

#include "posemls/animation/animation.h"
#include "posemls/rig/ik.h"

namespace posemls {

/// Every chain's controls at `frame` (after wrapFrame), in Rig::ikChains order.
std::vector<IkControls> sampleIkControls(const Clip& clip, const Rig& rig, double frame);

/// sampleClip, then solveIk with sampleIkControls: the pose to deform at `frame`.
Pose evaluatePose(const Clip& clip, const Rig& rig, double frame);

/// Bakes the IK of every chain into FK rotation keys of its three bones at every
/// `frameStep`th whole frame from the clip's start (and its end), linear, and sets each
/// chain's blend to 0 over the clip (one constant key), so the clip plays the same without
/// IK. Returns the number of keys written. Throws ProjectError unless frameStep >= 1 and
/// the clip's range is finite.
std::size_t bakeIkToFk(Clip& clip, const Rig& rig, int frameStep = 1);

}  // namespace posemls
