// A glTF skin's animation as a motion to retarget: the skin's joints the capture's
// skeleton, the bind pose its rest, and per frame each joint's skinning transform
// (world x inverse bind) as its turn from that rest. A joint without a child joint has no
// direction in the file (no End Site as in BVH): the retarget turns its bone as its parent.

#include "import/gltf_motion.h"

#include <Eigen/SVD>
#include <algorithm>

#include "import/gltf_scene.h"
#include "posemls/base/errors.h"
#include "posemls/base/input_file.h"

namespace posemls {

namespace {

/// The rotation nearest a linear map (its polar factor): the skinning matrix may scale.
Eigen::Quaternionf rotationOf(const Eigen::Matrix3d& m) {
  const Eigen::JacobiSVD<Eigen::Matrix3d> svd(m, Eigen::ComputeFullU | Eigen::ComputeFullV);
  Eigen::Matrix3d u = svd.matrixU();
  if ((u * svd.matrixV().transpose()).determinant() < 0.0) u.col(2) = -u.col(2);
  return Eigen::Quaternionf((u * svd.matrixV().transpose()).cast<float>()).normalized();
}

std::string animationName(const tinygltf::Model& model, std::size_t a) {
  return model.animations[a].name.empty() ? "animation_" + std::to_string(a) : model.animations[a].name;
}

}  // namespace

std::vector<std::string> gltfAnimationNames(const std::filesystem::path& path) {
  const std::string label = "motion '" + path.string() + "'";
  return withErrorType<ProjectError>([&] {
    const tinygltf::Model model = import_detail::parseSkinnedFile(path, label);
    std::vector<std::string> names;
    for (std::size_t a = 0; a < model.animations.size(); ++a) names.push_back(animationName(model, a));
    return names;
  });
}

namespace import_detail {

MotionCapture loadGltfMotion(const std::filesystem::path& path, const std::string& animation, double fps, const std::string& label) {
  if (!(fps > 0.0) || !std::isfinite(fps)) throw ProjectError(label + ": the motion's fps must be > 0");
  return withErrorType<ProjectError>([&] {
    const tinygltf::Model model = parseSkinnedFile(path, label);
    std::vector<std::string> notes;
    const SkinnedScene scene = skinnedScene(model, label, Eigen::Matrix3f::Identity(), notes);
    if (model.animations.empty()) throw ProjectError(label + ": no animation to import");
    std::size_t chosen = 0;
    if (!animation.empty()) {
      std::string names;
      for (chosen = 0; chosen < model.animations.size() && animationName(model, chosen) != animation; ++chosen)
        names += (names.empty() ? "" : ", ") + animationName(model, chosen);
      if (chosen == model.animations.size()) throw ProjectError(label + ": no animation '" + animation + "' (it has " + names + ")");
    }
    // The skin's joints parents first, each under its nearest ancestor joint.
    std::vector<std::size_t> rank(model.nodes.size(), 0);
    for (std::size_t k = 0; k < scene.order.size(); ++k) rank[std::size_t(scene.order[k].node)] = k;
    std::vector<std::size_t> skinIndex(scene.joints.size());
    for (std::size_t j = 0; j < skinIndex.size(); ++j) skinIndex[j] = j;
    std::sort(skinIndex.begin(), skinIndex.end(),
              [&](std::size_t a, std::size_t b) { return rank[std::size_t(scene.joints[a])] < rank[std::size_t(scene.joints[b])]; });
    std::vector<int> captureOfNode(model.nodes.size(), -1);
    MotionCapture capture;
    capture.fps = fps;
    std::vector<Eigen::Matrix4d> skinning;  // per joint: IBM_j M^-1
    for (const std::size_t j : skinIndex) {
      const int node = scene.joints[j];
      CaptureJoint c;
      c.name = model.nodes[std::size_t(node)].name.empty() ? "joint_" + std::to_string(node) : model.nodes[std::size_t(node)].name;
      for (int p = scene.parent[std::size_t(node)]; p >= 0 && c.parent < 0; p = scene.parent[std::size_t(p)]) c.parent = captureOfNode[std::size_t(p)];
      const Eigen::Matrix4d bind = scene.meshWorld * scene.inverseBind[j].inverse();
      c.rest = bind.block<3, 1>(0, 3).cast<float>();
      captureOfNode[std::size_t(node)] = int(capture.joints.size());
      capture.joints.push_back(c);
      skinning.push_back(scene.inverseBind[j] * scene.meshWorld.inverse());
    }
    std::vector<int> jointNode(capture.joints.size());
    for (std::size_t k = 0; k < skinIndex.size(); ++k) jointNode[k] = scene.joints[skinIndex[k]];
    const std::size_t count = capture.joints.size();
    capture.rootOrigin = capture.joints[0].rest;
    forEachAnimationFrame(scene, chosen, fps, notes, [&](double, double endFrame, const std::vector<Eigen::Matrix4d>& world) {
      if (capture.turns.empty()) {
        if ((endFrame + 1.0) * double(count) > kMaxCaptureJointFrames)
          throw ProjectError(label + ": " + std::to_string(std::size_t(endFrame + 1.0)) + " frames of " + std::to_string(count) +
                             " joints: more than " + std::to_string(std::size_t(kMaxCaptureJointFrames)) + " joint frames");
        capture.turns.reserve(std::size_t(endFrame + 1.0) * count);
      }
      for (std::size_t k = 0; k < count; ++k)
        capture.turns.push_back(rotationOf((world[std::size_t(jointNode[k])] * skinning[k]).topLeftCorner<3, 3>()));
      capture.rootPositions.push_back(world[std::size_t(jointNode[0])].block<3, 1>(0, 3).cast<float>());
      ++capture.frames;
    });
    if (capture.frames == 0) throw ProjectError(label + ": animation '" + animationName(model, chosen) + "' moves no joint of the skin");
    return capture;
  });
}

}  // namespace import_detail

}  // namespace posemls
