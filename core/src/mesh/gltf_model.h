#pragma once
// Private to core: a glTF / GLB file as tinygltf's model, and the safe reads over it that
// the mesh loader and the skin import share: the scene's nodes walked once each, without
// recursion; node transforms; accessors checked against their buffers.

#include <tiny_gltf.h>

#include <Eigen/Core>
#include <cstddef>
#include <filesystem>
#include <string>
#include <vector>

namespace posemls::detail {

/// Parses a .gltf (`binary` false) or .glb's bytes: the JSON's depth checked first,
/// external buffers read through the input gate, images not decoded. Throws MeshIoError
/// naming `path`.
tinygltf::Model parseGltfModel(const std::filesystem::path& path, const std::string& bytes, bool binary);

/// The deepest node hierarchy a scene may have (a character's skeleton is tens deep).
inline constexpr std::size_t kMaxGltfNodeDepth = 1000;

struct SceneNode {
  int node = -1;
  int parent = -1;  ///< the parent node, -1 for a scene root
  Eigen::Matrix4d world = Eigen::Matrix4d::Identity();
};

/// The nodes of the default scene (the first if none is marked default; every node that
/// is no other's child if the file has no scene), parents before children in depth-first
/// order, each with its world transform. Walked without recursion, each node once, in time
/// linear in the file. Throws MeshIoError starting with `context` for a node that does not
/// exist, a node listed as a child by two parents (or twice by one), a scene root listed
/// twice or that is another node's child, a cycle, a hierarchy deeper than
/// kMaxGltfNodeDepth, or a malformed transform.
std::vector<SceneNode> walkScene(const tinygltf::Model& model, const std::string& context);

/// A node's local transform: its matrix (column-major) or T * R * S.
Eigen::Matrix4d nodeLocalTransform(const tinygltf::Model& model, int index, const std::string& context);

/// Where an accessor's elements lie in its buffer, every element checked to fit.
struct AccessorView {
  const unsigned char* data = nullptr;
  std::size_t stride = 0;
  std::size_t count = 0;
  int componentType = 0;
  int type = 0;
};

/// Throws MeshIoError starting with `context`, naming `what` and the accessor, for an
/// accessor that does not exist, is sparse, has no valid buffer view or buffer, a bad
/// type or stride (negative, or below the element's size), or elements past its view.
AccessorView accessorView(const tinygltf::Model& model, int index, const std::string& what, const std::string& context);

/// The float components of an accessor of `type` (TINYGLTF_TYPE_*) and float components,
/// element after element. Throws MeshIoError as accessorView, and for another type.
std::vector<float> readFloatAccessor(const tinygltf::Model& model, int index, int type, const std::string& what,
                                     const std::string& context);

}  // namespace posemls::detail
