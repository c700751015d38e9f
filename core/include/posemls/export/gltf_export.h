#pragma once
// glTF 2.0 export of a clip as morph-target animation: one mesh on a named node, its rest
// positions, normals and triangles, morph targets (position and normal deltas), and an
// animation whose channel drives the node's `weights` (LINEAR, times in seconds).
// Optionally the handles as animated empty nodes (translation, rotation, scale) so the
// rig can be seen in Blender. Written as .glb, or as .gltf with a .bin beside it.

#include <filesystem>
#include <string>
#include <vector>

#include "posemls/animation/animation.h"
#include "posemls/base/progress.h"
#include "posemls/export/morph_targets.h"
#include "posemls/export/skin_fit.h"
#include "posemls/export/skinned_gltf.h"
#include "posemls/mesh/mesh.h"
#include "posemls/mls/deformer.h"
#include "posemls/rig/rig.h"

namespace posemls {

struct GltfExportOptions {
  TargetEncoding targets = TargetEncoding::Compressed;  ///< compressed: a small basis; per-frame: exact frames
  double maxError = 1e-3;        ///< compressed: largest vertex error, as a fraction of the rest mesh's bounding-box diagonal
  int frameStep = 1;             ///< bake every Nth frame (the end frame always)
  bool normals = true;           ///< write normal deltas in the targets
  bool handles = false;          ///< also write the handles as animated empty nodes
  std::size_t maxTargets = 256;  ///< three.js and mobile GPUs fail beyond 256; 0: no limit
  std::string meshName = "character";  ///< the mesh's node and mesh name
  /// A skin instead of whole-mesh targets (`targets` is then unused; maxError bounds the
  /// correctives, or only warns without them; the handles are the joints).
  SkinExportOptions skin;
};

/// What an export wrote, for the user.
struct ExportReport {
  std::vector<std::filesystem::path> files;  ///< the .glb, or the .gltf then its .bin
  std::size_t frames = 0;                    ///< baked frames, all clips together
  std::size_t animations = 0;                ///< clips written as animations (clips without keys are left out)
  int frameStep = 1;                         ///< the step used (raised from the option to fit the target limit)
  std::size_t targets = 0;                   ///< morph targets written
  std::size_t sparseAccessors = 0;           ///< target accessors stored sparsely
  double maxError = 0.0;                     ///< largest vertex error at the baked frames, as written
  double errorBound = 0.0;                   ///< the bound asked for (compressed), mesh units: maxError x diagonal
  double diagonal = 0.0;                     ///< the rest mesh's bounding-box diagonal
  std::size_t bytes = 0;                     ///< total size of the files written
  double bakeSeconds = 0.0, encodeSeconds = 0.0, writeSeconds = 0.0;
  // A skinned export (options.skin.enabled) also reports:
  std::size_t joints = 0;             ///< joints of the skin (the rig's handles); 0: no skin
  int influences = 0;                 ///< joints per vertex
  double rmsError = 0.0;              ///< root mean square vertex error at the baked frames, mesh units
  double fitSeconds = 0.0;            ///< fitting the weights (and the correctives), part of encodeSeconds
  std::string jointTransforms;        ///< where the joints' animation comes from
  std::vector<std::string> warnings;  ///< limits hit, parts left out; each a sentence
};

/// Bakes `clips` posing `rig` (IK chains included) through the pose path with `deformer`
/// (built on `rest`, its weights `rig`'s: else ExportError), encodes all their frames as one set of
/// morph targets (compressed: one basis for every clip; per-frame: a target per frame of
/// each clip, the limit counting them all) and writes `path` (.glb or .gltf + .bin, by
/// extension) atomically, with one animation per clip. A clip without keys is left out
/// (with a warning); if no clip has keys the file holds the rest mesh without targets or
/// animation. A mesh without triangles is written as points without normals. Throws
/// ExportError naming the file (bad extension or options, no clip, a write failure),
/// Cancelled when `progress` returns false. With options.skin: the rig's handles as a
/// joint hierarchy with one TRS animation per clip (their posed transforms, or rigid ones
/// refined by the fit: fitSkin), weights fitted to the frames of all clips and, with
/// correctives, rest-space morph targets for the residual (KHR_mesh_quantization: see
/// rigs/SCHEMA.md); throws ExportError when no clip has keys or the rig cannot be a skin
/// (fewer than 2 handles).
///
/// The steps, each a function of gltf_export.cpp: plan (every check and choice before any
/// work) -> bake (bakeClips) -> encode (morph targets, or a skin with correctives) ->
/// scene (mesh, targets or skin, handle nodes, animations) -> write (atomic).
ExportReport exportGltf(const Mesh& rest, const Deformer& deformer, const Rig& rig, const std::vector<const Clip*>& clips,
                        const std::filesystem::path& path, const GltfExportOptions& options = {},
                        const ProgressCallback& progress = {});

/// One clip: exportGltf(rest, deformer, rig, {&clip}, path, options, progress).
ExportReport exportGltf(const Mesh& rest, const Deformer& deformer, const Rig& rig, const Clip& clip,
                        const std::filesystem::path& path, const GltfExportOptions& options = {},
                        const ProgressCallback& progress = {});

}  // namespace posemls
