#pragma once
// Two-bone IK: an analytic solve of each chain of the rig with a pole, blended with the
// forward-kinematics pose. Applied to a Pose's local transforms before the rig is posed,
// so what follows (poseRig, the deformer, the exporters) sees an ordinary pose.

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <vector>

#include "posemls/rig/pose.h"
#include "posemls/rig/rig.h"

namespace posemls {

/// A chain's animated controls at one frame (what its tracks key), one per Rig::ikChains.
struct IkControls {
  Eigen::Vector3f targetOffset = Eigen::Vector3f::Zero();              ///< from the rest target, in its space's rest axes
  Eigen::Quaternionf targetRotation = Eigen::Quaternionf::Identity();  ///< turns the end bone, in its space
  Eigen::Vector3f poleOffset = Eigen::Vector3f::Zero();                ///< from the rest pole point (unused for a pole handle)
  float blend = 1.0f;                                                  ///< clamped to [0, 1]
};

/// Controls at rest for every chain (blend: each chain's own default).
std::vector<IkControls> restIkControls(const Rig& rig);

/// Checks the rig's chains: names (non-empty, unique, none equal to a handle's or to
/// another chain's pole or blend track), bones that exist and are parent and child in
/// order, no bone in two chains, bones of non-zero length, a target parent and pole handle
/// that exist and do not move with the chain, finite positions, blend in [0, 1], a pole
/// off the line from upper's pivot to end's. Throws RigError starting with `context` then
/// "ik chain 'NAME'". Called by validateRig.
void validateIkChains(const Rig& rig, const std::string& context);

/// Drops the chains that no longer fit the rig (after a handle was removed or
/// reparented); returns how many.
std::size_t pruneIkChains(Rig& rig);

/// A new chain ending at handle `end` (its parent is lower, its grandparent upper), named
/// "<end>.ik" (made unique), the target at end's pivot in world space, the pole point in
/// front of the middle joint (toward its bend, else +Z) at half the chain's length.
/// Throws RigError if `end` lacks a parent or grandparent, the bones have no length, or
/// one of them is already in a chain. With `posed` (the handles' global transforms, one
/// per handle) the target and pole are placed from the posed joints instead of the rest
/// ones, so that adding a chain to a posed character moves nothing.
IkChain makeIkChain(const Rig& rig, int end, const std::vector<Eigen::Affine3f>& posed = {});

/// The target's world position and rotation for `controls` given the pose's globals.
Eigen::Vector3f ikTargetPosition(const Rig& rig, const IkChain& chain, const IkControls& controls,
                                 const std::vector<Eigen::Affine3f>& globals);
Eigen::Quaternionf ikTargetRotation(const Rig& rig, const IkChain& chain, const IkControls& controls,
                                    const std::vector<Eigen::Affine3f>& globals);
/// The pole's world position: a pole handle's posed pivot, or the pole point.
Eigen::Vector3f ikPolePosition(const Rig& rig, const IkChain& chain, const IkControls& controls,
                               const std::vector<Eigen::Affine3f>& globals);
/// The offset (IkControls::targetOffset or poleOffset) that puts a target or pole point
/// whose space is handle `parent` (-1: world) and rest position `rest` at `world`.
Eigen::Vector3f ikOffsetFor(int parent, const Eigen::Vector3f& rest, const std::vector<Eigen::Affine3f>& globals,
                            const Eigen::Vector3f& world);

/// The two-bone solve in positions: with `root` the upper joint, `a` and `b` the bone
/// lengths, the middle joint bending toward `pole` in the plane through root, target and
/// pole (`fallbackBend` when the pole lies on the root-target line). An unreachable
/// target straightens the chain toward it; one too close bends it fully. Returns the
/// middle joint and the end joint.
std::pair<Eigen::Vector3f, Eigen::Vector3f> solveTwoBone(const Eigen::Vector3f& root, float a, float b,
                                                         const Eigen::Vector3f& target, const Eigen::Vector3f& pole,
                                                         const Eigen::Vector3f& fallbackBend);

/// Solves every chain of the rig in place on `pose` (a Pose of `rig`): each chain's upper
/// and lower rotations put the end joint on its target, the end bone turns with the
/// target's rotation, then each bone's rotation is slerped from FK to IK by the blend.
/// Chains are solved parents first, so a chain below another sees it solved. `controls`
/// has one entry per chain (missing entries: rest). Iterative. Throws SolveError if the
/// pose does not match the rig.
void solveIk(const Rig& rig, const std::vector<IkControls>& controls, Pose& pose);

}  // namespace posemls
