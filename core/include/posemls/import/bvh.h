#pragma once
// BVH motion capture (the CMU database's and most mocap suites' format): the joint
// hierarchy with its offsets and channels, and the frames' channel values.

#include <Eigen/Core>
#include <filesystem>
#include <string>
#include <vector>

namespace posemls {

enum class BvhChannel { Xposition, Yposition, Zposition, Xrotation, Yrotation, Zrotation };

struct BvhJoint {
  std::string name;            ///< "End Site" joints are named "<parent> end"
  int parent = -1;             ///< index into BvhMotion::joints, -1 for the root
  Eigen::Vector3f offset = Eigen::Vector3f::Zero();  ///< from the parent, in the rest pose
  std::vector<BvhChannel> channels;  ///< in the file's order (rotations compose in it)
  std::size_t firstChannel = 0;      ///< where its values start in a frame
  bool endSite = false;
};

struct BvhMotion {
  std::vector<BvhJoint> joints;  ///< parents before children
  std::size_t frames = 0;
  double frameTime = 0.0;        ///< seconds, > 0
  std::size_t channelsPerFrame = 0;
  std::vector<float> values;     ///< frames x channelsPerFrame, rotations in degrees
  const float* frame(std::size_t f) const { return values.data() + f * channelsPerFrame; }
};

/// The deepest joint hierarchy a BVH file may have (a body is tens deep).
inline constexpr std::size_t kMaxBvhDepth = 1000;
/// The most frames x channels a BVH file may hold (a 10-minute 120 fps capture of 60 joints
/// has 13M).
inline constexpr std::size_t kMaxBvhValues = 200000000;

/// Reads a BVH file. Throws ProjectError naming the file and the line: not a BVH, a brace,
/// OFFSET or CHANNELS malformed, an unknown channel, a hierarchy deeper than kMaxBvhDepth,
/// a frame count or frame time that is not a positive number, more values than
/// kMaxBvhValues, a frame with too few or too many values, a value that is not finite.
BvhMotion loadBvh(const std::filesystem::path& path);

/// The joint's rotation in frame `f` (its rotation channels composed in the file's order:
/// "Zrotation Xrotation Yrotation" is Rz * Rx * Ry), and its position channels (zero
/// without them).
Eigen::Matrix3f bvhRotation(const BvhMotion& motion, std::size_t joint, std::size_t f);
Eigen::Vector3f bvhPosition(const BvhMotion& motion, std::size_t joint, std::size_t f);

}  // namespace posemls
