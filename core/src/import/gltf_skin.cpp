#include "posemls/import/gltf_skin.h"

#include <Eigen/Geometry>
#include <algorithm>
#include <limits>
#include <numeric>
#include <set>

#include "import/gltf_scene.h"
#include "posemls/base/errors.h"
#include "posemls/base/input_file.h"
#include "posemls/mesh/geometry.h"
#include "posemls/mesh/mesh_io.h"
#include "posemls/mesh/mesh_queries.h"

namespace posemls {

namespace {

using import_detail::SkinnedScene;

[[noreturn]] void fail(const SkinnedScene& scene, const std::string& problem) { throw MeshIoError(scene.context + ": " + problem); }

}  // namespace

namespace import_detail {

tinygltf::Model parseSkinnedFile(const std::filesystem::path& path, const std::string& context) {
  std::string ext = path.extension().string();
  std::transform(ext.begin(), ext.end(), ext.begin(), [](unsigned char c) { return char(std::tolower(c)); });
  if (ext != ".gltf" && ext != ".glb")
    throw MeshIoError(context + ": a skin is read from a .gltf or .glb file, not '" + ext + "'");
  const InputFile file(path, context, std::numeric_limits<std::uintmax_t>::max());
  return detail::parseGltfModel(path, file.readAll(), ext == ".glb");
}

SkinnedScene skinnedScene(const tinygltf::Model& model, const std::string& context, const Eigen::Matrix3f& frame,
                          std::vector<std::string>& notes) {
  SkinnedScene scene;
  scene.model = &model;
  scene.context = context;
  scene.order = detail::walkScene(model, context);
  scene.parent.assign(model.nodes.size(), -1);
  scene.inScene.assign(model.nodes.size(), 0);
  for (const auto& n : scene.order) scene.parent[std::size_t(n.node)] = n.parent, scene.inScene[std::size_t(n.node)] = 1;
  scene.frame.topLeftCorner<3, 3>() = frame.cast<double>();
  if (model.skins.empty()) fail(scene, "no skin: the file has no skeleton to use as the rig");
  if (model.skins.size() > 1) notes.push_back(std::to_string(model.skins.size() - 1) + " more skins left out (the first is the rig)");
  const tinygltf::Skin& skin = model.skins[0];
  const auto mesh = std::find_if(scene.order.begin(), scene.order.end(), [&](const detail::SceneNode& n) {
    const tinygltf::Node& node = model.nodes[std::size_t(n.node)];
    return node.skin == 0 && node.mesh >= 0;
  });
  if (mesh == scene.order.end()) fail(scene, "skin 0 is used by no mesh of the scene");
  scene.meshWorld = mesh->world;
  if (skin.joints.empty()) fail(scene, "skin 0 has no joints");
  std::set<int> seen;
  for (std::size_t j = 0; j < skin.joints.size(); ++j) {
    const int node = skin.joints[j];
    if (node < 0 || node >= int(model.nodes.size()) || !scene.inScene[std::size_t(node)])
      fail(scene, "skin 0: joint " + std::to_string(j) + " (node " + std::to_string(node) + ") is not in the scene");
    if (!seen.insert(node).second) fail(scene, "skin 0 lists node " + std::to_string(node) + " as a joint twice");
    scene.joints.push_back(node);
  }
  scene.inverseBind.assign(skin.joints.size(), Eigen::Matrix4d::Identity());
  if (skin.inverseBindMatrices >= 0) {
    const std::vector<float> m = detail::readFloatAccessor(model, skin.inverseBindMatrices, TINYGLTF_TYPE_MAT4,
                                                           "skin 0 inverseBindMatrices", context);
    if (m.size() < 16 * skin.joints.size())
      fail(scene, "skin 0 has " + std::to_string(m.size() / 16) + " inverse bind matrices for " + std::to_string(skin.joints.size()) +
                      " joints");
    for (std::size_t j = 0; j < skin.joints.size(); ++j) {
      for (int k = 0; k < 16; ++k) scene.inverseBind[j](k % 4, k / 4) = double(m[16 * j + std::size_t(k)]);
      const double det = scene.inverseBind[j].topLeftCorner<3, 3>().determinant();
      if (!scene.inverseBind[j].allFinite() || !(std::abs(det) > 1e-12))
        fail(scene, "skin 0: the inverse bind matrix of joint " + std::to_string(j) + " cannot be inverted");
    }
  }
  return scene;
}

}  // namespace import_detail

namespace {

std::string uniqueName(std::string name, std::set<std::string>& taken) {
  std::string unique = name;
  for (int k = 2; !taken.insert(unique).second; ++k) unique = name + "." + std::to_string(k);
  return unique;
}

/// The rig: a bone per joint in the bind pose, in the working frame.
Rig rigOf(const SkinnedScene& scene, const Mesh& mesh, const std::string& name) {
  const tinygltf::Model& model = *scene.model;
  const std::size_t count = scene.joints.size();
  std::vector<int> handleOfNode(model.nodes.size(), -1);
  for (std::size_t j = 0; j < count; ++j) handleOfNode[std::size_t(scene.joints[j])] = int(j);
  std::vector<Eigen::Matrix4d> bind(count);
  for (std::size_t j = 0; j < count; ++j) bind[j] = scene.frame * scene.meshWorld * scene.inverseBind[j].inverse();
  const auto headOf = [&](std::size_t j) { return Eigen::Vector3f(bind[j].block<3, 1>(0, 3).cast<float>()); };
  const float diagonal = std::max(boundingBox(mesh.positions).diagonal(), 1e-6f);

  Rig rig;
  rig.name = name;
  std::set<std::string> taken;
  std::vector<std::vector<std::size_t>> children(count);
  for (std::size_t j = 0; j < count; ++j) {
    RigHandle h;
    const std::string& file = model.nodes[std::size_t(scene.joints[j])].name;
    h.name = uniqueName(file.empty() ? "joint_" + std::to_string(scene.joints[j]) : file, taken);
    h.type = HandleType::Ellipsoid;
    // The nearest joint among the node's ancestors (nodes between them are skipped).
    for (int p = scene.parent[std::size_t(scene.joints[j])]; p >= 0; p = scene.parent[std::size_t(p)])
      if (handleOfNode[std::size_t(p)] >= 0) {
        h.parent = handleOfNode[std::size_t(p)];
        break;
      }
    if (h.parent >= 0) children[std::size_t(h.parent)].push_back(j);
    h.head = headOf(j);
    rig.handles.push_back(h);
  }
  // Tails: to the child joint that goes on most as the bone comes in (the spine's chest to
  // the neck, not to a shoulder); for a root, the child most along the joint's own +Y
  // (where exporters put a bone's length). A chain's end goes on along its parent.
  const float minLength = 1e-3f * diagonal;
  std::vector<std::size_t> sceneRank(model.nodes.size(), 0), parentsFirst(count);
  for (std::size_t k = 0; k < scene.order.size(); ++k) sceneRank[std::size_t(scene.order[k].node)] = k;
  std::iota(parentsFirst.begin(), parentsFirst.end(), std::size_t{0});
  std::sort(parentsFirst.begin(), parentsFirst.end(),
            [&](std::size_t a, std::size_t b) { return sceneRank[std::size_t(scene.joints[a])] < sceneRank[std::size_t(scene.joints[b])]; });
  for (std::size_t j : parentsFirst) {
    RigHandle& h = rig.handles[j];
    Eigen::Vector3f onward = bind[j].block<3, 1>(0, 1).cast<float>().normalized();
    if (h.parent >= 0 && (h.head - rig.handles[std::size_t(h.parent)].head).norm() >= minLength)
      onward = (h.head - rig.handles[std::size_t(h.parent)].head).normalized();
    float best = -std::numeric_limits<float>::infinity();
    for (std::size_t c : children[j]) {
      const Eigen::Vector3f to = rig.handles[c].head - h.head;
      if (to.norm() < minLength) continue;
      const float along = to.normalized().dot(onward);
      if (along > best) best = along, h.tail = rig.handles[c].head;
    }
    if (best == -std::numeric_limits<float>::infinity()) {
      Eigen::Vector3f direction = onward;
      float length = 0.05f * diagonal;
      if (h.parent >= 0) {
        const RigHandle& p = rig.handles[std::size_t(h.parent)];
        if ((p.tail - p.head).norm() >= minLength) direction = (p.tail - p.head).normalized(), length = 0.5f * (p.tail - p.head).norm();
      }
      h.tail = h.head + std::max(length, 0.01f * diagonal) * direction;
    }
  }
  // Radii from the mesh's cross-section at each bone's middle.
  const TriangleGrid grid(mesh);
  for (RigHandle& h : rig.handles) {
    const Eigen::Vector3f axis = (h.tail - h.head).normalized();
    const float length = (h.tail - h.head).norm();
    h.radius = sectionRadius(grid, 0.5f * (h.head + h.tail), axis, std::max(length, 0.05f * diagonal), std::max(0.2f * length, 0.005f * diagonal));
  }
  validateRig(rig, scene.context);
  return rig;
}

}  // namespace

bool gltfHasSkin(const std::filesystem::path& path) {
  try {
    return !import_detail::parseSkinnedFile(path, "mesh '" + path.string() + "'").skins.empty();
  } catch (const std::exception&) {
    return false;
  }
}

SkinImport importGltfSkin(const std::filesystem::path& path, const Eigen::Matrix3f& frame, double fps) {
  if (!(fps > 0.0) || !std::isfinite(fps)) throw MeshIoError("mesh '" + path.string() + "': the clips' fps must be > 0");
  const tinygltf::Model model = import_detail::parseSkinnedFile(path, "mesh '" + path.string() + "'");
  SkinImport result;
  const SkinnedScene scene = import_detail::skinnedScene(model, "mesh '" + path.string() + "'", frame, result.notes);
  Mesh mesh = loadMesh(path);
  for (Eigen::Vector3f& p : mesh.positions) p = frame * p;
  const std::string skinName = model.skins[0].name;
  result.rig = rigOf(scene, mesh, skinName.empty() ? path.stem().string() : skinName);
  result.clips = import_detail::sampleAnimations(scene, result.rig, fps, result.notes);
  return result;
}

}  // namespace posemls
