#pragma once
// Private to core: the skinned export's encoding step (see exportGltf): the weights
// fitted to the bake, the joints, and the corrective targets in rest space.

#include <vector>

#include "export/gltf_writer.h"
#include "posemls/export/gltf_export.h"

namespace posemls::detail {

struct SkinEncoding {
  SkinWeights weights;
  std::vector<Eigen::Affine3f> transforms;  ///< frames x joints: the skinning matrices of the baked frames
  GltfSkin skin;                            ///< points at `weights`: keep this object where it is
  MorphTargets correctives;                 ///< rest-space targets; none without correctives
  Mesh base;  ///< the skinned mesh as written: the rest mesh plus what finishCorrectives moved out of the targets
  double correctiveBound = 0.0;  ///< the rest-space bound the correctives were fitted to
  double fitSeconds = 0.0;
  bool refined = false;  ///< the joints' transforms were refined by the fit
};

/// Throws ExportError (starting with `context`) if `rig` cannot be a skin (fewer than 2
/// handles) or the influences are not 4 or 8. (No valid rig has more handles than a
/// vertex can reference: kMaxRigHandles <= kMaxSkinJoints.)
void checkSkinnable(const Rig& rig, const SkinExportOptions& options, const std::string& context);

/// Fits the weights of `rest` to `baked` (the bake of `clips` posing `rig` with `deformer`), and with
/// correctives the compressed rest-space targets whose skinned result is within `bound`
/// (capped at `maxTargets`). Progress in [0, 1]; throws Cancelled.
void encodeSkin(SkinEncoding& out, const Mesh& rest, const Deformer& deformer, const Rig& rig,
                const std::vector<const Clip*>& clips, const BakedAnimation& baked, const SkinExportOptions& options,
                double bound, std::size_t maxTargets, const ProgressCallback& progress);

/// The correctives as written (after dropping negligible deltas): their weights in
/// [0, 1] (weightsIntoUnitRange; `base` takes the offset) and their deltas on the SHORT
/// grid where they fit. Sets `base` (the rest mesh without correctives).
void finishCorrectives(SkinEncoding& encoding, const Mesh& rest);

/// The skinned error over the baked frames: `base` with the correctives, as written.
SkinError skinnedError(const SkinEncoding& encoding, const BakedAnimation& baked);

}  // namespace posemls::detail
