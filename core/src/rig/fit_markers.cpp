#include "posemls/rig/fit_markers.h"

#include <algorithm>

#include "base/json_fields.h"
#include "posemls/base/atomic_file.h"
#include "posemls/base/errors.h"
#include "posemls/base/input_file.h"
#include "posemls/rig/rig.h"

namespace posemls {

namespace {
using json_fields::json;
constexpr int kMarkersVersion = 1;
}  // namespace

const std::vector<MarkerMeaning> kMarkers = {
    {"chin", "head", false, false, "the chin (where the head meets the neck)"},
    {"wrist.L", "hand.L", false, false, "the left wrist"},
    {"wrist.R", "hand.R", false, false, "the right wrist"},
    {"elbow.L", "forearm.L", false, false, "the left elbow"},
    {"elbow.R", "forearm.R", false, false, "the right elbow"},
    {"knee.L", "shin.L", false, false, "the left knee"},
    {"knee.R", "shin.R", false, false, "the right knee"},
    {"groin", "hips", false, false, "the groin (between the legs)"},
    {"nose", "head", true, true, "the tip of the nose"},
    {"forepaw.L", "hand.L", true, true, "the left front paw"},
    {"forepaw.R", "hand.R", true, true, "the right front paw"},
    {"hindpaw.L", "foot.L", true, true, "the left hind paw"},
    {"hindpaw.R", "foot.R", true, true, "the right hind paw"},
    {"tail", "tail.001", true, true, "the tip of the tail"},
};

std::vector<MarkerMeaning> markersFor(const Rig& templateRig) {
  const bool quadruped = templateRig.find("tail") >= 0 && templateRig.find("shoulder.L") < 0;
  std::vector<MarkerMeaning> out;
  for (const MarkerMeaning& m : kMarkers) {
    if (templateRig.find(std::string(m.handle)) < 0) continue;
    if (m.tip != quadruped) continue;  // a biped's joints, a quadruped's tips
    out.push_back(m);
  }
  return out;
}

FitMarkers loadMarkers(const std::filesystem::path& path) {
  const std::string where = "markers '" + path.filename().string() + "'";
  const json doc =
      json_fields::parseText<RigError>(withErrorType<RigError>([&] { return readJsonInputFile(path, where); }), where);
  json_fields::checkFormat<RigError>(doc, "posemls-markers", kMarkersVersion, where);
  if (!doc.contains("markers") || !doc["markers"].is_object())
    throw RigError(where + ": field 'markers': expected an object of marker names and [x, y, z] positions");
  FitMarkers markers;
  for (const auto& item : doc["markers"].items()) {
    const std::string& name = item.key();
    const json& value = item.value();
    const bool known =
        std::any_of(kMarkers.begin(), kMarkers.end(), [&](const MarkerMeaning& m) { return m.marker == name; });
    if (!known) {
      std::string list;
      for (const MarkerMeaning& m : kMarkers) list += (list.empty() ? "" : ", ") + std::string(m.marker);
      throw RigError(where + ": unknown marker '" + name + "' (known: " + list + ")");
    }
    markers.points[name] = json_fields::vector<RigError, 3>(value, name, where + ": marker '" + name + "'");
  }
  return markers;
}

void saveMarkers(const FitMarkers& markers, const std::filesystem::path& path) {
  json doc = {{"format", "posemls-markers"}, {"version", kMarkersVersion}, {"markers", json::object()}};
  for (const auto& [name, p] : markers.points) doc["markers"][name] = json_fields::toJson(p);
  try {
    writeFileAtomically(path, doc.dump(2) + "\n");
  } catch (const Error& e) {
    throw RigError(e.what());
  }
}

}  // namespace posemls
