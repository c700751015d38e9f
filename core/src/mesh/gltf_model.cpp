// glTF / GLB reading through tinygltf (Debian's shared library: no TINYGLTF_IMPLEMENTATION
// here, the library provides it).

#include "mesh/gltf_model.h"

#include <Eigen/Geometry>
#include <algorithm>
#include <cctype>
#include <set>
#include <system_error>
#include <cstdint>
#include <cstring>
#include <limits>
#include <string_view>

#include <nlohmann/json.hpp>

#include "base/json_depth.h"
#include "posemls/base/errors.h"
#include "posemls/base/input_file.h"

namespace posemls::detail {

namespace {

/// tinygltf turns "extras" and "extensions" into its own values recursively, so a file
/// nested a million deep overflows the stack: deeper JSON than this is refused first.
constexpr std::size_t kMaxJsonDepth = 512;

[[noreturn]] void fail(const std::string& context, const std::string& problem) { throw MeshIoError(context + ": " + problem); }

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

/// What tinygltf may open beside a .gltf: regular files inside its folder (or below), no
/// image at all (PoseMLS uses none). The first refusal is kept for the error message.
struct ExternalFiles {
  std::filesystem::path folder;          ///< canonical
  std::set<std::string> images;          ///< the images' paths as tinygltf joins them
  std::string refused;
};

std::string urlDecoded(const std::string& uri) {
  std::string out;
  for (std::size_t i = 0; i < uri.size(); ++i) {
    if (uri[i] == '%' && i + 2 < uri.size() && std::isxdigit(static_cast<unsigned char>(uri[i + 1])) &&
        std::isxdigit(static_cast<unsigned char>(uri[i + 2]))) {
      out += char(std::stoi(uri.substr(i + 1, 2), nullptr, 16));
      i += 2;
    } else {
      out += uri[i];
    }
  }
  return out;
}

std::string joinedAsTinygltf(const std::string& folder, const std::string& uri) {
  if (folder.empty()) return uri;
  return std::filesystem::path(folder.back() == '/' ? folder + uri : folder + "/" + uri).lexically_normal().string();
}

bool externalFileExists(const std::string& path, void* data) {
  auto& files = *static_cast<ExternalFiles*>(data);
  if (files.images.count(std::filesystem::path(path).lexically_normal().string())) return false;  // never opened
  if (std::filesystem::path(path).is_relative()) return false;  // tinygltf's try in the working folder: not found
  std::error_code error;
  const std::filesystem::path resolved = std::filesystem::weakly_canonical(path, error);
  const auto [end, inside] = std::mismatch(files.folder.begin(), files.folder.end(), resolved.begin(), resolved.end());
  std::string problem;
  if (error || end != files.folder.end()) problem = "'" + path + "' is outside the glTF's folder (" + files.folder.string() + ")";
  else if (!std::filesystem::exists(resolved, error))
    return false;  // tinygltf says "File not found"
  else if (!std::filesystem::is_regular_file(resolved, error))
    problem = "'" + path + "' is not a regular file";
  if (problem.empty()) return true;
  if (files.refused.empty()) files.refused = problem;
  return false;
}

std::string expandNothing(const std::string& path, void*) { return path; }  // no ~ or $VAR expansion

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

std::string nodeName(int index) { return "node " + std::to_string(index); }

// What tinygltf reads past without a word: a negative byteStride becomes 0 (tightly
// packed). The spec makes it an error, so the JSON is read for it first.
void checkRawFields(std::string_view json, const std::string& context, ExternalFiles& files, const std::string& folder) {
  const nlohmann::json root = nlohmann::json::parse(json.begin(), json.end(), nullptr, false);
  if (!root.is_object()) return;  // tinygltf says what is wrong
  if (root.contains("asset") && root["asset"].is_object() && root["asset"].contains("version") && root["asset"]["version"].is_string()) {
    const std::string version = root["asset"]["version"].get<std::string>();
    if (version.rfind("2.", 0) != 0) fail(context, "asset.version '" + version + "': only glTF 2.0 is read");
  }
  // A buffer's absolute URI would be found nowhere else: refused by name, not "not found".
  if (root.contains("buffers") && root["buffers"].is_array())
    for (std::size_t i = 0; i < root["buffers"].size(); ++i) {
      const auto& buffer = root["buffers"][i];
      if (!buffer.is_object() || !buffer.contains("uri") || !buffer["uri"].is_string()) continue;
      const std::string uri = urlDecoded(buffer["uri"].get<std::string>());
      if (uri.rfind("data:", 0) != 0 && (std::filesystem::path(uri).is_absolute() || uri.find("://") != std::string::npos))
        fail(context, "buffer " + std::to_string(i) + "'s URI '" + uri + "' is absolute: external files must lie in the glTF's folder or below");
    }
  if (root.contains("images") && root["images"].is_array())
    for (const auto& image : root["images"])
      if (image.is_object() && image.contains("uri") && image["uri"].is_string())
        files.images.insert(joinedAsTinygltf(folder, urlDecoded(image["uri"].get<std::string>())));
  if (!root.contains("bufferViews") || !root["bufferViews"].is_array()) return;
  const auto& views = root["bufferViews"];
  for (std::size_t i = 0; i < views.size(); ++i) {
    if (!views[i].is_object() || !views[i].contains("byteStride")) continue;
    const auto& stride = views[i]["byteStride"];
    if (!stride.is_number_unsigned())
      fail(context, "bufferView " + std::to_string(i) + " has byteStride " + stride.dump() +
                        " (it must be 4 to 252 and a multiple of the component size)");
  }
}

const char* typeName(int type) {
  switch (type) {
    case TINYGLTF_TYPE_SCALAR: return "SCALAR";
    case TINYGLTF_TYPE_VEC2: return "VEC2";
    case TINYGLTF_TYPE_VEC3: return "VEC3";
    case TINYGLTF_TYPE_VEC4: return "VEC4";
    case TINYGLTF_TYPE_MAT4: return "MAT4";
    default: return "another type";
  }
}

}  // namespace

tinygltf::Model parseGltfModel(const std::filesystem::path& path, const std::string& bytes, bool binary) {
  const std::string context = "mesh '" + path.string() + "'";
  // Read by the caller rather than by tinygltf, so that the JSON's depth is checked first.
  if (jsonNestedDeeperThan(binary ? glbJsonChunk(bytes) : std::string_view(bytes), kMaxJsonDepth))
    fail(context, "JSON nested more than " + std::to_string(kMaxJsonDepth) + " levels deep");
  if (binary && bytes.size() >= 12) {
    std::uint32_t version = 0;
    std::memcpy(&version, bytes.data() + 4, 4);
    if (version != 2) fail(context, "GLB version " + std::to_string(version) + " (only version 2, glTF 2.0, is read)");
  }
  // Where external buffers are found, absolute: every path tinygltf then asks about that is
  // relative is its fallback to the working folder, which is never the glTF's.
  const std::string folder = std::filesystem::absolute(path).parent_path().lexically_normal().string();
  ExternalFiles files;
  std::error_code canonicalError;
  files.folder = std::filesystem::canonical(folder.empty() ? "." : folder, canonicalError);
  checkRawFields(binary ? glbJsonChunk(bytes) : std::string_view(bytes), context, files, folder);
  tinygltf::TinyGLTF loader;
  loader.SetImageLoader(skipImage, nullptr);
  loader.SetFsCallbacks({&externalFileExists, &expandNothing, &readBufferThroughGate, &tinygltf::WriteWholeFile, &files});
  tinygltf::Model model;
  std::string error;
  std::string warning;
  const auto* data = reinterpret_cast<const unsigned char*>(bytes.data());
  const auto size = static_cast<unsigned int>(std::min<std::size_t>(bytes.size(), 0xFFFFFFFFu));
  const bool ok = binary ? loader.LoadBinaryFromMemory(&model, &error, &warning, data, size, folder)
                         : loader.LoadASCIIFromString(&model, &error, &warning, bytes.data(), size, folder);
  if (!files.refused.empty() && !ok) fail(context, "a buffer's URI " + files.refused + ": external files must lie in its folder or below");
  if (!ok) {
    while (!error.empty() && (error.back() == '\n' || error.back() == ' ')) error.pop_back();
    if (error.size() > 300) error = error.substr(0, 300) + "...";  // tinygltf quotes whole data: URIs
    fail(context, std::string("not a valid ") + (binary ? "GLB" : "glTF") + " file" + (error.empty() ? std::string() : ": " + error));
  }
  return model;
}

Eigen::Matrix4d nodeLocalTransform(const tinygltf::Model& model, int index, const std::string& context) {
  const tinygltf::Node& node = model.nodes.at(static_cast<std::size_t>(index));
  Eigen::Matrix4d local = Eigen::Matrix4d::Identity();
  if (!node.matrix.empty()) {
    if (node.matrix.size() != 16) fail(context, nodeName(index) + ": matrix must have 16 numbers");
    for (int k = 0; k < 16; ++k) local(k % 4, k / 4) = node.matrix[static_cast<std::size_t>(k)];
    return local;
  }
  Eigen::Affine3d trs = Eigen::Affine3d::Identity();
  if (!node.translation.empty()) {
    if (node.translation.size() != 3) fail(context, nodeName(index) + ": translation must have 3 numbers");
    trs.translate(Eigen::Vector3d(node.translation[0], node.translation[1], node.translation[2]));
  }
  if (!node.rotation.empty()) {
    if (node.rotation.size() != 4) fail(context, nodeName(index) + ": rotation must have 4 numbers");
    // glTF stores (x, y, z, w); Eigen's constructor takes (w, x, y, z).
    Eigen::Quaterniond q(node.rotation[3], node.rotation[0], node.rotation[1], node.rotation[2]);
    if (!(q.norm() > 0.0)) fail(context, nodeName(index) + ": rotation is not a unit quaternion");
    trs.rotate(q.normalized());
  }
  if (!node.scale.empty()) {
    if (node.scale.size() != 3) fail(context, nodeName(index) + ": scale must have 3 numbers");
    trs.scale(Eigen::Vector3d(node.scale[0], node.scale[1], node.scale[2]));
  }
  return trs.matrix();
}

std::vector<SceneNode> walkScene(const tinygltf::Model& model, const std::string& context) {
  const int count = static_cast<int>(model.nodes.size());
  const auto exists = [&](int n) { return n >= 0 && n < count; };
  // Each node's one parent, from the children lists (the whole file, scene or not).
  std::vector<int> parent(model.nodes.size(), -1);
  for (int n = 0; n < count; ++n) {
    for (const int child : model.nodes[std::size_t(n)].children) {
      if (!exists(child)) fail(context, nodeName(n) + " lists child " + std::to_string(child) + ", which does not exist");
      int& p = parent[std::size_t(child)];
      if (p == n) fail(context, nodeName(n) + " lists child " + std::to_string(child) + " twice: glTF nodes form a tree");
      if (p >= 0)
        fail(context, nodeName(child) + " is a child of both " + std::to_string(p) + " and " + std::to_string(n) +
                          ": glTF nodes form a tree");
      p = n;
    }
  }
  std::vector<int> roots;
  if (!model.scenes.empty()) {
    const int scene = model.defaultScene >= 0 ? model.defaultScene : 0;
    if (scene >= static_cast<int>(model.scenes.size())) fail(context, "the default scene " + std::to_string(scene) + " does not exist");
    roots = model.scenes[std::size_t(scene)].nodes;
  } else {
    for (int n = 0; n < count; ++n)
      if (parent[std::size_t(n)] < 0) roots.push_back(n);
  }
  std::vector<char> listed(model.nodes.size(), 0);
  for (const int root : roots) {
    if (!exists(root)) fail(context, "the scene lists " + nodeName(root) + ", which does not exist");
    if (listed[std::size_t(root)]) fail(context, "the scene lists " + nodeName(root) + " twice");
    if (parent[std::size_t(root)] >= 0)
      fail(context, "the scene lists " + nodeName(root) + " as a root, but it is a child of " +
                        std::to_string(parent[std::size_t(root)]));
    listed[std::size_t(root)] = 1;
  }
  // Depth first with an explicit stack: every node has one parent and the roots none, so
  // no node is reached twice and no cycle is reachable from a root.
  std::vector<SceneNode> order;
  struct Pending {
    int node, parent;
    std::size_t depth;
    Eigen::Matrix4d parentWorld;
  };
  std::vector<Pending> stack;
  for (auto it = roots.rbegin(); it != roots.rend(); ++it) stack.push_back({*it, -1, 1, Eigen::Matrix4d::Identity()});
  while (!stack.empty()) {
    const Pending p = stack.back();
    stack.pop_back();
    if (p.depth > kMaxGltfNodeDepth)
      fail(context, nodeName(p.node) + " is more than " + std::to_string(kMaxGltfNodeDepth) + " levels deep in the scene");
    const Eigen::Matrix4d world = p.parentWorld * nodeLocalTransform(model, p.node, context);
    order.push_back({p.node, p.parent, world});
    const auto& children = model.nodes[std::size_t(p.node)].children;
    for (auto it = children.rbegin(); it != children.rend(); ++it) stack.push_back({*it, p.node, p.depth + 1, world});
  }
  return order;
}

AccessorView accessorView(const tinygltf::Model& model, int index, const std::string& what, const std::string& context) {
  const std::string name = what + " (accessor " + std::to_string(index) + ")";
  if (index < 0 || index >= static_cast<int>(model.accessors.size()))
    fail(context, what + ": accessor " + std::to_string(index) + " does not exist");
  const tinygltf::Accessor& accessor = model.accessors[static_cast<std::size_t>(index)];
  if (accessor.sparse.isSparse) fail(context, name + ": sparse accessors are not supported");
  if (accessor.bufferView < 0 || accessor.bufferView >= static_cast<int>(model.bufferViews.size()))
    fail(context, name + ": no valid bufferView");
  const tinygltf::BufferView& view = model.bufferViews[static_cast<std::size_t>(accessor.bufferView)];
  if (view.buffer < 0 || view.buffer >= static_cast<int>(model.buffers.size())) fail(context, name + ": no valid buffer");
  const tinygltf::Buffer& buffer = model.buffers[static_cast<std::size_t>(view.buffer)];
  const int componentSize = tinygltf::GetComponentSizeInBytes(static_cast<std::uint32_t>(accessor.componentType));
  const int components = tinygltf::GetNumComponentsInType(static_cast<std::uint32_t>(accessor.type));
  if (componentSize <= 0 || components <= 0) fail(context, name + ": invalid componentType or type");
  const std::size_t elementSize = static_cast<std::size_t>(componentSize) * static_cast<std::size_t>(components);
  // The spec: a byteStride is 4 to 252 and a multiple of the component size; none is tight.
  if (view.byteStride != 0 && (view.byteStride < 4 || view.byteStride > 252 || view.byteStride % std::size_t(componentSize) != 0 ||
                               view.byteStride < elementSize))
    fail(context, name + ": bufferView " + std::to_string(accessor.bufferView) + " has byteStride " +
                      std::to_string(static_cast<long long>(view.byteStride)) +
                      " (it must be 4 to 252, a multiple of the component size and at least the element's " +
                      std::to_string(elementSize) + " bytes)");
  const std::size_t stride = view.byteStride != 0 ? view.byteStride : elementSize;
  const std::size_t viewEnd = view.byteOffset + view.byteLength;
  if (viewEnd < view.byteOffset || viewEnd > buffer.data.size())
    fail(context, name + ": bufferView " + std::to_string(accessor.bufferView) + " reaches past the end of its buffer");
  AccessorView result;
  result.count = accessor.count;
  result.stride = stride;
  result.componentType = accessor.componentType;
  result.type = accessor.type;
  if (accessor.count > 0) {
    const std::size_t start = view.byteOffset + accessor.byteOffset;
    const std::size_t last = accessor.count - 1;
    if (start < view.byteOffset || last > (std::numeric_limits<std::size_t>::max() - start - elementSize) / stride ||
        start + last * stride + elementSize > viewEnd)
      fail(context, name + ": " + std::to_string(accessor.count) + " elements reach past the end of bufferView " +
                        std::to_string(accessor.bufferView));
    result.data = buffer.data.data() + start;
  }
  return result;
}

std::vector<float> readFloatAccessor(const tinygltf::Model& model, int index, int type, const std::string& what,
                                     const std::string& context) {
  const AccessorView view = accessorView(model, index, what, context);
  const int components = tinygltf::GetNumComponentsInType(static_cast<std::uint32_t>(type));
  if (view.type != type || view.componentType != TINYGLTF_COMPONENT_TYPE_FLOAT)
    fail(context, what + " (accessor " + std::to_string(index) + "): expected a float " + typeName(type) + " accessor");
  std::vector<float> values(view.count * std::size_t(components));
  for (std::size_t e = 0; e < view.count; ++e)
    std::memcpy(values.data() + e * std::size_t(components), view.data + e * view.stride, sizeof(float) * std::size_t(components));
  return values;
}

}  // namespace posemls::detail
