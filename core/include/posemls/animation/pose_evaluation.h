#pragma once
// The pose path, the one sequence from a clip to deformed positions that every consumer
// calls (the window's view, previews and ghosts, bake, both export encodings,
// screenshots, every CLI verb):
//
//   evaluatePose(clip, rig, frame)   the clip's FK pose at a frame (sampleClip), then the
//                                    rig's IK chains solved on it with the clip's controls
//   deformPose(deformer, rig, pose)  FK to posed handles (poseRig), then the MLS deformation
//
// solvePose is evaluatePose for an FK pose that carries unkeyed edits (the window's pose
// between a drag and its key). The rig passed is the one posed, IK chains included; the
// deformer only has to hold its weights (Deformer::weightsHoldFor).
//
// IK controls are keyed in ordinary tracks (so key editing, the dope sheet, copy and
// paste and the clip JSON handle them unchanged), named after the chain:
// - "<chain>": translation = the target's offset from its rest position (in its space's
//   rest axes: world for a world-space target), rotation = the end bone's turn;
// - "<chain>.pole": translation = the pole point's offset (a pole handle is keyed as a handle);
// - "<chain>.blend": the x of the translation channel is the IK/FK blend (1 IK, 0 FK;
//   without keys, the chain's own `blend`).

#include <span>
#include <vector>

#include "posemls/animation/animation.h"
#include "posemls/mls/deformer.h"
#include "posemls/rig/ik.h"

namespace posemls {

/// Every chain's controls at `frame` (after wrapFrame), in Rig::ikChains order.
std::vector<IkControls> sampleIkControls(const Clip& clip, const Rig& rig, double frame);

/// `fk` (a pose of `rig`: the clip's FK pose at `frame`, perhaps with unkeyed edits on
/// top) with every IK chain solved by the clip's controls at `frame` (sampleIkControls).
Pose solvePose(const Clip& clip, const Rig& rig, double frame, Pose fk);

/// sampleClip, then solvePose: the pose to deform at `frame`.
Pose evaluatePose(const Clip& clip, const Rig& rig, double frame);

/// Deforms by a solved pose of `rig` into `out` (#V of the deformer's mesh): poseRig, then
/// Deformer::deform. Throws SolveError if the deformer's weights are not the rig's (other
/// handles, or another shape: recompute them) or the pose does not fit the rig.
void deformPose(const Deformer& deformer, const Rig& rig, const Pose& solved, std::span<Eigen::Vector3f> out);

/// evaluatePose then deformPose: the mesh at `frame` of `clip`. Deterministic.
void evaluateFrame(const Deformer& deformer, const Rig& rig, const Clip& clip, double frame, std::span<Eigen::Vector3f> out);

/// One-shot: deform `rest` by a solved `pose` of `rig` (builds a Deformer; for tests and scripts).
std::vector<Eigen::Vector3f> deformMesh(const Mesh& rest, const Rig& rig, const Pose& pose, const DeformOptions& options = {});

/// How far (radians) a baked bone may turn from the IK pose between its keys, and the most
/// frames between two of them.
inline constexpr float kBakeIkTolerance = 1e-4f;
inline constexpr std::size_t kBakeIkLongestGap = 240;

/// Bakes the IK of every chain into FK rotation keys of its three bones, evaluated at every
/// `frameStep`th whole frame from the clip's start (and its end) and keyed sparsely: linear
/// keys only where the rotation would otherwise stray more than kBakeIkTolerance from the
/// IK's (a chain whose target holds still gets a key every kBakeIkLongestGap frames, so a
/// long clip stays small); the bones' rotation keys in the clip's range are replaced. Sets
/// each chain's blend to 0 over the clip (one constant key), so the clip plays the same
/// without IK. Returns the number of keys written. Throws ProjectError unless frameStep >= 1
/// and the clip's range is finite.
std::size_t bakeIkToFk(Clip& clip, const Rig& rig, int frameStep = 1);

}  // namespace posemls
