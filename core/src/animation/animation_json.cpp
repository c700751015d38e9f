#include "animation/animation_json.h"

#include <charconv>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <limits>
#include <string_view>

#include "posemls/base/errors.h"

namespace posemls {

namespace {

using nlohmann::json;

std::string formatNumber(double v) {
  char buffer[32];
  std::snprintf(buffer, sizeof buffer, "%g", v);
  return buffer;
}

/// A double as JSON: an integer when it is one (frames are mostly whole), else as is
/// (nlohmann writes the shortest text that reads back to the same double).
json numberJson(double v) {
  if (v == std::trunc(v) && std::abs(v) < 1e15) return json(static_cast<std::int64_t>(v));
  return json(v);
}

/// A float as JSON: the shortest decimal that reads back to the same float (0.1f as 0.1,
/// not 0.10000000149011612), checked; the exact double otherwise. The text goes through
/// nlohmann's parser, which (unlike strtod) ignores the C locale's decimal separator.
json floatJson(float v) {
  char text[32];
  const auto written = std::to_chars(text, text + sizeof text, v);
  if (written.ec == std::errc()) {
    const json shortest = json::parse(std::string_view(text, static_cast<std::size_t>(written.ptr - text)), nullptr, false);
    if (shortest.is_number() && static_cast<float>(shortest.get<double>()) == v) return numberJson(shortest.get<double>());
  }
  return numberJson(static_cast<double>(v));
}

template <class V>
json vectorJson(const V& v) {
  json out = json::array();
  for (int i = 0; i < v.size(); ++i) out.push_back(floatJson(v[i]));
  return out;
}

json valueJson(const Eigen::Vector3f& v) { return vectorJson(v); }
json valueJson(const Eigen::Vector2f& v) { return vectorJson(v); }
json valueJson(const Eigen::Quaternionf& q) { return vectorJson(Eigen::Vector4f(q.x(), q.y(), q.z(), q.w())); }

template <class K>
json keysJson(const std::vector<K>& keys) {
  json out = json::array();
  for (const K& k : keys) {
    json key = {
        {"frame", numberJson(k.frame)}, {"value", valueJson(k.value)}, {"interpolation", interpolationName(k.interpolation)}};
    if (k.handles != KeyHandleType::AutoClamped) key["handles"] = keyHandleTypeName(k.handles);  // old readers: unchanged
    if (k.handles == KeyHandleType::Aligned) key["slope"] = vectorJson(k.slopeOut);
    if (k.handles == KeyHandleType::Free) {
      key["slope_in"] = vectorJson(k.slopeIn);
      key["slope_out"] = vectorJson(k.slopeOut);
    }
    out.push_back(key);
  }
  return out;
}

// ---- reading ------------------------------------------------------------------------------

double readDouble(const json& value, const std::string& field, const std::string& where) {
  if (!value.is_number()) throw ProjectError(where + ": field '" + field + "': expected a number");
  const double v = value.get<double>();
  if (!std::isfinite(v)) throw ProjectError(where + ": field '" + field + "': value is not finite (NaN or Inf)");
  return v;
}

float readFloat(const json& value, const std::string& field, const std::string& where) {
  const double v = readDouble(value, field, where);
  if (std::abs(v) > std::numeric_limits<float>::max())
    throw ProjectError(where + ": field '" + field + "': value " + formatNumber(v) + " is too large");
  return static_cast<float>(v);
}

template <int Size>
Eigen::Matrix<float, Size, 1> readVector(const json& value, const std::string& field, const std::string& where) {
  if (!value.is_array() || value.size() != Size)
    throw ProjectError(where + ": field '" + field + "': expected an array of " + std::to_string(Size) + " numbers");
  Eigen::Matrix<float, Size, 1> out;
  for (int i = 0; i < Size; ++i) out[i] = readFloat(value[i], field, where);
  return out;
}

double optionalDouble(const json& object, const char* field, double fallback, const std::string& where) {
  return object.contains(field) ? readDouble(object[field], field, where) : fallback;
}

Eigen::Vector3f readValue(const json& value, const std::string& where, const Eigen::Vector3f*) {
  return readVector<3>(value, "value", where);
}

Eigen::Quaternionf readValue(const json& value, const std::string& where, const Eigen::Quaternionf*) {
  const Eigen::Vector4f q = readVector<4>(value, "value", where);  // file order x, y, z, w
  const float n2 = q.squaredNorm();
  if (!(n2 > 1e-24f)) throw ProjectError(where + ": field 'value': quaternion has zero length");
  const Eigen::Quaternionf out(q[3], q[0], q[1], q[2]);
  // Unit within 1e-5 is kept bit for bit (as insertKey does), so a round trip changes nothing.
  return std::abs(n2 - 1.0f) <= 1e-5f ? out : out.normalized();
}

Eigen::Vector2f readValue(const json& value, const std::string& where, const Eigen::Vector2f*) {
  Eigen::Vector2f s;
  if (value.is_number()) {
    s.setConstant(readFloat(value, "value", where));
  } else if (value.is_array() && value.size() == 2) {
    s = readVector<2>(value, "value", where);
  } else {
    throw ProjectError(where + ": field 'value': expected a number or an array of 2 numbers");
  }
  if (!(s.minCoeff() > 0.0f)) throw ProjectError(where + ": field 'value': scale must be positive");
  return s;
}

/// The key's optional "handles" type and the slopes it needs (absent: auto-clamped).
template <class K>
void readHandles(const json& entry, K& key, const std::string& label) {
  if (!entry.contains("handles")) return;
  const json& name = entry["handles"];
  const auto type = name.is_string() ? keyHandleTypeFromName(name.get<std::string>()) : std::nullopt;
  if (!type) throw ProjectError(label + ": field 'handles': expected \"auto_clamped\", \"aligned\", \"free\" or \"vector\"");
  key.handles = *type;
  constexpr int size = K::Slope::RowsAtCompileTime;
  const auto slope = [&](const char* field) {
    if (!entry.contains(field))
      throw ProjectError(label + ": missing field '" + field + "' (\"" + keyHandleTypeName(*type) + "\" handles need it)");
    return readVector<size>(entry[field], field, label);
  };
  if (key.handles == KeyHandleType::Aligned) key.slopeIn = key.slopeOut = slope("slope");
  if (key.handles == KeyHandleType::Free) {
    key.slopeIn = slope("slope_in");
    key.slopeOut = slope("slope_out");
  }
}

template <class K>
std::vector<K> readKeys(const json& array, const char* channel, const std::string& where) {
  if (!array.is_array()) throw ProjectError(where + ": field '" + channel + "': expected an array of keys");
  std::vector<K> keys;
  keys.reserve(array.size());
  for (std::size_t i = 0; i < array.size(); ++i) {
    const std::string label = where + ": " + channel + " key " + std::to_string(i);
    const json& entry = array[i];
    if (!entry.is_object()) throw ProjectError(label + ": expected an object");
    K key;
    if (!entry.contains("frame")) throw ProjectError(label + ": missing field 'frame'");
    key.frame = readDouble(entry["frame"], "frame", label);
    if (!keys.empty() && !(key.frame > keys.back().frame + kFrameEpsilon))
      throw ProjectError(label + ": field 'frame': " + formatNumber(key.frame) + " is not after the previous key's frame " +
                         formatNumber(keys.back().frame) + " (keys must be in increasing frame order)");
    if (!entry.contains("value")) throw ProjectError(label + ": missing field 'value'");
    key.value = readValue(entry["value"], label, static_cast<const decltype(key.value)*>(nullptr));
    if (entry.contains("interpolation")) {
      const json& name = entry["interpolation"];
      if (!name.is_string()) throw ProjectError(label + ": field 'interpolation': expected a string");
      const auto interpolation = interpolationFromName(name.get<std::string>());
      if (!interpolation)
        throw ProjectError(label + ": field 'interpolation': expected \"constant\", \"linear\" or \"bezier\", got \"" +
                           name.get<std::string>() + "\"");
      key.interpolation = *interpolation;
    }
    readHandles(entry, key, label);
    keys.push_back(key);
  }
  return keys;
}

HandleTrack readTrack(const json& entry, const std::string& where) {
  if (!entry.is_object()) throw ProjectError(where + ": expected an object");
  HandleTrack track;
  for (const auto& [field, value] : entry.items()) {
    if (field == "translation") {
      track.translation = readKeys<TranslationKey>(value, "translation", where);
    } else if (field == "rotation") {
      track.rotation = readKeys<RotationKey>(value, "rotation", where);
    } else if (field == "scale") {
      track.scale = readKeys<ScaleKey>(value, "scale", where);
    } else {
      throw ProjectError(where + ": unknown field '" + field + "' (expected \"translation\", \"rotation\" or \"scale\")");
    }
  }
  return track;
}

}  // namespace

json clipToJson(const Clip& clip) {
  validateClip(clip, "");
  json tracks = json::object();
  for (const auto& [name, track] : clip.tracks) {
    json out = json::object();
    if (!track.translation.empty()) out["translation"] = keysJson(track.translation);
    if (!track.rotation.empty()) out["rotation"] = keysJson(track.rotation);
    if (!track.scale.empty()) out["scale"] = keysJson(track.scale);
    tracks[name] = out;
  }
  return {{"name", clip.name},
          {"fps", numberJson(clip.fps)},
          {"start", numberJson(clip.startFrame)},
          {"end", numberJson(clip.endFrame)},
          {"loop", clip.loop},
          {"tracks", tracks}};
}

Clip clipFromJson(const json& doc, const std::string& where) {
  if (!doc.is_object()) throw ProjectError(where + ": clip: expected an object");
  if (!doc.contains("name") || !doc["name"].is_string()) throw ProjectError(where + ": clip: field 'name': expected a string");
  Clip clip;
  clip.name = doc["name"].get<std::string>();
  const std::string label = where + ": clip '" + clip.name + "'";
  clip.fps = optionalDouble(doc, "fps", clip.fps, label);
  if (!(clip.fps >= kMinFps && clip.fps <= kMaxFps))
    throw ProjectError(label + ": field 'fps': must be from " + formatNumber(kMinFps) + " to " + formatNumber(kMaxFps) + ", got " +
                       formatNumber(clip.fps));
  clip.startFrame = optionalDouble(doc, "start", clip.startFrame, label);
  clip.endFrame = optionalDouble(doc, "end", clip.endFrame, label);
  if (clip.endFrame < clip.startFrame)
    throw ProjectError(label + ": field 'end': " + formatNumber(clip.endFrame) + " is before the start frame " +
                       formatNumber(clip.startFrame));
  if (doc.contains("loop")) {
    if (!doc["loop"].is_boolean()) throw ProjectError(label + ": field 'loop': expected true or false");
    clip.loop = doc["loop"].get<bool>();
  }
  if (doc.contains("tracks")) {
    const json& tracks = doc["tracks"];
    if (!tracks.is_object()) throw ProjectError(label + ": field 'tracks': expected an object of handle names");
    for (const auto& [name, entry] : tracks.items()) {
      const std::string trackWhere = label + ": track '" + name + "'";
      if (name.empty()) throw ProjectError(trackWhere + ": handle name is empty");
      clip.tracks[name] = readTrack(entry, trackWhere);
    }
  }
  return clip;
}

}  // namespace posemls
