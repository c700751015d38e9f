#pragma once
// Private to core: builds the glTF document of an export with tinygltf and writes it.

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <filesystem>
#include <span>
#include <string>
#include <vector>

#include "posemls/export/morph_targets.h"
#include "posemls/export/skin_fit.h"
#include "posemls/mesh/mesh.h"

namespace posemls::detail {

/// One handle as an animated node: its transform at each baked frame, in world space
/// (an empty node under "rig") or relative to its parent joint (a skin's joint).
struct HandleNodeTrack {
  std::string name;
  int parent = -1;  ///< the parent's index among the handle nodes; -1: a child of the "rig" node
  std::vector<Eigen::Vector3f> translation;
  std::vector<Eigen::Quaternionf> rotation;  ///< unit
  std::vector<Eigen::Vector3f> scale;
};

/// One clip's animation: its keyframe times, its rows of the targets' weights, and its
/// handle nodes' transforms.
struct GltfAnimation {
  std::string name;
  std::vector<float> times;              ///< seconds, increasing, one per baked frame of the clip
  std::size_t firstFrame = 0;            ///< the row of targets->weights of times[0]
  std::vector<HandleNodeTrack> handles;  ///< one per handle node (each one sample per time); empty: none
};

/// A skin on the mesh: the handle nodes are its joints (in the same order).
struct GltfSkin {
  const SkinWeights* weights = nullptr;       ///< JOINTS_n / WEIGHTS_n, 4 influences per set
  std::vector<Eigen::Affine3f> inverseBinds;  ///< one per joint
};

/// Everything one export file holds.
struct GltfScene {
  std::string meshName;
  const Mesh* rest = nullptr;
  const std::vector<Eigen::Vector3f>* restNormals = nullptr;  ///< unit; nullptr or empty: none (points)
  const MorphTargets* targets = nullptr;                      ///< may hold no target
  std::vector<HandleNodeTrack> handleRest;  ///< the handle nodes (one sample each: their initial transform); empty: none
  std::vector<GltfAnimation> animations;    ///< one per clip; empty: a still scene
  const GltfSkin* skin = nullptr;           ///< nullptr: no skin
  /// KHR_mesh_quantization: normals as normalized bytes, and the targets whose deltas are
  /// on the SHORT grid (roundDeltasToShorts) as normalized shorts.
  bool quantized = false;
};

struct EncodedGltf {
  std::string glb;                  ///< the whole file as GLB
  std::size_t sparseAccessors = 0;  ///< target accessors written sparse
};

/// The scene as a GLB byte string. Targets whose non-zero deltas are few are stored as
/// sparse accessors (whichever is smaller). Throws ExportError if tinygltf fails.
EncodedGltf encodeGlb(const GltfScene& scene);

/// Writes `glb` to `path`: as is for .glb; for .gltf, its JSON with the buffer's uri set
/// to "<stem>.bin" and the binary chunk in that file beside it (written first), or to
/// "<stem>.1.bin" when the .gltf already at `path` uses "<stem>.bin" (then removed once
/// the new .gltf is in), so that the previous export survives any failure. Each file
/// atomically. Returns the files written. Throws ExportError naming the file.
std::vector<std::filesystem::path> writeGltfFiles(const std::string& glb, const std::filesystem::path& path);

/// The world transforms of `rig`'s handles at each of `frames` of `clip`, as nodes: the
/// translation is the posed head, the rotation is the nearest rotation of the posed
/// frame (a bone's local +Y runs from head to tail, as Blender's bones), the scale its
/// stretch along the node's axes.
std::vector<HandleNodeTrack> bakeHandleNodes(const struct Rig& rig, const struct Clip& clip, const std::vector<double>& frames);

/// Each handle's joint in its bind (rest) pose, in world space: at the rest head, local
/// +Y along head -> tail. A skin's inverse bind matrices are their inverses.
std::vector<Eigen::Affine3f> jointBindTransforms(const struct Rig& rig);

/// `rig`'s handles as a skin's joints: each one's transform relative to its parent's
/// joint (parent set), one sample per frame of `transforms` (frames x handles: the
/// skinning transforms, identity for the rest pose). Joint j's skinning matrix, its
/// world matrix times its inverse bind, is then the frame's transform j.
std::vector<HandleNodeTrack> jointNodes(const struct Rig& rig, std::span<const Eigen::Affine3f> transforms);

}  // namespace posemls::detail
