#pragma once
// A rigged glTF character (issue 35): its first skin becomes the rig and its animations
// clips. Each joint is a bone from it to its child (a chain's end along its parent's
// direction), named as in the file, its radius from the mesh's cross-section; the rest
// pose is the bind pose (the inverse bind matrices); each animation's translation,
// rotation and scale channels (linear, step or cubic spline) are sampled into keys at
// every frame. The character is then posed and played by MLS, not by the file's weights.

#include <Eigen/Core>
#include <filesystem>
#include <string>
#include <vector>

#include "posemls/animation/animation.h"
#include "posemls/rig/rig.h"

namespace posemls {

struct SkinImport {
  Rig rig;
  std::vector<Clip> clips;          ///< one per animation, in the file's order (none: the file has none)
  std::vector<std::string> notes;   ///< what was left out, one line each (a second skin, morph weights)
};

/// The frames of an imported animation at most (a minute at 30 fps is 1,800).
inline constexpr double kMaxImportedFrames = 1e6;

/// Whether the glTF / GLB file at `path` has a skin (false for a file that cannot be read).
bool gltfHasSkin(const std::filesystem::path& path);

/// Reads the first skin of `path` (.gltf or .glb) as a rig and its animations as clips at
/// `fps`, in the frame of loadMesh's positions turned by `frame` (a project's working
/// frame: workingFrameRotation). Throws MeshIoError naming the file: no skin, a skin no
/// mesh of the scene uses, a joint not in the scene or listed twice, inverse bind matrices
/// that are too few or cannot be inverted, an animation channel aimed at a node that does
/// not exist, a sampler whose times do not increase or whose outputs do not match them,
/// an animation longer than kMaxImportedFrames.
SkinImport importGltfSkin(const std::filesystem::path& path, const Eigen::Matrix3f& frame = Eigen::Matrix3f::Identity(),
                          double fps = 30.0);

}  // namespace posemls
