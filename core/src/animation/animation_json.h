#pragma once
// Animation clips as JSON (rigs/SCHEMA.md, "Animation clip"), embedded in project files.

#include <nlohmann/json.hpp>
#include <string>

#include "posemls/animation/animation.h"

namespace posemls {

/// The clip as a JSON object: {"name", "fps", "start", "end", "loop", "tracks": {handle:
/// {"translation": [keys], "rotation": [keys], "scale": [keys]}}}, each key {"frame",
/// "value", "interpolation"}; quaternions [x, y, z, w], scale [along, across]; empty
/// channels are left out. Numbers are written as the shortest text that reads back to the
/// same float or double, so clipFromJson(clipToJson(c)) samples identically to c.
/// Throws ProjectError ("clip 'NAME': ...", from validateClip) for a clip that would not
/// read back (NaN, zero quaternion, unsorted keys...).
nlohmann::json clipToJson(const Clip& clip);

/// Reads a clip. Throws ProjectError whose message starts with `where` (e.g.
/// "project 'wave.posemls'") and names the clip, the track, the channel's key and the
/// field: "project 'wave.posemls': clip 'wave': track 'forearm.L': rotation key 3: field
/// 'frame': expected a number". Rejects a missing or mistyped field, a non-finite number or
/// one too large for a float, fps <= 0, end < start, keys not in increasing frame order
/// (they are not sorted silently), an unknown interpolation or channel name, a zero
/// quaternion (others are normalised) and a non-positive scale. Optional fields: fps (30),
/// start (0), end (60), loop (false), tracks (none), interpolation ("bezier").
Clip clipFromJson(const nlohmann::json& json, const std::string& where);

}  // namespace posemls
