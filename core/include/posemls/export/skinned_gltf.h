#pragma once
// Options of a skinned glTF export (see GltfExportOptions::skin): the rig's handles as a
// glTF skin's joints, linear-blend-skinning weights fitted to the baked MLS frames
// (skin_fit.h), and optionally corrective morph targets for what skinning misses.

#include <string>

namespace posemls {

/// What is left after skinning: nothing, or morph targets in rest space (the compressed
/// basis of morph_targets.h) that bring every baked frame within the error bound.
enum class Correctives { None, Compressed };

/// "none" or "compressed".
const char* correctivesName(Correctives correctives);
/// Inverse of correctivesName; throws ExportError listing the valid names.
Correctives correctivesFromName(const std::string& name);

struct SkinExportOptions {
  bool enabled = false;  ///< write a skin instead of whole-mesh morph targets
  int influences = 4;    ///< joints per vertex: 4 (JOINTS_0/WEIGHTS_0, what three.js reads) or 8 (also _1)
  Correctives correctives = Correctives::None;
};

/// The most joints a vertex can reference: JOINTS_n are unsigned shorts.
constexpr std::size_t kMaxSkinJoints = 65536;

}  // namespace posemls
