#pragma once
// The size of rig validateRig accepts (rig.h), wherever a rig comes from: a file, a
// project or edits in the program.

#include "posemls/mls/handle.h"

namespace posemls {

/// Most handles a rig may have, and the longest parent chain (handles above a handle):
/// tens are usual. The limits keep every walk over the hierarchy (FK, the Outliner's tree
/// view, which lays its items out recursively, mirroring, fitting) fast and within the stack.
inline constexpr int kMaxRigHandles = kMaxHandles;
inline constexpr int kMaxRigDepth = 1000;

}  // namespace posemls
