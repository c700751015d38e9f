#pragma once
// Private to core/import: a glTF skin's animation as a MotionCapture (gltf_motion.cpp).

#include <filesystem>
#include <string>

#include "posemls/import/motion_capture.h"

namespace posemls::import_detail {

/// Animation `animation` (empty: the first) of the first skin of `path`, sampled at `fps`,
/// the bind pose as the rest. Throws ProjectError starting with `label`.
MotionCapture loadGltfMotion(const std::filesystem::path& path, const std::string& animation, double fps, const std::string& label);

}  // namespace posemls::import_detail
