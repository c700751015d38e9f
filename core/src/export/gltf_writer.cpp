#include "export/gltf_writer.h"

#include <tiny_gltf.h>

#include <array>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>

#include "posemls/base/atomic_file.h"
#include "posemls/base/errors.h"
#include "posemls/base/input_file.h"

namespace posemls::detail {

namespace {

constexpr int kArrayBuffer = TINYGLTF_TARGET_ARRAY_BUFFER;
constexpr int kElementArrayBuffer = TINYGLTF_TARGET_ELEMENT_ARRAY_BUFFER;

/// Appends buffer views and accessors to one buffer, each view 4-byte aligned.
class GltfBuilder {
 public:
  explicit GltfBuilder(tinygltf::Model& model) : model_(model) {
    if (model_.buffers.empty()) model_.buffers.emplace_back();
  }

  std::size_t sparseAccessors() const { return sparse_; }

  int addView(const void* data, std::size_t bytes, int target) {
    auto& buffer = model_.buffers[0].data;
    buffer.resize((buffer.size() + 3) & ~std::size_t(3), 0);
    tinygltf::BufferView view;
    view.buffer = 0;
    view.byteOffset = buffer.size();
    view.byteLength = bytes;
    view.target = target;
    buffer.insert(buffer.end(), static_cast<const unsigned char*>(data), static_cast<const unsigned char*>(data) + bytes);
    model_.bufferViews.push_back(view);
    return int(model_.bufferViews.size() - 1);
  }

  /// Sets the target of `accessor`'s buffer view (vertex attributes want ARRAY_BUFFER).
  void setTarget(int accessor, int target) {
    model_.bufferViews[std::size_t(model_.accessors[std::size_t(accessor)].bufferView)].target = target;
  }

  int addAccessor(tinygltf::Accessor accessor) {
    model_.accessors.push_back(std::move(accessor));
    return int(model_.accessors.size() - 1);
  }

  /// Dense float VEC3 values with min and max.
  int addVec3(std::span<const Eigen::Vector3f> values, int target) {
    tinygltf::Accessor accessor = vec3Accessor(values.size());
    accessor.bufferView = addView(values.data(), values.size_bytes(), target);
    setBounds(accessor, values, values.size());
    return addAccessor(std::move(accessor));
  }

  /// Morph-target deltas: all zero without data, sparse when that is smaller, else dense.
  int addDeltas(std::span<const Eigen::Vector3f> deltas) {
    std::vector<std::uint32_t> moved;
    for (std::size_t i = 0; i < deltas.size(); ++i)
      if (!deltas[i].isZero(0.0f)) moved.push_back(std::uint32_t(i));
    const bool shortIndices = deltas.size() <= 65536;
    const std::size_t indexBytes = shortIndices ? 2 : 4;
    if (!moved.empty() && moved.size() * (12 + indexBytes) >= deltas.size() * 12) return addVec3(deltas, kArrayBuffer);

    tinygltf::Accessor accessor = vec3Accessor(deltas.size());  // no bufferView: zeros
    std::vector<Eigen::Vector3f> values;
    for (std::uint32_t i : moved) values.push_back(deltas[i]);
    setBounds(accessor, values, deltas.size());
    if (!moved.empty()) makeSparse(accessor, moved, shortIndices, values.data(), values.size() * 12);
    return addAccessor(std::move(accessor));
  }

  /// Unit normals as normalized bytes (KHR_mesh_quantization), 4 bytes apart.
  int addByteNormals(std::span<const Eigen::Vector3f> normals) {
    std::vector<std::int8_t> values;
    values.reserve(normals.size() * 4);
    for (const Eigen::Vector3f& n : normals) {
      // Unit normals land in [-127, 127]; anything else (a degenerate vertex's) is zero.
      const bool unit = n.allFinite() && n.cwiseAbs().maxCoeff() <= 1.0f;
      const Eigen::Vector3f scaled = unit ? Eigen::Vector3f((n * 127.0f).array().round()) : Eigen::Vector3f::Zero();
      values.insert(values.end(), {std::int8_t(scaled.x()), std::int8_t(scaled.y()), std::int8_t(scaled.z()), 0});
    }
    tinygltf::Accessor accessor;
    accessor.componentType = TINYGLTF_COMPONENT_TYPE_BYTE;
    accessor.normalized = true;
    accessor.type = TINYGLTF_TYPE_VEC3;
    accessor.count = normals.size();
    accessor.bufferView = addView(values.data(), values.size(), kArrayBuffer);
    model_.bufferViews.back().byteStride = 4;
    return addAccessor(std::move(accessor));
  }

  /// Morph-target deltas on the SHORT grid (roundDeltasToShorts) as SHORT normalized
  /// (KHR_mesh_quantization): all zero without data, sparse when that is smaller, else
  /// dense with a stride of 8 (each element 4-byte aligned).
  int addShortDeltas(std::span<const Eigen::Vector3f> deltas) {
    std::vector<std::uint32_t> moved;
    for (std::size_t i = 0; i < deltas.size(); ++i)
      if (!deltas[i].isZero(0.0f)) moved.push_back(std::uint32_t(i));
    const auto toShorts = [](const Eigen::Vector3f& d) {
      const Eigen::Vector3f scaled = (d * kShortDeltaSteps).array().round();
      return std::array<std::int16_t, 3>{std::int16_t(scaled.x()), std::int16_t(scaled.y()), std::int16_t(scaled.z())};
    };
    tinygltf::Accessor accessor;
    accessor.componentType = TINYGLTF_COMPONENT_TYPE_SHORT;
    accessor.normalized = true;
    accessor.type = TINYGLTF_TYPE_VEC3;
    accessor.count = deltas.size();
    std::array<int, 3> low{0, 0, 0}, high{0, 0, 0};  // the raw values' bounds, zeros included
    std::vector<std::int16_t> values;
    const bool shortIndices = deltas.size() <= 65536;
    const bool sparse = moved.size() * ((shortIndices ? 2 : 4) + 6) < deltas.size() * 8;
    for (std::size_t i = 0; i < (sparse ? moved.size() : deltas.size()); ++i) {
      const auto d = toShorts(deltas[sparse ? moved[i] : i]);
      for (int c = 0; c < 3; ++c) low[c] = std::min(low[c], int(d[c])), high[c] = std::max(high[c], int(d[c]));
      values.insert(values.end(), d.begin(), d.end());
      if (!sparse) values.push_back(0);  // padding to 8 bytes
    }
    accessor.minValues = {double(low[0]), double(low[1]), double(low[2])};
    accessor.maxValues = {double(high[0]), double(high[1]), double(high[2])};
    if (!sparse) {
      accessor.bufferView = addView(values.data(), values.size() * 2, kArrayBuffer);
      model_.bufferViews.back().byteStride = 8;
    } else if (!moved.empty()) {
      makeSparse(accessor, moved, shortIndices, values.data(), values.size() * 2);
    }
    return addAccessor(std::move(accessor));
  }

  /// Floats as `type` (SCALAR, VEC3, VEC4) for animation samplers; min and max when asked.
  int addFloats(std::span<const float> values, int type, int components, bool bounds) {
    tinygltf::Accessor accessor;
    accessor.componentType = TINYGLTF_COMPONENT_TYPE_FLOAT;
    accessor.type = type;
    accessor.count = values.size() / std::size_t(components);
    accessor.bufferView = addView(values.data(), values.size_bytes(), 0);
    if (bounds) {
      accessor.minValues.assign(std::size_t(components), std::numeric_limits<double>::infinity());
      accessor.maxValues.assign(std::size_t(components), -std::numeric_limits<double>::infinity());
      for (std::size_t i = 0; i < values.size(); ++i) {
        auto& low = accessor.minValues[i % std::size_t(components)];
        auto& high = accessor.maxValues[i % std::size_t(components)];
        low = std::min(low, double(values[i]));
        high = std::max(high, double(values[i]));
      }
    }
    return addAccessor(std::move(accessor));
  }

  int addIndices(const std::vector<Triangle>& triangles, std::size_t vertexCount) {
    tinygltf::Accessor accessor;
    accessor.type = TINYGLTF_TYPE_SCALAR;
    accessor.count = triangles.size() * 3;
    if (vertexCount <= 65535) {  // 65535 is the primitive-restart value for shorts
      std::vector<std::uint16_t> indices;
      indices.reserve(accessor.count);
      for (const auto& t : triangles)
        indices.insert(indices.end(), {std::uint16_t(t[0]), std::uint16_t(t[1]), std::uint16_t(t[2])});
      accessor.componentType = TINYGLTF_COMPONENT_TYPE_UNSIGNED_SHORT;
      accessor.bufferView = addView(indices.data(), indices.size() * 2, kElementArrayBuffer);
    } else {
      accessor.componentType = TINYGLTF_COMPONENT_TYPE_UNSIGNED_INT;
      accessor.bufferView = addView(triangles.data(), triangles.size() * sizeof(Triangle), kElementArrayBuffer);
    }
    return addAccessor(std::move(accessor));
  }

 private:
  /// Makes `accessor` sparse: the vertices `moved` (indices as unsigned shorts or ints)
  /// take `values` (`bytes` long, in the accessor's component type); the rest are zero.
  void makeSparse(tinygltf::Accessor& accessor, const std::vector<std::uint32_t>& moved, bool shortIndices, const void* values,
                  std::size_t bytes) {
    ++sparse_;
    accessor.sparse.isSparse = true;
    accessor.sparse.count = int(moved.size());
    addSparseIndices(accessor, moved, shortIndices);
    accessor.sparse.values.bufferView = addView(values, bytes, 0);
    accessor.sparse.values.byteOffset = 0;
  }

  /// A sparse accessor's indices, as unsigned shorts or ints.
  void addSparseIndices(tinygltf::Accessor& accessor, const std::vector<std::uint32_t>& moved, bool shortIndices) {
    if (shortIndices) {
      const std::vector<std::uint16_t> indices(moved.begin(), moved.end());
      accessor.sparse.indices.bufferView = addView(indices.data(), indices.size() * 2, 0);
      accessor.sparse.indices.componentType = TINYGLTF_COMPONENT_TYPE_UNSIGNED_SHORT;
    } else {
      accessor.sparse.indices.bufferView = addView(moved.data(), moved.size() * 4, 0);
      accessor.sparse.indices.componentType = TINYGLTF_COMPONENT_TYPE_UNSIGNED_INT;
    }
    accessor.sparse.indices.byteOffset = 0;
  }

  static tinygltf::Accessor vec3Accessor(std::size_t count) {
    tinygltf::Accessor accessor;
    accessor.componentType = TINYGLTF_COMPONENT_TYPE_FLOAT;
    accessor.type = TINYGLTF_TYPE_VEC3;
    accessor.count = count;
    return accessor;
  }

  /// min and max over `values`, with the implicit zeros of a sparse accessor when
  /// `values` holds fewer than `count` elements.
  static void setBounds(tinygltf::Accessor& accessor, std::span<const Eigen::Vector3f> values, std::size_t count) {
    Eigen::Vector3f low = Eigen::Vector3f::Constant(std::numeric_limits<float>::infinity()), high = -low;
    for (const auto& v : values) {
      low = low.cwiseMin(v);
      high = high.cwiseMax(v);
    }
    if (values.size() < count) {
      low = low.cwiseMin(Eigen::Vector3f::Zero());
      high = high.cwiseMax(Eigen::Vector3f::Zero());
    }
    accessor.minValues = {low.x(), low.y(), low.z()};
    accessor.maxValues = {high.x(), high.y(), high.z()};
  }

  tinygltf::Model& model_;
  std::size_t sparse_ = 0;
};

tinygltf::Value stringArray(const std::vector<std::string>& strings) {
  tinygltf::Value::Array array;
  for (const auto& s : strings) array.emplace_back(s);
  return tinygltf::Value(std::move(array));
}

/// A matte clay material, so viewers do not show the mesh as metal.
tinygltf::Material clayMaterial() {
  tinygltf::Material material;
  material.name = "clay";
  material.pbrMetallicRoughness.baseColorFactor = {0.80, 0.74, 0.68, 1.0};
  material.pbrMetallicRoughness.metallicFactor = 0.0;
  material.pbrMetallicRoughness.roughnessFactor = 0.65;
  return material;
}

void addSampler(tinygltf::Animation& animation, int node, const std::string& path, int input, int output) {
  tinygltf::AnimationSampler sampler;
  sampler.input = input;
  sampler.output = output;
  sampler.interpolation = "LINEAR";
  animation.samplers.push_back(sampler);
  tinygltf::AnimationChannel channel;
  channel.sampler = int(animation.samplers.size() - 1);
  channel.target_node = node;
  channel.target_path = path;
  animation.channels.push_back(channel);
}

/// The handles as empty nodes under a "rig" node; returns the index of the first one.
int addHandleNodes(tinygltf::Model& model, const std::vector<HandleNodeTrack>& handles) {
  tinygltf::Node rig;
  rig.name = "rig";
  const int rigIndex = int(model.nodes.size());
  model.nodes.push_back(rig);
  model.scenes[0].nodes.push_back(rigIndex);
  for (const auto& handle : handles) {
    tinygltf::Node node;
    node.name = handle.name;
    node.translation = {handle.translation[0].x(), handle.translation[0].y(), handle.translation[0].z()};
    const auto& q = handle.rotation[0];
    node.rotation = {q.x(), q.y(), q.z(), q.w()};
    node.scale = {handle.scale[0].x(), handle.scale[0].y(), handle.scale[0].z()};
    model.nodes.push_back(node);
  }
  for (std::size_t i = 0; i < handles.size(); ++i) {  // a joint under its parent joint, the rest under "rig"
    const int parent = handles[i].parent < 0 ? rigIndex : rigIndex + 1 + handles[i].parent;
    model.nodes[std::size_t(parent)].children.push_back(rigIndex + 1 + int(i));
  }
  return rigIndex + 1;
}

/// The handle nodes' channels of one animation.
void addHandleChannels(GltfBuilder& builder, const std::vector<HandleNodeTrack>& handles, int firstNode, int timeInput,
                       tinygltf::Animation& animation) {
  for (std::size_t i = 0; i < handles.size(); ++i) {
    const auto& handle = handles[i];
    const int node = firstNode + int(i);
    std::vector<float> rotations;
    for (const auto& r : handle.rotation) rotations.insert(rotations.end(), {r.x(), r.y(), r.z(), r.w()});
    addSampler(
        animation, node, "translation", timeInput,
        builder.addFloats({handle.translation.data()->data(), handle.translation.size() * 3}, TINYGLTF_TYPE_VEC3, 3, false));
    addSampler(animation, node, "rotation", timeInput, builder.addFloats(rotations, TINYGLTF_TYPE_VEC4, 4, false));
    addSampler(animation, node, "scale", timeInput,
               builder.addFloats({handle.scale.data()->data(), handle.scale.size() * 3}, TINYGLTF_TYPE_VEC3, 3, false));
  }
}

/// JOINTS_n (unsigned byte for up to 256 joints, else unsigned short) and WEIGHTS_n
/// (unsigned short normalized: the fit's weights are multiples of 1/65535), four
/// influences per set.
void addSkinAttributes(GltfBuilder& builder, const SkinWeights& skin, tinygltf::Primitive& primitive) {
  const auto k = std::size_t(skin.influences);
  const bool bytes = skin.jointCount <= 256;
  for (std::size_t set = 0; set * 4 < k; ++set) {
    std::vector<std::uint8_t> joints8;
    std::vector<std::uint16_t> joints16, weights;
    for (std::size_t v = 0; v < skin.vertexCount; ++v)
      for (std::size_t s = 4 * set; s < 4 * set + 4; ++s) {
        const std::uint16_t joint = s < k ? skin.joints[v * k + s] : 0;
        bytes ? joints8.push_back(std::uint8_t(joint)) : joints16.push_back(joint);
        weights.push_back(s < k ? std::uint16_t(std::lround(skin.weights[v * k + s] * kSkinWeightSteps)) : 0);
      }
    tinygltf::Accessor joints;
    joints.type = TINYGLTF_TYPE_VEC4;
    joints.count = skin.vertexCount;
    joints.componentType = bytes ? TINYGLTF_COMPONENT_TYPE_UNSIGNED_BYTE : TINYGLTF_COMPONENT_TYPE_UNSIGNED_SHORT;
    joints.bufferView = bytes ? builder.addView(joints8.data(), joints8.size(), kArrayBuffer)
                              : builder.addView(joints16.data(), joints16.size() * 2, kArrayBuffer);
    primitive.attributes["JOINTS_" + std::to_string(set)] = builder.addAccessor(std::move(joints));
    tinygltf::Accessor weightAccessor;
    weightAccessor.type = TINYGLTF_TYPE_VEC4;
    weightAccessor.count = skin.vertexCount;
    weightAccessor.componentType = TINYGLTF_COMPONENT_TYPE_UNSIGNED_SHORT;
    weightAccessor.normalized = true;
    weightAccessor.bufferView = builder.addView(weights.data(), weights.size() * 2, kArrayBuffer);
    primitive.attributes["WEIGHTS_" + std::to_string(set)] = builder.addAccessor(std::move(weightAccessor));
  }
}

/// The skin: the handle nodes as joints, "rig" as the skeleton root, inverse binds.
void addSkin(tinygltf::Model& model, GltfBuilder& builder, const GltfSkin& skin, int firstJointNode) {
  std::vector<float> matrices;
  for (const auto& bind : skin.inverseBinds)
    matrices.insert(matrices.end(), bind.matrix().data(), bind.matrix().data() + 16);  // column-major, as glTF
  tinygltf::Skin gltfSkin;
  gltfSkin.name = "rig";
  gltfSkin.skeleton = firstJointNode - 1;
  gltfSkin.inverseBindMatrices = builder.addFloats(matrices, TINYGLTF_TYPE_MAT4, 16, false);
  for (std::size_t j = 0; j < skin.inverseBinds.size(); ++j) gltfSkin.joints.push_back(firstJointNode + int(j));
  model.skins.push_back(std::move(gltfSkin));
  model.nodes[0].skin = 0;
}

/// The primitive: rest attributes, indices (triangles) or points, and the targets.
tinygltf::Primitive buildPrimitive(GltfBuilder& builder, const GltfScene& scene) {
  const Mesh& rest = *scene.rest;
  tinygltf::Primitive primitive;
  primitive.attributes["POSITION"] = builder.addVec3(rest.positions, kArrayBuffer);
  if (scene.restNormals && !scene.restNormals->empty() && !rest.triangles.empty())
    primitive.attributes["NORMAL"] =
        scene.quantized ? builder.addByteNormals(*scene.restNormals) : builder.addVec3(*scene.restNormals, kArrayBuffer);
  if (rest.triangles.empty()) {
    primitive.mode = TINYGLTF_MODE_POINTS;
  } else {
    primitive.mode = TINYGLTF_MODE_TRIANGLES;
    primitive.indices = builder.addIndices(rest.triangles, rest.positions.size());
  }
  primitive.material = 0;
  if (scene.skin) addSkinAttributes(builder, *scene.skin->weights, primitive);
  const MorphTargets& targets = *scene.targets;
  for (std::size_t k = 0; k < targets.targetCount; ++k) {
    std::map<std::string, int> target{{"POSITION", scene.quantized && onShortGrid(targets.positionsOf(k))
                                                       ? builder.addShortDeltas(targets.positionsOf(k))
                                                       : builder.addDeltas(targets.positionsOf(k))}};
    if (primitive.attributes.count("NORMAL") && !targets.normalDeltas.empty())
      target["NORMAL"] = builder.addDeltas(targets.normalsOf(k));
    primitive.targets.push_back(std::move(target));
  }
  return primitive;
}

}  // namespace

EncodedGltf encodeGlb(const GltfScene& scene) {
  tinygltf::Model model;
  model.asset.version = "2.0";
  model.asset.generator = "PoseMLS";
  model.scenes.emplace_back();
  model.defaultScene = 0;
  model.materials.push_back(clayMaterial());
  GltfBuilder builder(model);
  if (scene.quantized) {
    model.extensionsUsed.push_back("KHR_mesh_quantization");
    model.extensionsRequired.push_back("KHR_mesh_quantization");
  }

  const MorphTargets& targets = *scene.targets;
  tinygltf::Mesh mesh;
  mesh.name = scene.meshName;
  mesh.primitives.push_back(buildPrimitive(builder, scene));
  if (targets.targetCount > 0) {
    if (!targets.defaultWeights.empty()) mesh.weights.assign(targets.defaultWeights.begin(), targets.defaultWeights.end());
    else
      mesh.weights.assign(targets.weights.begin(), targets.weights.begin() + std::ptrdiff_t(targets.targetCount));
    mesh.extras = tinygltf::Value(tinygltf::Value::Object{{"targetNames", stringArray(targets.names)}});
  }
  model.meshes.push_back(std::move(mesh));

  tinygltf::Node node;
  node.name = scene.meshName;
  node.mesh = 0;
  model.nodes.push_back(node);
  model.scenes[0].nodes.push_back(0);

  // One animation per clip: the mesh's weights, and the handle nodes when asked.
  const int firstHandleNode = scene.handleRest.empty() ? -1 : addHandleNodes(model, scene.handleRest);
  if (scene.skin && firstHandleNode >= 0) addSkin(model, builder, *scene.skin, firstHandleNode);
  for (const GltfAnimation& clip : scene.animations) {
    if (clip.times.empty()) continue;
    tinygltf::Animation animation;
    animation.name = clip.name;
    const int timeInput = builder.addFloats(clip.times, TINYGLTF_TYPE_SCALAR, 1, true);
    if (targets.targetCount > 0) {
      const std::size_t k = targets.targetCount;
      addSampler(animation, 0, "weights", timeInput,
                 builder.addFloats(std::span<const float>(targets.weights).subspan(clip.firstFrame * k, clip.times.size() * k),
                                   TINYGLTF_TYPE_SCALAR, 1, false));
    }
    if (firstHandleNode >= 0 && !clip.handles.empty())
      addHandleChannels(builder, clip.handles, firstHandleNode, timeInput, animation);
    if (!animation.channels.empty()) model.animations.push_back(std::move(animation));
  }

  std::ostringstream stream;
  tinygltf::TinyGLTF writer;
  if (!writer.WriteGltfSceneToStream(&model, stream, false, true)) throw ExportError("glTF: tinygltf could not encode the scene");
  return {stream.str(), builder.sparseAccessors()};
}

namespace {

std::uint32_t readUint32(const std::string& bytes, std::size_t at) {
  std::uint32_t value = 0;
  std::memcpy(&value, bytes.data() + at, 4);
  return value;  // GLB is little-endian, as is every platform PoseMLS builds on
}

/// Percent-encodes a file name for a glTF uri.
std::string uriEncode(const std::string& name) {
  std::string out;
  for (unsigned char c : name) {
    if (std::isalnum(c) || c == '-' || c == '_' || c == '.' || c == '~') {
      out += char(c);
    } else {
      char hex[4];
      std::snprintf(hex, sizeof hex, "%%%02X", c);
      out += hex;
    }
  }
  return out;
}

/// The uri of the first buffer of the .gltf at `path`, or "" (no file, not JSON, no uri).
std::string bufferUriOf(const std::filesystem::path& path) {
  std::string text;
  try {
    text = readJsonInputFile(path, path.string());  // the gate: a FIFO there must not hang the export
  } catch (const Error&) {
    return {};
  }
  const auto json = nlohmann::json::parse(text, nullptr, /*allow_exceptions=*/false);
  if (!json.is_object() || !json.contains("buffers") || !json["buffers"].is_array() || json["buffers"].empty()) return {};
  const auto& buffer = json["buffers"][0];
  return buffer.is_object() && buffer.contains("uri") && buffer["uri"].is_string() ? buffer["uri"].get<std::string>()
                                                                                   : std::string();
}

}  // namespace

std::vector<std::filesystem::path> writeGltfFiles(const std::string& glb, const std::filesystem::path& path) {
  const auto fail = [&](const std::string& what) { throw ExportError("cannot write '" + path.string() + "': " + what); };
  std::string extension = path.extension().string();
  for (auto& c : extension) c = char(std::tolower(static_cast<unsigned char>(c)));
  try {
    if (extension == ".glb") {
      writeFileAtomically(path, glb);
      return {path};
    }
    if (extension != ".gltf") fail("unknown extension '" + path.extension().string() + "' (expected .glb or .gltf)");
    // GLB: a 12-byte header, the JSON chunk, then the BIN chunk (each: length, type, data).
    const std::size_t jsonLength = readUint32(glb, 12);
    auto json = nlohmann::json::parse(glb.substr(20, jsonLength));
    // The .gltf is the commit point: the new buffer never overwrites the one the current
    // .gltf at `path` uses, or a failure (or a kill) between the two writes would leave
    // the old JSON over a new buffer. So the buffer alternates between "<stem>.bin" and
    // "<stem>.1.bin", and the one the old JSON used is removed once the new JSON is in.
    std::filesystem::path primary = path, alternate = path;
    primary.replace_extension(".bin");
    alternate.replace_extension(".1.bin");
    const std::string inUse = bufferUriOf(path);
    const bool primaryInUse = inUse == uriEncode(primary.filename().string());
    const std::filesystem::path binPath = primaryInUse ? alternate : primary;
    // A buffer file there that the current .gltf does not use belongs to someone else.
    if (std::error_code ignored; std::filesystem::exists(binPath, ignored) && inUse != uriEncode(binPath.filename().string()))
      fail("'" + binPath.filename().string() +
           "' beside it is not this .gltf's buffer; not overwriting it (move it or choose another name)");
    std::vector<std::filesystem::path> files;
    if (json.contains("buffers")) {
      const std::size_t binAt = 20 + jsonLength;
      const std::size_t binLength = json["buffers"][0]["byteLength"].get<std::size_t>();
      json["buffers"][0]["uri"] = uriEncode(binPath.filename().string());
      writeFileAtomically(binPath, std::string_view(glb).substr(binAt + 8, binLength));
      files.push_back(binPath);
    }
    try {
      writeFileAtomically(path, json.dump(1));
    } catch (const Error&) {
      std::error_code ignored;  // the new buffer is no one's: the old JSON uses the other name
      if (!files.empty()) std::filesystem::remove(binPath, ignored);
      throw;
    }
    files.insert(files.begin(), path);
    const std::filesystem::path old = primaryInUse ? primary : alternate;
    if (old != binPath && (primaryInUse || inUse == uriEncode(alternate.filename().string()))) {
      std::error_code ignored;  // a stale buffer left behind is harmless
      std::filesystem::remove(old, ignored);
    }
    return files;
  } catch (const ExportError&) {
    throw;
  } catch (const Error& e) {
    throw ExportError(e.what());  // writeFileAtomically's message names the file
  }
}

}  // namespace posemls::detail
