// A BVH capture as a MotionCapture (every channel zero is its rest pose), and the one
// entry that reads a motion from either kind of file.

#include "posemls/import/motion_capture.h"

#include <algorithm>
#include <cctype>

#include "import/gltf_motion.h"
#include "posemls/animation/animation.h"
#include "posemls/base/errors.h"

namespace posemls {

MotionCapture captureOfBvh(const BvhMotion& motion, const std::string& label) {
  const std::size_t count = motion.joints.size();
  if (double(motion.frames) * double(count) > kMaxCaptureJointFrames)
    throw ProjectError(label + ": " + std::to_string(motion.frames) + " frames of " + std::to_string(count) + " joints: more than " +
                       std::to_string(std::size_t(kMaxCaptureJointFrames)) + " joint frames");
  MotionCapture capture;
  capture.frames = motion.frames;
  capture.fps = 1.0 / motion.frameTime;
  if (!(capture.fps >= kMinFps && capture.fps <= kMaxFps))
    throw ProjectError(label + ": Frame Time " + std::to_string(motion.frameTime) + " s is " + std::to_string(capture.fps) +
                       " fps, outside the " + std::to_string(kMinFps) + " to " + std::to_string(kMaxFps) + " a clip may have");
  for (const BvhJoint& j : motion.joints) {
    CaptureJoint c{j.name, j.parent, j.offset, j.endSite};
    if (j.parent >= 0) c.rest += capture.joints[std::size_t(j.parent)].rest;
    capture.joints.push_back(c);
  }
  capture.turns.resize(motion.frames * count);
  capture.rootPositions.resize(motion.frames);
  std::vector<Eigen::Matrix3f> world(count);
  for (std::size_t f = 0; f < motion.frames; ++f) {
    for (std::size_t j = 0; j < count; ++j) {
      const int parent = motion.joints[j].parent;
      world[j] = (parent >= 0 ? world[std::size_t(parent)] : Eigen::Matrix3f::Identity()) * bvhRotation(motion, j, f);
      capture.turns[f * count + j] = Eigen::Quaternionf(world[j]).normalized();
    }
    // The root's position channels are its place; its OFFSET only where it has none.
    capture.rootPositions[f] = bvhPosition(motion, 0, f);
  }
  capture.rootOrigin = capture.rootPositions.empty() ? Eigen::Vector3f::Zero() : capture.rootPositions[0];
  return capture;
}

MotionCapture loadMotion(const std::filesystem::path& path, const std::string& animation, double fps) {
  const std::string label = "motion '" + path.string() + "'";
  std::string ext = path.extension().string();
  std::transform(ext.begin(), ext.end(), ext.begin(), [](unsigned char c) { return char(std::tolower(c)); });
  if (ext == ".bvh") {
    if (!animation.empty()) throw ProjectError(label + ": a BVH file holds one motion: --clip names an animation of a glTF file");
    return captureOfBvh(loadBvh(path), label);
  }
  if (ext == ".gltf" || ext == ".glb") return import_detail::loadGltfMotion(path, animation, fps, label);
  throw ProjectError(label + ": expected a .bvh, .gltf or .glb file");
}

}  // namespace posemls
