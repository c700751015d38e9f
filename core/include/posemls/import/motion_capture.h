#pragma once
// A motion to retarget, whatever file it came from (issue 35): a skeleton in its rest pose
// and, per frame, each joint's world rotation away from that rest and the root's position.
// A BVH capture (rest: every channel zero) and a glTF skin's animation (rest: the bind
// pose) both become one; motion_retarget.h puts it on a rig.

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <filesystem>
#include <string>
#include <vector>

#include "posemls/import/bvh.h"

namespace posemls {

struct CaptureJoint {
  std::string name;
  int parent = -1;                                  ///< index into MotionCapture::joints, -1 for the root
  Eigen::Vector3f rest = Eigen::Vector3f::Zero();   ///< world position in the rest pose
  bool endSite = false;                             ///< a bone's far end only (a BVH End Site): never mapped
};

struct MotionCapture {
  std::vector<CaptureJoint> joints;  ///< parents before children; joint 0 is the root
  std::size_t frames = 0;
  double fps = 30.0;
  std::vector<Eigen::Quaternionf> turns;       ///< frames x joints: world rotation from the rest pose
  std::vector<Eigen::Vector3f> rootPositions;  ///< per frame: joint 0's world position
  /// Where root motion is measured from: the bind pose's root (glTF: the same space as
  /// its frames), or the first frame's (BVH: its position channels have no rest).
  Eigen::Vector3f rootOrigin = Eigen::Vector3f::Zero();
  const Eigen::Quaternionf* turnsAt(std::size_t f) const { return turns.data() + f * joints.size(); }
};

/// The most frames x joints a motion may hold (a 10-minute 120 fps capture of 60 joints
/// has 4.3M).
inline constexpr double kMaxCaptureJointFrames = 5e7;

/// `motion` as a capture. Throws ProjectError starting with `label` if it holds more than
/// kMaxCaptureJointFrames.
MotionCapture captureOfBvh(const BvhMotion& motion, const std::string& label);

/// The names of the animations of a glTF / GLB file, in its order ("animation_<i>" for an
/// unnamed one). Throws ProjectError naming the file.
std::vector<std::string> gltfAnimationNames(const std::filesystem::path& path);

/// The motion in `path`: a .bvh capture, or an animation of a .gltf / .glb file's first
/// skin (`animation` names it; empty: the first), sampled at `fps` with the bind pose as
/// the rest. Throws ProjectError naming the file: not a BVH or glTF, `animation` given for
/// a BVH or not in the file, a glTF without a skin or an animation, and what loadBvh and
/// the glTF readers refuse.
MotionCapture loadMotion(const std::filesystem::path& path, const std::string& animation = {}, double fps = 30.0);

}  // namespace posemls
