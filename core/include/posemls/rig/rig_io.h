#pragma once
// Rig and pose files (rigs/SCHEMA.md): "posemls-rig" and "posemls-pose" JSON.

#include <filesystem>
#include <string>

#include "posemls/rig/pose.h"
#include "posemls/rig/rig.h"

namespace posemls {

/// Reads a rig file. Throws RigError naming the file and the handle: a missing or bad
/// field, an unknown parent, a cycle, a duplicate name, a NaN, a non-positive radius,
/// a wrong format or an unsupported version.
Rig loadRig(const std::filesystem::path& path);

/// Parses rig JSON text; `source` names it in error messages (e.g. a file name).
Rig rigFromJsonText(const std::string& text, const std::string& source);

/// The rig as JSON text (the file format).
std::string rigToJsonText(const Rig& rig);

/// Writes a rig file atomically. Throws RigError naming the file on failure.
void saveRig(const Rig& rig, const std::filesystem::path& path);

/// Reads a pose file for `rig`: handles not named stay at rest. Throws RigError naming
/// the file and the handle: an unknown handle, a zero-length quaternion, a NaN, a bad
/// scale, a wrong format or version.
Pose loadPose(const std::filesystem::path& path, const Rig& rig);

/// Parses pose JSON text for `rig`; `source` names it in error messages.
Pose poseFromJsonText(const std::string& text, const Rig& rig, const std::string& source);

/// The pose as JSON text: only handles away from rest are written.
std::string poseToJsonText(const Pose& pose, const Rig& rig);

/// Writes a pose file atomically. Throws RigError naming the file on failure.
void savePose(const Pose& pose, const Rig& rig, const std::filesystem::path& path);

}  // namespace posemls
