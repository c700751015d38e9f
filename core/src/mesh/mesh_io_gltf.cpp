// glTF 2.0 / GLB reading through tinygltf (Debian's shared library: no
// TINYGLTF_IMPLEMENTATION here, the library provides it).

#include "mesh/mesh_io_gltf.h"

#include <tiny_gltf.h>

#include <Eigen/Geometry>
#include <algorithm>
#include <cerrno>
#include <cstdint>
#include <cstring>
#include <fstream>
#include <limits>
#include <sstream>
#include <string>
#include <string_view>
#include <vector>

#include "base/json_depth.h"
#include "posemls/base/errors.h"
#include "posemls/base/input_file.h"

namespace posemls::detail {
namespace {

/// tinygltf turns "extras" and "extensions" into its own values recursively, so a file
/// nested a million deep overflows the stack: deeper JSON than this is refused first.
constexpr std::size_t kMaxJsonDepth = 512;

/// The JSON chunk of a GLB, or nothing when the container is malformed (tinygltf says how).
std::string_view glbJsonChunk(std::string_view bytes) {
  if (bytes.size() < 20) return {};
  std::uint32_t length = 0;
  std::memcpy(&length, bytes.data() + 12, 4);
  return bytes.substr(20, length);
}

/// Images are not needed for geometry: accept them without decoding.
bool skipImage(tinygltf::Image*, const int, std::string*, std::string*, int, int, const unsigned char*, int, void*) {
  return true;
}

class GltfReader {
 public:
  GltfReader(const std::filesystem::path& path, const tinygltf::Model& model) : path_(path), model_(model) {}

  Mesh read() {
    visiting_.assign(model_.nodes.size(), false);
    for (const int node : rootNodes()) visit(node, Eigen::Matrix4d::Identity());
    if (triangularPrimitives_ == 0) {
      std::string problem = "no triangle primitives in the scene";
      if (skippedPrimitives_ > 0)
        problem += " (" + std::to_string(skippedPrimitives_) + " point or line primitives were skipped)";
      fail(problem);
    }
    if (mesh_.positions.empty()) fail("no vertices (empty mesh)");
    return std::move(mesh_);
  }

 private:
  [[noreturn]] void fail(const std::string& problem) const { throw MeshIoError("mesh '" + path_.string() + "': " + problem); }

  /// The default scene's root nodes; the first scene's if none is marked default; every
  /// node that is no other node's child if the file has no scene at all.
  std::vector<int> rootNodes() const {
    if (!model_.scenes.empty()) {
      const int scene = model_.defaultScene >= 0 ? model_.defaultScene : 0;
      if (scene >= static_cast<int>(model_.scenes.size())) fail("the default scene " + std::to_string(scene) + " does not exist");
      return model_.scenes[static_cast<std::size_t>(scene)].nodes;
    }
    std::vector<bool> isChild(model_.nodes.size(), false);
    for (const auto& node : model_.nodes)
      for (const int child : node.children)
        if (child >= 0 && child < static_cast<int>(isChild.size())) isChild[static_cast<std::size_t>(child)] = true;
    std::vector<int> roots;
    for (std::size_t n = 0; n < isChild.size(); ++n)
      if (!isChild[n]) roots.push_back(static_cast<int>(n));
    return roots;
  }

  /// The node's local transform: its matrix (column-major) or T * R * S.
  Eigen::Matrix4d localTransform(const tinygltf::Node& node, int index) const {
    Eigen::Matrix4d local = Eigen::Matrix4d::Identity();
    if (!node.matrix.empty()) {
      if (node.matrix.size() != 16) fail("node " + std::to_string(index) + ": matrix must have 16 numbers");
      for (int k = 0; k < 16; ++k) local(k % 4, k / 4) = node.matrix[static_cast<std::size_t>(k)];
      return local;
    }
    Eigen::Affine3d trs = Eigen::Affine3d::Identity();
    if (!node.translation.empty()) {
      if (node.translation.size() != 3) fail("node " + std::to_string(index) + ": translation must have 3 numbers");
      trs.translate(Eigen::Vector3d(node.translation[0], node.translation[1], node.translation[2]));
    }
    if (!node.rotation.empty()) {
      if (node.rotation.size() != 4) fail("node " + std::to_string(index) + ": rotation must have 4 numbers");
      // glTF stores (x, y, z, w); Eigen's constructor takes (w, x, y, z).
      Eigen::Quaterniond q(node.rotation[3], node.rotation[0], node.rotation[1], node.rotation[2]);
      if (!(q.norm() > 0.0)) fail("node " + std::to_string(index) + ": rotation is not a unit quaternion");
      trs.rotate(q.normalized());
    }
    if (!node.scale.empty()) {
      if (node.scale.size() != 3) fail("node " + std::to_string(index) + ": scale must have 3 numbers");
      trs.scale(Eigen::Vector3d(node.scale[0], node.scale[1], node.scale[2]));
    }
    return trs.matrix();
  }

  void visit(int index, const Eigen::Matrix4d& parent) {
    if (index < 0 || index >= static_cast<int>(model_.nodes.size())) fail("node " + std::to_string(index) + " does not exist");
    if (visiting_[static_cast<std::size_t>(index)]) fail("node " + std::to_string(index) + " is its own ancestor");
    visiting_[static_cast<std::size_t>(index)] = true;
    const tinygltf::Node& node = model_.nodes[static_cast<std::size_t>(index)];
    const Eigen::Matrix4d world = parent * localTransform(node, index);
    if (node.mesh >= 0) {
      if (node.mesh >= static_cast<int>(model_.meshes.size()))
        fail("node " + std::to_string(index) + ": mesh " + std::to_string(node.mesh) + " does not exist");
      const tinygltf::Mesh& mesh = model_.meshes[static_cast<std::size_t>(node.mesh)];
      for (std::size_t p = 0; p < mesh.primitives.size(); ++p)
        appendPrimitive(mesh.primitives[p], "mesh " + std::to_string(node.mesh) + " primitive " + std::to_string(p), world);
    }
    for (const int child : node.children) visit(child, world);
    visiting_[static_cast<std::size_t>(index)] = false;
  }

  /// Where an accessor's elements lie in its buffer, after checking they all fit.
  struct View {
    const unsigned char* data = nullptr;
    std::size_t stride = 0;
    std::size_t count = 0;
    int componentType = 0;
  };

  View accessorView(int index, const std::string& what) const {
    const std::string name = what + " (accessor " + std::to_string(index) + ")";
    if (index < 0 || index >= static_cast<int>(model_.accessors.size()))
      fail(what + ": accessor " + std::to_string(index) + " does not exist");
    const tinygltf::Accessor& accessor = model_.accessors[static_cast<std::size_t>(index)];
    if (accessor.sparse.isSparse) fail(name + ": sparse accessors are not supported");
    if (accessor.bufferView < 0 || accessor.bufferView >= static_cast<int>(model_.bufferViews.size()))
      fail(name + ": no valid bufferView");
    const tinygltf::BufferView& view = model_.bufferViews[static_cast<std::size_t>(accessor.bufferView)];
    if (view.buffer < 0 || view.buffer >= static_cast<int>(model_.buffers.size())) fail(name + ": no valid buffer");
    const tinygltf::Buffer& buffer = model_.buffers[static_cast<std::size_t>(view.buffer)];
    const int stride = accessor.ByteStride(view);
    const int componentSize = tinygltf::GetComponentSizeInBytes(static_cast<std::uint32_t>(accessor.componentType));
    const int components = tinygltf::GetNumComponentsInType(static_cast<std::uint32_t>(accessor.type));
    if (stride <= 0 || componentSize <= 0 || components <= 0) fail(name + ": invalid type or byteStride");
    const std::size_t elementSize = static_cast<std::size_t>(componentSize) * static_cast<std::size_t>(components);
    const std::size_t viewEnd = view.byteOffset + view.byteLength;
    if (viewEnd < view.byteOffset || viewEnd > buffer.data.size())
      fail(name + ": bufferView " + std::to_string(accessor.bufferView) + " reaches past the end of its buffer");
    View result;
    result.count = accessor.count;
    result.stride = static_cast<std::size_t>(stride);
    result.componentType = accessor.componentType;
    if (accessor.count > 0) {
      const std::size_t start = view.byteOffset + accessor.byteOffset;
      const std::size_t last = (accessor.count - 1);
      if (last > (std::numeric_limits<std::size_t>::max() - start - elementSize) / result.stride ||
          start + last * result.stride + elementSize > viewEnd)
        fail(name + ": " + std::to_string(accessor.count) + " elements reach past the end of bufferView " +
             std::to_string(accessor.bufferView));
      result.data = buffer.data.data() + start;
    }
    return result;
  }

  void appendPrimitive(const tinygltf::Primitive& primitive, const std::string& what, const Eigen::Matrix4d& world) {
    const int mode = primitive.mode < 0 ? TINYGLTF_MODE_TRIANGLES : primitive.mode;
    if (mode != TINYGLTF_MODE_TRIANGLES && mode != TINYGLTF_MODE_TRIANGLE_STRIP && mode != TINYGLTF_MODE_TRIANGLE_FAN) {
      ++skippedPrimitives_;
      return;
    }
    ++triangularPrimitives_;
    const auto position = primitive.attributes.find("POSITION");
    if (position == primitive.attributes.end()) fail(what + ": no POSITION attribute");
    const tinygltf::Accessor* positionAccessor =
        position->second >= 0 && position->second < static_cast<int>(model_.accessors.size())
            ? &model_.accessors[static_cast<std::size_t>(position->second)]
            : nullptr;
    if (positionAccessor &&
        (positionAccessor->type != TINYGLTF_TYPE_VEC3 || positionAccessor->componentType != TINYGLTF_COMPONENT_TYPE_FLOAT))
      fail(what + ": POSITION must be a float VEC3 accessor");
    const View positions = accessorView(position->second, what + " POSITION");

    const std::size_t base = mesh_.positions.size();
    if (positions.count > std::numeric_limits<std::uint32_t>::max() - base) fail("too many vertices");
    mesh_.positions.reserve(base + positions.count);
    for (std::size_t v = 0; v < positions.count; ++v) {
      float p[3];
      std::memcpy(p, positions.data + v * positions.stride, sizeof p);
      const Eigen::Vector4d q = world * Eigen::Vector4d(p[0], p[1], p[2], 1.0);
      mesh_.positions.push_back(q.head<3>().cast<float>());
    }

    // The corner list: the index accessor, or 0..count-1 for a non-indexed primitive.
    std::vector<std::uint32_t> corners;
    if (primitive.indices >= 0) {
      const tinygltf::Accessor* indexAccessor = primitive.indices < static_cast<int>(model_.accessors.size())
                                                    ? &model_.accessors[static_cast<std::size_t>(primitive.indices)]
                                                    : nullptr;
      if (indexAccessor && indexAccessor->type != TINYGLTF_TYPE_SCALAR) fail(what + ": indices must be a SCALAR accessor");
      const View indices = accessorView(primitive.indices, what + " indices");
      corners.resize(indices.count);
      for (std::size_t k = 0; k < indices.count; ++k) {
        const unsigned char* at = indices.data + k * indices.stride;
        std::uint32_t index = 0;
        switch (indices.componentType) {
          case TINYGLTF_COMPONENT_TYPE_UNSIGNED_BYTE: index = *at; break;
          case TINYGLTF_COMPONENT_TYPE_UNSIGNED_SHORT: {
            std::uint16_t i16;
            std::memcpy(&i16, at, 2);
            index = i16;
            break;
          }
          case TINYGLTF_COMPONENT_TYPE_UNSIGNED_INT: std::memcpy(&index, at, 4); break;
          default: fail(what + ": indices must be unsigned byte, short or int");
        }
        if (index >= positions.count)
          fail(what + ": index " + std::to_string(index) + " is out of range (" + std::to_string(positions.count) + " vertices)");
        corners[k] = index;
      }
    } else {
      corners.resize(positions.count);
      for (std::size_t k = 0; k < corners.size(); ++k) corners[k] = static_cast<std::uint32_t>(k);
    }

    const auto at = [&](std::size_t k) { return static_cast<std::uint32_t>(base + corners[k]); };
    if (mode == TINYGLTF_MODE_TRIANGLES) {
      if (corners.size() % 3 != 0) fail(what + ": " + std::to_string(corners.size()) + " corners is not a multiple of 3");
      for (std::size_t k = 0; k < corners.size(); k += 3) mesh_.triangles.push_back({at(k), at(k + 1), at(k + 2)});
    } else if (mode == TINYGLTF_MODE_TRIANGLE_STRIP) {
      // Triangle i is (i, i + 1 + i % 2, i + 2 - i % 2): every other one flipped.
      for (std::size_t k = 0; k + 2 < corners.size(); ++k)
        mesh_.triangles.push_back({at(k), at(k + 1 + k % 2), at(k + 2 - k % 2)});
    } else {
      // Triangle i is (i + 1, i + 2, 0).
      for (std::size_t k = 1; k + 1 < corners.size(); ++k) mesh_.triangles.push_back({at(k), at(k + 1), at(0)});
    }
  }

  const std::filesystem::path& path_;
  const tinygltf::Model& model_;
  Mesh mesh_;
  std::vector<bool> visiting_;
  std::size_t triangularPrimitives_ = 0;
  std::size_t skippedPrimitives_ = 0;
};

/// tinygltf's reader for external buffers, through the input gate (a .bin that is a FIFO
/// or /dev/zero is refused instead of hanging or filling memory).
bool readBufferThroughGate(std::vector<unsigned char>* out, std::string* error, const std::string& path, void*) {
  try {
    const InputFile file(path, "buffer '" + path + "'", std::numeric_limits<std::uint32_t>::max());
    const std::string bytes = file.readAll();
    out->assign(bytes.begin(), bytes.end());
    return true;
  } catch (const std::exception& e) {
    if (error) *error += e.what();
    return false;
  }
}

}  // namespace

Mesh loadGltf(const std::filesystem::path& path, const std::string& bytes, bool binary) {
  // Read by loadMesh rather than by tinygltf, so that the JSON's depth is checked first.
  if (jsonNestedDeeperThan(binary ? glbJsonChunk(bytes) : std::string_view(bytes), kMaxJsonDepth))
    throw MeshIoError("mesh '" + path.string() + "': JSON nested more than " + std::to_string(kMaxJsonDepth) + " levels deep");

  tinygltf::TinyGLTF loader;
  loader.SetImageLoader(skipImage, nullptr);
  loader.SetFsCallbacks(
      {&tinygltf::FileExists, &tinygltf::ExpandFilePath, &readBufferThroughGate, &tinygltf::WriteWholeFile, nullptr});
  tinygltf::Model model;
  std::string error;
  std::string warning;
  const std::string folder = path.parent_path().string();  // where external buffers are found
  const auto* data = reinterpret_cast<const unsigned char*>(bytes.data());
  const bool ok =
      binary ? loader.LoadBinaryFromMemory(&model, &error, &warning, data,
                                           static_cast<unsigned int>(std::min<std::size_t>(bytes.size(), 0xFFFFFFFFu)), folder)
             : loader.LoadASCIIFromString(&model, &error, &warning, bytes.data(),
                                          static_cast<unsigned int>(std::min<std::size_t>(bytes.size(), 0xFFFFFFFFu)), folder);
  if (!ok) {
    while (!error.empty() && (error.back() == '\n' || error.back() == ' ')) error.pop_back();
    throw MeshIoError("mesh '" + path.string() + "': not a valid " + (binary ? "GLB" : "glTF") + " file" +
                      (error.empty() ? std::string() : ": " + error));
  }
  return GltfReader(path, model).read();
}

}  // namespace posemls::detail
