#pragma once
// Private to core/import: a glTF file's skinned scene as the rig and clip import read it.

#include <Eigen/Core>
#include <filesystem>
#include <functional>
#include <string>
#include <vector>

#include "mesh/gltf_model.h"
#include "posemls/animation/animation.h"
#include "posemls/rig/rig.h"

namespace posemls::import_detail {

struct SkinnedScene {
  const tinygltf::Model* model = nullptr;
  std::string context;                    ///< "mesh '<path>'": every message starts with it
  std::vector<detail::SceneNode> order;   ///< the scene's nodes, parents first
  std::vector<int> parent;                ///< per node: its parent node, -1 for a root or a node not in the scene
  std::vector<char> inScene;              ///< per node
  std::vector<int> joints;                ///< the skin's joint nodes, one per rig handle, in rig order
  std::vector<Eigen::Matrix4d> inverseBind;  ///< per joint
  Eigen::Matrix4d meshWorld = Eigen::Matrix4d::Identity();  ///< the skinned mesh node's world transform
  Eigen::Matrix4d frame = Eigen::Matrix4d::Identity();      ///< into the working frame
};

/// The glTF / GLB file at `path` parsed (gltf_skin.cpp); `context` starts its messages.
tinygltf::Model parseSkinnedFile(const std::filesystem::path& path, const std::string& context);

/// The scene, the first skin's joints and bind matrices, and the mesh node that uses it
/// (gltf_skin.cpp). Throws MeshIoError starting with `context`.
SkinnedScene skinnedScene(const tinygltf::Model& model, const std::string& context, const Eigen::Matrix3f& frame,
                          std::vector<std::string>& notes);

/// Called per frame of an animation with the frame, the last frame and every node's world transform.
using FrameVisitor = std::function<void(double frame, double endFrame, const std::vector<Eigen::Matrix4d>& world)>;

/// Samples animation `a` at `fps` from frame 0 to its end (kMaxImportedFrames at most),
/// calling `atFrame` for each. Returns false, with a line in `notes`, when no channel of
/// it moves the scene.
bool forEachAnimationFrame(const SkinnedScene& scene, std::size_t a, double fps, std::vector<std::string>& notes,
                           const FrameVisitor& atFrame);

/// The clips of every animation of the scene, sampled at `fps` into keys per frame of
/// `rig`'s handles (gltf_animation.cpp). `notes` gets what was skipped.
std::vector<Clip> sampleAnimations(const SkinnedScene& scene, const Rig& rig, double fps, std::vector<std::string>& notes);

}  // namespace posemls::import_detail
