#pragma once
// The rig's JSON object form ("posemls-rig", rigs/SCHEMA.md), shared by the rig file
// (rig_io.cpp) and any file that embeds a rig (the project file).

#include <nlohmann/json.hpp>
#include <string>

#include "posemls/rig/rig.h"

namespace posemls {

/// The newest rig version this build writes and reads (it reads 1 to this).
inline constexpr int kRigFormatVersion = 1;

/// The rig as a JSON object: "format", "version", "name", "symmetry" (when not the
/// default x = 0), "settings" (when any is set) and "handles". Does not validate.
nlohmann::json rigToJson(const Rig& rig);

/// Reads a rig object and validates it (validateRig). "format" and "version" are checked
/// when present (an embedded rig may leave them out). Throws RigError whose message starts
/// with `where` (e.g. "rig 'arm.json'" or "project 'shot.json': rig") and names the
/// handle and field: a missing or mistyped field, an unknown parent or mirror, a cycle, a
/// duplicate name, a bad colour, plane or setting.
Rig rigFromJson(const nlohmann::json& object, const std::string& where);

}  // namespace posemls
