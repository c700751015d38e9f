#pragma once
// Reading typed fields out of JSON documents with errors that name the file and the
// field: "rig 'arm.json': handle 3 'forearm': field 'radius': expected a number".

#include <Eigen/Core>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <limits>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>
#include <unordered_set>
#include <vector>

#include "base/json_depth.h"
#include "posemls/base/input_file.h"

namespace posemls::json_fields {

using nlohmann::json;

/// Parses JSON text; throws E "<where>: not valid JSON: ..." (where names the file).
template <class E>
json parseText(const std::string& text, const std::string& where) {
  // A depth limit keeps a hostile file (a million nested brackets) from exhausting memory or stack.
  constexpr std::size_t kMaxDepth = 64;
  if (detail::jsonNestedDeeperThan(text, kMaxDepth))
    throw E(where + ": JSON nested more than " + std::to_string(kMaxDepth) + " levels deep");
  json doc;
  // A key twice in one object: nlohmann keeps the last silently, so a hand-edited file
  // would lose its first value on the next save. Refused, naming the key.
  std::vector<std::unordered_set<std::string>> keys;  // per open object, its keys so far
  std::string duplicate;
  const json::parser_callback_t track = [&](int, json::parse_event_t event, json& parsed) {
    if (event == json::parse_event_t::object_start) keys.emplace_back();
    else if (event == json::parse_event_t::object_end && !keys.empty())
      keys.pop_back();
    else if (event == json::parse_event_t::key && !keys.empty() && duplicate.empty()) {
      const std::string& key = parsed.get_ref<const std::string&>();
      if (!keys.back().insert(key).second) duplicate = key;
    }
    return true;
  };
  try {
    doc = json::parse(text, track);
  } catch (const json::exception& e) {
    std::string message = e.what();  // drop nlohmann's "[json.exception.parse_error.101] " tag
    if (const auto tag = message.find("] "); message.rfind("[json.exception", 0) == 0 && tag != std::string::npos)
      message.erase(0, tag + 2);
    throw E(where + ": not valid JSON: " + message);
  }
  if (!duplicate.empty()) throw E(where + ": key '" + duplicate + "' appears twice in one object (one value would be lost)");
  return doc;
}

/// Reads and parses a JSON file; throws E naming it on a missing or irregular file or bad JSON.
template <class E>
json parseFile(const std::filesystem::path& path, const std::string& where) {
  // Through the input gate: regular files only, at most kMaxJsonFileBytes, JSON from the first byte.
  return parseText<E>(withErrorType<E>([&] { return readJsonInputFile(path, where); }), where);
}

/// Throws E unless doc["format"] == format and 1 <= doc["version"] <= maxVersion.
template <class E>
void checkFormat(const json& doc, const std::string& format, int maxVersion, const std::string& where) {
  if (!doc.is_object()) throw E(where + ": expected a JSON object at the top level");
  if (!doc.contains("format") || !doc["format"].is_string() || doc["format"].get<std::string>() != format)
    throw E(where + ": field 'format': expected \"" + format + "\"");
  if (!doc.contains("version") || !doc["version"].is_number_integer()) throw E(where + ": field 'version': expected an integer");
  const int version = doc["version"].get<int>();
  if (version < 1 || version > maxVersion)
    throw E(where + ": field 'version': version " + std::to_string(version) + " is not supported (this build reads 1 to " +
            std::to_string(maxVersion) + ")");
}

template <class E>
float number(const json& value, const std::string& field, const std::string& where) {
  if (!value.is_number()) throw E(where + ": field '" + field + "': expected a number");
  const double v = value.get<double>();
  if (!std::isfinite(v)) throw E(where + ": field '" + field + "': value is not finite (NaN or Inf)");
  // Beyond float range the conversion below would give Inf (as clips' readFloat says too).
  if (std::abs(v) > std::numeric_limits<float>::max()) {
    char text[32];
    std::snprintf(text, sizeof text, "%.17g", v);
    throw E(where + ": field '" + field + "': value " + text + " is too large");
  }
  return static_cast<float>(v);
}

/// A required numeric field of `object`.
template <class E>
float numberField(const json& object, const std::string& field, const std::string& where) {
  if (!object.contains(field)) throw E(where + ": missing field '" + field + "'");
  return number<E>(object[field], field, where);
}

/// A fixed-size numeric array [x, y, ...] of `size` elements.
template <class E, int Size>
Eigen::Matrix<float, Size, 1> vector(const json& value, const std::string& field, const std::string& where) {
  if (!value.is_array() || value.size() != Size)
    throw E(where + ": field '" + field + "': expected an array of " + std::to_string(Size) + " numbers");
  Eigen::Matrix<float, Size, 1> out;
  for (int i = 0; i < Size; ++i) out[i] = number<E>(value[i], field, where);
  return out;
}

template <class E>
Eigen::Vector3f vec3Field(const json& object, const std::string& field, const std::string& where) {
  if (!object.contains(field)) throw E(where + ": missing field '" + field + "'");
  return vector<E, 3>(object[field], field, where);
}

template <class E>
std::string stringField(const json& object, const std::string& field, const std::string& where) {
  if (!object.contains(field) || !object[field].is_string()) throw E(where + ": field '" + field + "': expected a string");
  return object[field].get<std::string>();
}

/// An array as [x, y, z] for writing.
inline json toJson(const Eigen::Vector3f& v) { return json::array({v.x(), v.y(), v.z()}); }

}  // namespace posemls::json_fields
