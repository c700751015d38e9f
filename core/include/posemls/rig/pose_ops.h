#pragma once
// Whole-pose operations: reset, copy and paste by handle name, left-right mirroring, blending.
//
// Selections are handle names (as the GUI and the clip tracks use). Left/right
// counterparts come from the rig: mirrorOf(), mirroredName() and Rig::symmetry (rig.h).
// Functions taking a rig and a pose throw SolveError if the pose does not have one
// transform per handle, and RigError ("handle 'elbow': not in the rig 'arm'") for a
// selected name the rig lacks.

#include <Eigen/Core>
#include <map>
#include <optional>
#include <string>
#include <vector>

#include "posemls/rig/pose.h"
#include "posemls/rig/rig.h"

namespace posemls {

/// Local transforms copied out of a pose, by handle name.
struct PoseClipboard {
  std::map<std::string, LocalTransform> transforms;

  bool empty() const { return transforms.empty(); }
};

/// How pastePose applies a clipboard.
struct PasteOptions {
  /// Paste only onto these handles (after flipping names); empty pastes onto every handle
  /// the clipboard names.
  std::vector<std::string> only;
  /// Paste mirrored ("paste flipped"): each transform goes to the counterpart of the handle
  /// it was copied from (mirrorOf() in rig.h; by mirroredName() for a name the rig lacks; a
  /// handle without one takes its own), reflected across the symmetry plane.
  bool flipped = false;
  /// The symmetry plane's normal (unit length not required); unset: the rig's.
  std::optional<Eigen::Vector3f> planeNormal;
};

/// How mirrorPose mirrors.
struct MirrorOptions {
  /// Mirror only these handles and their counterparts (each pair swaps); empty mirrors all.
  std::vector<std::string> only;
  /// The symmetry plane's normal (unit length not required); unset: the rig's
  /// (Rig::symmetry, x = 0 by default). The plane's offset does not matter: local
  /// transforms are relative to the rest pose, which the rig keeps symmetric.
  std::optional<Eigen::Vector3f> planeNormal;
};

/// Sets every local transform of `pose` to identity (the rest pose).
void resetPose(Pose& pose);

/// Sets the named handles' local transforms to identity; others are unchanged.
void resetHandles(Pose& pose, const Rig& rig, const std::vector<std::string>& handles);

/// Copies the named handles' transforms (`handles` empty: every handle).
PoseClipboard copyPose(const Rig& rig, const Pose& pose, const std::vector<std::string>& handles = {});

/// Pastes a clipboard onto `pose` by handle name; names the rig lacks are skipped. Returns
/// the number of handles written.
std::size_t pastePose(const PoseClipboard& clipboard, const Rig& rig, Pose& pose, const PasteOptions& options = {});

/// A local transform reflected across the plane through the origin with normal `n` (M =
/// I - 2 n n^T): translation M t, rotation M R M, whose quaternion keeps w and maps the
/// vector part v to 2 (v.n) n - v (for x: (x, y, z, w) -> (x, -y, -z, w)), scale unchanged
/// (along and across the mirrored bone). Exact for n on a coordinate axis. Throws RigError
/// if n has zero length or is not finite.
LocalTransform mirrorTransform(const LocalTransform& local, const Eigen::Vector3f& n = Eigen::Vector3f::UnitX());

/// The pose mirrored left to right: each handle takes the mirrored transform of its
/// counterpart (mirrorOf() in rig.h: an explicit `mirror`, else the name with its side
/// suffix flipped, see mirroredName()); a handle without one is mirrored onto itself.
/// Assumes the rest rig is symmetric about the plane. Mirroring twice gives the pose back.
Pose mirrorPose(const Rig& rig, const Pose& pose, const MirrorOptions& options = {});

/// Blends two local transforms: lerp translation and scale, slerp rotation the short way.
/// t is clamped to [0, 1]; t = 0 gives `a` and t = 1 gives `b` exactly.
LocalTransform blendTransforms(const LocalTransform& a, const LocalTransform& b, float t);

/// Blends two poses handle by handle (blendTransforms). Throws SolveError if their sizes differ.
Pose blendPoses(const Pose& a, const Pose& b, float t);

}  // namespace posemls
