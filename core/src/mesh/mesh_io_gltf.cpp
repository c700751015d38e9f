// glTF 2.0 / GLB meshes: every triangle primitive of the scene's nodes (mesh/gltf_model.h
// parses the file and walks the scene).

#include "mesh/mesh_io_gltf.h"

#include <Eigen/Geometry>
#include <cstdint>
#include <cstring>
#include <limits>
#include <string>
#include <vector>

#include "mesh/gltf_model.h"
#include "posemls/base/errors.h"

namespace posemls::detail {
namespace {

class GltfReader {
 public:
  GltfReader(const std::filesystem::path& path, const tinygltf::Model& model) : path_(path), model_(model) {}

  Mesh read() {
    for (const SceneNode& n : walkScene(model_, context())) appendNode(n);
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

  using View = AccessorView;
  View accessorView(int index, const std::string& what) const { return detail::accessorView(model_, index, what, context()); }
  std::string context() const { return "mesh '" + path_.string() + "'"; }

  void appendNode(const SceneNode& n) {
    const tinygltf::Node& node = model_.nodes[static_cast<std::size_t>(n.node)];
    if (node.mesh < 0) return;
    if (node.mesh >= static_cast<int>(model_.meshes.size()))
      fail("node " + std::to_string(n.node) + ": mesh " + std::to_string(node.mesh) + " does not exist");
    const tinygltf::Mesh& mesh = model_.meshes[static_cast<std::size_t>(node.mesh)];
    for (std::size_t p = 0; p < mesh.primitives.size(); ++p)
      appendPrimitive(mesh.primitives[p], "mesh " + std::to_string(node.mesh) + " primitive " + std::to_string(p), n.world);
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
  std::size_t triangularPrimitives_ = 0;
  std::size_t skippedPrimitives_ = 0;
};

}  // namespace

Mesh loadGltf(const std::filesystem::path& path, const std::string& bytes, bool binary) {
  const tinygltf::Model model = parseGltfModel(path, bytes, binary);
  return GltfReader(path, model).read();
}

}  // namespace posemls::detail
