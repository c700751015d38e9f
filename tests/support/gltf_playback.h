#pragma once
// Plays a glTF morph-target animation back as a viewer does: the file read with tinygltf,
// the `weights` channel sampled with LINEAR interpolation at time t, and
// position = base + sum_k weight_k * target_k. Used to check exports round trip.

#include <tiny_gltf.h>

#include <Eigen/Core>
#include <algorithm>
#include <cstdint>
#include <cstring>
#include <filesystem>
#include <stdexcept>
#include <string>
#include <vector>

namespace posemls::test {

/// Component `i` at `bytes` of a float or normalized integer accessor, as the float it
/// stands for (glTF's dequantization: c / 127, 255, 32767 or 65535, at least -1).
inline float componentAt(const unsigned char* bytes, int componentType, bool normalized, std::size_t i) {
  const auto read = [&](auto value) {
    std::memcpy(&value, bytes + i * sizeof(value), sizeof(value));
    return value;
  };
  if (componentType == TINYGLTF_COMPONENT_TYPE_FLOAT) return read(float());
  if (!normalized) throw std::runtime_error("an integer accessor that is not normalized");
  switch (componentType) {
    case TINYGLTF_COMPONENT_TYPE_BYTE: return std::max(float(read(std::int8_t())) / 127.0f, -1.0f);
    case TINYGLTF_COMPONENT_TYPE_UNSIGNED_BYTE: return float(read(std::uint8_t())) / 255.0f;
    case TINYGLTF_COMPONENT_TYPE_SHORT: return std::max(float(read(std::int16_t())) / 32767.0f, -1.0f);
    case TINYGLTF_COMPONENT_TYPE_UNSIGNED_SHORT: return float(read(std::uint16_t())) / 65535.0f;
    default: throw std::runtime_error("unsupported accessor component type");
  }
}

/// The elements of accessor `index` as floats (count x components): float or normalized
/// integers (KHR_mesh_quantization), with sparse substitution and the zeros of an
/// accessor without a buffer view.
inline std::vector<float> readFloats(const tinygltf::Model& model, int index) {
  const auto& accessor = model.accessors.at(std::size_t(index));
  const auto components = std::size_t(tinygltf::GetNumComponentsInType(std::uint32_t(accessor.type)));
  const auto componentBytes = std::size_t(tinygltf::GetComponentSizeInBytes(std::uint32_t(accessor.componentType)));
  std::vector<float> values(accessor.count * components, 0.0f);
  const auto bytesOf = [&](int viewIndex, std::size_t offset) {
    const auto& view = model.bufferViews.at(std::size_t(viewIndex));
    return model.buffers.at(std::size_t(view.buffer)).data.data() + view.byteOffset + offset;
  };
  const auto decode = [&](const unsigned char* element, float* out) {
    for (std::size_t c = 0; c < components; ++c) out[c] = componentAt(element, accessor.componentType, accessor.normalized, c);
  };
  if (accessor.bufferView >= 0) {
    const auto& view = model.bufferViews[std::size_t(accessor.bufferView)];
    const std::size_t stride = view.byteStride ? view.byteStride : components * componentBytes;
    for (std::size_t i = 0; i < accessor.count; ++i)
      decode(bytesOf(accessor.bufferView, accessor.byteOffset + i * stride), &values[i * components]);
  }
  if (accessor.sparse.isSparse) {
    const auto* indexBytes = bytesOf(accessor.sparse.indices.bufferView, std::size_t(accessor.sparse.indices.byteOffset));
    const auto* valueBytes = bytesOf(accessor.sparse.values.bufferView, std::size_t(accessor.sparse.values.byteOffset));
    for (int s = 0; s < accessor.sparse.count; ++s) {
      std::uint32_t at = 0;
      if (accessor.sparse.indices.componentType == TINYGLTF_COMPONENT_TYPE_UNSIGNED_SHORT) {
        std::uint16_t shortIndex;
        std::memcpy(&shortIndex, indexBytes + 2 * s, 2);
        at = shortIndex;
      } else {
        std::memcpy(&at, indexBytes + 4 * s, 4);
      }
      decode(valueBytes + std::size_t(s) * components * componentBytes, &values.at(at * components));
    }
  }
  return values;
}

inline std::vector<Eigen::Vector3f> readVec3(const tinygltf::Model& model, int index) {
  const auto floats = readFloats(model, index);
  std::vector<Eigen::Vector3f> out(floats.size() / 3);
  for (std::size_t i = 0; i < out.size(); ++i) out[i] = Eigen::Vector3f(floats[3 * i], floats[3 * i + 1], floats[3 * i + 2]);
  return out;
}

/// Reads a .glb or .gltf; throws std::runtime_error with tinygltf's message.
inline tinygltf::Model loadGltfModel(const std::filesystem::path& path) {
  tinygltf::TinyGLTF loader;
  tinygltf::Model model;
  std::string error, warning;
  const bool ok = path.extension() == ".glb" ? loader.LoadBinaryFromFile(&model, &error, &warning, path.string())
                                             : loader.LoadASCIIFromFile(&model, &error, &warning, path.string());
  if (!ok) throw std::runtime_error("cannot read " + path.string() + ": " + error);
  return model;
}

/// The first mesh of a file and the first animation's weights channel on its node.
struct MorphPlayback {
  std::vector<Eigen::Vector3f> base;
  std::vector<std::vector<Eigen::Vector3f>> targets;  ///< position deltas, dense
  std::vector<float> restWeights;                     ///< mesh.weights
  std::vector<float> times;                           ///< sampler input; empty without animation
  std::vector<float> weights;                         ///< times x targets

  /// Weights at time t: LINEAR between keyframes, clamped to the first and last.
  std::vector<float> weightsAt(double t) const {
    const std::size_t k = targets.size();
    if (times.empty()) return restWeights;
    std::size_t i = std::size_t(std::upper_bound(times.begin(), times.end(), float(t)) - times.begin());
    if (i == 0) return {weights.begin(), weights.begin() + std::ptrdiff_t(k)};
    if (i == times.size()) return {weights.end() - std::ptrdiff_t(k), weights.end()};
    const double u = (t - times[i - 1]) / double(times[i] - times[i - 1]);
    std::vector<float> out(k);
    for (std::size_t j = 0; j < k; ++j) out[j] = float((1.0 - u) * weights[(i - 1) * k + j] + u * weights[i * k + j]);
    return out;
  }

  std::vector<Eigen::Vector3f> positionsAt(double t) const {
    const auto w = weightsAt(t);
    std::vector<Eigen::Vector3f> out = base;
    for (std::size_t j = 0; j < targets.size(); ++j)
      for (std::size_t v = 0; v < out.size(); ++v) out[v] += w[j] * targets[j][v];
    return out;
  }
};

inline MorphPlayback loadMorphPlayback(const tinygltf::Model& model) {
  MorphPlayback playback;
  const auto& primitive = model.meshes.at(0).primitives.at(0);
  playback.base = readVec3(model, primitive.attributes.at("POSITION"));
  for (const auto& target : primitive.targets) playback.targets.push_back(readVec3(model, target.at("POSITION")));
  playback.restWeights.assign(model.meshes[0].weights.begin(), model.meshes[0].weights.end());
  for (const auto& animation : model.animations)
    for (const auto& channel : animation.channels)
      if (channel.target_path == "weights") {
        const auto& sampler = animation.samplers.at(std::size_t(channel.sampler));
        playback.times = readFloats(model, sampler.input);
        playback.weights = readFloats(model, sampler.output);
      }
  return playback;
}

/// The largest distance between two equally long position arrays.
inline double maxDistance(const std::vector<Eigen::Vector3f>& a, const std::vector<Eigen::Vector3f>& b) {
  double worst = 0.0;
  for (std::size_t i = 0; i < a.size() && i < b.size(); ++i) worst = std::max(worst, double((a[i] - b[i]).norm()));
  return a.size() == b.size() ? worst : std::numeric_limits<double>::infinity();
}

}  // namespace posemls::test
