#pragma once
// Plays a skinned glTF animation back as a viewer does: the joints' TRS channels sampled
// (LINEAR; rotations by slerp) at time t, the joints' world matrices from the node
// hierarchy, the morph targets added in rest space, then
//   position = sum_n weight_n * (world(joint_n) * inverseBind(joint_n)) * (base + morph).
// Built on gltf_playback.h (accessors, morph weights).

#include <Eigen/Geometry>
#include <map>

#include "gltf_playback.h"

namespace posemls::test {

/// Integer accessor elements (JOINTS_n: unsigned byte or short) as unsigned ints.
inline std::vector<std::uint32_t> readJoints(const tinygltf::Model& model, int index) {
  const auto& accessor = model.accessors.at(std::size_t(index));
  const auto& view = model.bufferViews.at(std::size_t(accessor.bufferView));
  const unsigned char* bytes = model.buffers.at(std::size_t(view.buffer)).data.data() + view.byteOffset + accessor.byteOffset;
  const bool shorts = accessor.componentType == TINYGLTF_COMPONENT_TYPE_UNSIGNED_SHORT;
  if (!shorts && accessor.componentType != TINYGLTF_COMPONENT_TYPE_UNSIGNED_BYTE) throw std::runtime_error("bad JOINTS type");
  std::vector<std::uint32_t> out(accessor.count * 4);
  for (std::size_t i = 0; i < out.size(); ++i) {
    if (shorts) {
      std::uint16_t value;
      std::memcpy(&value, bytes + 2 * i, 2);
      out[i] = value;
    } else {
      out[i] = bytes[i];
    }
  }
  return out;
}

struct SkinnedPlayback {
  const tinygltf::Model* model = nullptr;
  MorphPlayback morph;                             ///< the mesh's base and targets (weights of `animation`)
  std::vector<std::vector<std::uint32_t>> joints;  ///< per JOINTS_n set: #V x 4
  std::vector<std::vector<float>> weights;         ///< per WEIGHTS_n set: #V x 4
  std::vector<int> jointNodes;                     ///< skin.joints
  std::vector<Eigen::Matrix4f> inverseBinds;
  int animation = 0;

  /// A node's local matrix at time t: its TRS, with the animated paths sampled.
  Eigen::Matrix4f localAt(int node, double t) const {
    const auto& n = model->nodes.at(std::size_t(node));
    Eigen::Vector3f translation = Eigen::Vector3f::Zero(), scale = Eigen::Vector3f::Ones();
    Eigen::Quaternionf rotation = Eigen::Quaternionf::Identity();
    if (n.translation.size() == 3) translation = Eigen::Vector3d(n.translation.data()).cast<float>();
    if (n.scale.size() == 3) scale = Eigen::Vector3d(n.scale.data()).cast<float>();
    if (n.rotation.size() == 4)
      rotation = Eigen::Quaternionf(float(n.rotation[3]), float(n.rotation[0]), float(n.rotation[1]), float(n.rotation[2]));
    if (animation < int(model->animations.size())) {
      const auto& anim = model->animations[std::size_t(animation)];
      for (const auto& channel : anim.channels) {
        if (channel.target_node != node || channel.target_path == "weights") continue;
        const auto& sampler = anim.samplers.at(std::size_t(channel.sampler));
        const auto times = readFloats(*model, sampler.input);
        const auto values = readFloats(*model, sampler.output);
        const std::size_t c = channel.target_path == "rotation" ? 4 : 3;
        std::size_t i = std::size_t(std::upper_bound(times.begin(), times.end(), float(t)) - times.begin());
        std::size_t a = i == 0 ? 0 : i - 1, b = i == times.size() ? times.size() - 1 : i;
        if (i == 0) b = 0;
        const float u = a == b ? 0.0f : float((t - times[a]) / double(times[b] - times[a]));
        if (c == 4) {
          const Eigen::Quaternionf qa(values[4 * a + 3], values[4 * a], values[4 * a + 1], values[4 * a + 2]);
          const Eigen::Quaternionf qb(values[4 * b + 3], values[4 * b], values[4 * b + 1], values[4 * b + 2]);
          rotation = qa.slerp(u, qb);
        } else {
          const Eigen::Vector3f va(&values[3 * a]), vb(&values[3 * b]);
          (channel.target_path == "translation" ? translation : scale) = (1.0f - u) * va + u * vb;
        }
      }
    }
    Eigen::Affine3f local = Eigen::Affine3f::Identity();
    local.translate(translation).rotate(rotation.normalized()).scale(scale);
    return local.matrix();
  }

  /// A node's world matrix at time t (its parents' locals times its own).
  Eigen::Matrix4f worldAt(int node, double t) const {
    Eigen::Matrix4f world = localAt(node, t);
    for (int child = node;;) {
      int parent = -1;
      for (std::size_t p = 0; p < model->nodes.size() && parent < 0; ++p)
        for (int c : model->nodes[p].children)
          if (c == child) parent = int(p);
      if (parent < 0) return world;
      world = localAt(parent, t) * world;
      child = parent;
    }
  }

  std::vector<Eigen::Vector3f> positionsAt(double t) const {
    std::vector<Eigen::Matrix4f> skinning;
    for (std::size_t j = 0; j < jointNodes.size(); ++j) skinning.push_back(worldAt(jointNodes[j], t) * inverseBinds[j]);
    std::vector<Eigen::Vector3f> out = morph.positionsAt(t);
    for (std::size_t v = 0; v < out.size(); ++v) {
      Eigen::Matrix4f blended = Eigen::Matrix4f::Zero();
      for (std::size_t set = 0; set < joints.size(); ++set)
        for (std::size_t s = 0; s < 4; ++s) blended += weights[set][4 * v + s] * skinning.at(joints[set][4 * v + s]);
      out[v] = (blended * out[v].homogeneous()).head<3>();
    }
    return out;
  }
};

/// The first mesh's skin and animation `animation` (its weights channel for the targets).
inline SkinnedPlayback loadSkinnedPlayback(const tinygltf::Model& model, int animation = 0) {
  SkinnedPlayback playback;
  playback.model = &model;
  playback.animation = animation;
  playback.morph = loadMorphPlayback(model);
  if (animation < int(model.animations.size())) {  // loadMorphPlayback takes the last weights channel: use ours
    playback.morph.times.clear();
    playback.morph.weights.clear();
    for (const auto& channel : model.animations[std::size_t(animation)].channels)
      if (channel.target_path == "weights") {
        const auto& sampler = model.animations[std::size_t(animation)].samplers.at(std::size_t(channel.sampler));
        playback.morph.times = readFloats(model, sampler.input);
        playback.morph.weights = readFloats(model, sampler.output);
      }
  }
  const auto& primitive = model.meshes.at(0).primitives.at(0);
  for (int set = 0; primitive.attributes.count("JOINTS_" + std::to_string(set)); ++set) {
    playback.joints.push_back(readJoints(model, primitive.attributes.at("JOINTS_" + std::to_string(set))));
    playback.weights.push_back(readFloats(model, primitive.attributes.at("WEIGHTS_" + std::to_string(set))));
  }
  const auto& skin = model.skins.at(0);
  playback.jointNodes = skin.joints;
  const auto matrices = readFloats(model, skin.inverseBindMatrices);
  for (std::size_t j = 0; j < skin.joints.size(); ++j)
    playback.inverseBinds.push_back(Eigen::Map<const Eigen::Matrix4f>(&matrices[16 * j]));
  return playback;
}

}  // namespace posemls::test
