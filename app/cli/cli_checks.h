#pragma once
// Checks the commands make before they write anything: values the project file can hold
// and read back, outputs that are not the project's own inputs, exports of a size that can
// be made. A refused command writes nothing and exits non-zero.

#include <cstddef>
#include <string>

#include "posemls/export/gltf_export.h"
#include "posemls/project/project.h"

namespace posemls::cli {

/// Frames the commands accept: |frame| <= 1e7 (46 hours at 60 fps).
inline constexpr double kMaxFrame = 1e7;
// Frame rates: core's kMinFps and kMaxFps (animation.h), which every clip keeps.

/// `text` as a frame for `option`; UsageError "option --frame: expected a frame from
/// -1e+07 to 1e+07, got 1e+300" beyond kMaxFrame.
double frameNumber(const std::string& text, const std::string& option);

/// `text` as a frame rate; UsageError "option --fps: expected a frame rate from 0.1 to
/// 1000, got 1e-06" outside [kMinFps, kMaxFps].
double fpsNumber(const std::string& text);

/// Throws Error "cannot write 'OUT': it is the project's mesh (an input of the project);
/// choose another output" when `out` (or, for a .gltf, the .bin buffers beside it) is the
/// project file or its mesh.
void refuseProjectInput(const std::string& out, const Project& project, const std::string& projectPath);

/// Throws ExportError before any work when baking the clips would hold more than 4 GiB
/// of vertex positions (GLB's size limit): "the export would hold about N bytes ...".
void checkExportSize(const std::vector<const Clip*>& clips, std::size_t vertices, const GltfExportOptions& options);

}  // namespace posemls::cli
