#include "rig/rig_json.h"

#include "base/json_fields.h"
#include "posemls/base/errors.h"
#include "posemls/mls/deformer.h"
#include "posemls/mls/weights.h"
#include "posemls/rig/rig_limits.h"

namespace posemls {

namespace {

using json_fields::json;

std::string handleLabel(const std::string& where, std::size_t index, const std::string& name) {
  return where + ": handle " + std::to_string(index) + (name.empty() ? "" : " '" + name + "'");
}

const json& objectField(const json& object, const char* field, const std::string& where) {
  const json& value = object[field];
  if (!value.is_object()) throw RigError(where + ": field '" + field + "': expected an object");
  return value;
}

RigHandle readHandle(const json& h, const std::string& where) {
  RigHandle handle;
  if (!h.is_object()) throw RigError(where + ": expected an object");
  handle.name = json_fields::stringField<RigError>(h, "name", where);
  const std::string type = json_fields::stringField<RigError>(h, "type", where);
  if (type == "point") {
    handle.type = HandleType::Point;
    handle.head = handle.tail = json_fields::vec3Field<RigError>(h, "position", where);
  } else if (type == "ellipsoid") {
    handle.type = HandleType::Ellipsoid;
    handle.head = json_fields::vec3Field<RigError>(h, "head", where);
    handle.tail = json_fields::vec3Field<RigError>(h, "tail", where);
  } else {
    throw RigError(where + ": field 'type': expected \"point\" or \"ellipsoid\", got \"" + type + "\"");
  }
  handle.radius = json_fields::numberField<RigError>(h, "radius", where);
  if (h.contains("weight")) {
    const json& w = objectField(h, "weight", where);
    if (w.contains("size")) handle.influence = json_fields::number<RigError>(w["size"], "weight.size", where);
    if (w.contains("alpha") && !w["alpha"].is_null())
      handle.alpha = json_fields::number<RigError>(w["alpha"], "weight.alpha", where);
  }
  if (h.contains("mirror") && !h["mirror"].is_null()) {
    if (!h["mirror"].is_string() || h["mirror"].get<std::string>().empty())
      throw RigError(where + ": field 'mirror': expected a handle name or null");
    handle.mirror = h["mirror"].get<std::string>();
  }
  if (h.contains("color") && !h["color"].is_null()) handle.color = json_fields::vector<RigError, 3>(h["color"], "color", where);
  return handle;
}

SymmetryPlane readSymmetry(const json& s, const std::string& where) {
  if (!s.is_object()) throw RigError(where + ": field 'symmetry': expected an object");
  SymmetryPlane plane;
  if (s.contains("normal")) plane.normal = json_fields::vector<RigError, 3>(s["normal"], "symmetry.normal", where);
  if (s.contains("offset")) plane.offset = json_fields::number<RigError>(s["offset"], "symmetry.offset", where);
  return plane;
}

RigSettings readSettings(const json& s, const std::string& where) {
  if (!s.is_object()) throw RigError(where + ": field 'settings': expected an object");
  RigSettings settings;
  if (s.contains("alpha") && !s["alpha"].is_null())
    settings.alpha = json_fields::number<RigError>(s["alpha"], "settings.alpha", where);
  if (s.contains("distance") && !s["distance"].is_null()) {
    const json& d = s["distance"];
    const std::string name = d.is_string() ? d.get<std::string>() : "";
    try {
      if (!d.is_string()) throw SolveError("not a string");
      settings.distance = distanceFromName(name);
    } catch (const SolveError&) {
      throw RigError(where + ": field 'settings.distance': expected \"euclidean\" or \"topological\"" +
                     (d.is_string() ? ", got \"" + name + "\"" : std::string()));
    }
  }
  return settings;
}

std::string optionalName(const json& object, const char* field, const std::string& where) {
  if (!object.contains(field) || object[field].is_null()) return "";
  if (!object[field].is_string() || object[field].get<std::string>().empty())
    throw RigError(where + ": field '" + field + "': expected a handle name or null");
  return object[field].get<std::string>();
}

// One "ik" entry; the target position defaults to the end bone's pivot.
IkChain readIkChain(const json& c, const Rig& rig, const std::string& where) {
  if (!c.is_object()) throw RigError(where + ": expected an object");
  IkChain chain;
  chain.name = json_fields::stringField<RigError>(c, "name", where);
  const std::string label = where + " '" + chain.name + "'";
  chain.upper = json_fields::stringField<RigError>(c, "upper", label);
  chain.lower = json_fields::stringField<RigError>(c, "lower", label);
  chain.end = json_fields::stringField<RigError>(c, "end", label);
  if (const int end = rig.find(chain.end); end >= 0) chain.target = rig.handles[end].pivot();
  if (c.contains("target")) {
    const json& t = objectField(c, "target", label);
    if (t.contains("position")) chain.target = json_fields::vec3Field<RigError>(t, "position", label + ": target");
    chain.targetParent = optionalName(t, "parent", label + ": target");
  }
  if (!c.contains("pole")) throw RigError(label + ": field 'pole': expected an object");
  const json& p = objectField(c, "pole", label);
  chain.poleHandle = optionalName(p, "handle", label + ": pole");
  if (chain.poleHandle.empty()) {
    chain.pole = json_fields::vec3Field<RigError>(p, "position", label + ": pole");
    chain.poleParent = optionalName(p, "parent", label + ": pole");
  }
  if (c.contains("blend")) chain.blend = json_fields::number<RigError>(c["blend"], "blend", label);
  return chain;
}

json ikChainToJson(const IkChain& chain) {
  const auto name = [](const std::string& n) { return n.empty() ? json() : json(n); };
  json pole = chain.poleHandle.empty() ? json{{"position", json_fields::toJson(chain.pole)}, {"parent", name(chain.poleParent)}}
                                       : json{{"handle", chain.poleHandle}};
  return {{"name", chain.name},
          {"upper", chain.upper},
          {"lower", chain.lower},
          {"end", chain.end},
          {"target", {{"position", json_fields::toJson(chain.target)}, {"parent", name(chain.targetParent)}}},
          {"pole", pole},
          {"blend", chain.blend}};
}

}  // namespace

Rig rigFromJson(const json& doc, const std::string& where) {
  if (!doc.is_object()) throw RigError(where + ": expected a JSON object");
  if (doc.contains("format") || doc.contains("version"))
    json_fields::checkFormat<RigError>(doc, "posemls-rig", kRigFormatVersion, where);
  Rig rig;
  if (doc.contains("name")) rig.name = json_fields::stringField<RigError>(doc, "name", where);
  if (doc.contains("symmetry")) rig.symmetry = readSymmetry(doc["symmetry"], where);
  if (doc.contains("settings")) rig.settings = readSettings(doc["settings"], where);
  if (!doc.contains("handles") || !doc["handles"].is_array()) throw RigError(where + ": field 'handles': expected an array");
  const json& handles = doc["handles"];
  if (handles.size() > static_cast<std::size_t>(kMaxRigHandles))  // before reading them: linking parents is quadratic
    throw RigError(where + ": " + std::to_string(handles.size()) + " handles, more than the limit of " +
                   std::to_string(kMaxRigHandles));
  std::vector<std::string> parentNames;
  for (std::size_t i = 0; i < handles.size(); ++i) {
    const std::string name = handles[i].is_object() && handles[i].contains("name") && handles[i]["name"].is_string()
                                 ? handles[i]["name"].get<std::string>()
                                 : "";
    const std::string label = handleLabel(where, i, name);
    rig.handles.push_back(readHandle(handles[i], label));
    const json& parent = handles[i].contains("parent") ? handles[i]["parent"] : json();
    if (!parent.is_null() && !parent.is_string()) throw RigError(label + ": field 'parent': expected a handle name or null");
    parentNames.push_back(parent.is_string() ? parent.get<std::string>() : "");
  }
  for (std::size_t i = 0; i < rig.handles.size(); ++i) {
    if (parentNames[i].empty()) continue;
    const int parent = rig.find(parentNames[i]);
    if (parent < 0)
      throw RigError(handleLabel(where, i, rig.handles[i].name) + ": parent '" + parentNames[i] + "' does not exist");
    rig.handles[i].parent = parent;
  }
  if (doc.contains("ik")) {
    if (!doc["ik"].is_array()) throw RigError(where + ": field 'ik': expected an array of chains");
    for (std::size_t c = 0; c < doc["ik"].size(); ++c)
      rig.ikChains.push_back(readIkChain(doc["ik"][c], rig, where + ": ik chain " + std::to_string(c)));
  }
  validateRig(rig, where);
  return rig;
}

json rigToJson(const Rig& rig) {
  json handles = json::array();
  for (const RigHandle& h : rig.handles) {
    json out = {{"name", h.name}, {"type", h.type == HandleType::Point ? "point" : "ellipsoid"}};
    if (h.type == HandleType::Point) {
      out["position"] = json_fields::toJson(h.head);
    } else {
      out["head"] = json_fields::toJson(h.head);
      out["tail"] = json_fields::toJson(h.tail);
    }
    out["radius"] = h.radius;
    out["parent"] = h.parent >= 0 && h.parent < static_cast<int>(rig.handles.size()) ? json(rig.handles[h.parent].name) : json();
    if (h.influence != 1.0f || h.alpha) {
      out["weight"] = {{"size", h.influence}};
      if (h.alpha) out["weight"]["alpha"] = *h.alpha;
    }
    if (!h.mirror.empty()) out["mirror"] = h.mirror;
    if (h.color) out["color"] = json_fields::toJson(*h.color);
    handles.push_back(out);
  }
  json doc = {{"format", "posemls-rig"}, {"version", kRigFormatVersion}, {"name", rig.name}};
  if (rig.symmetry != SymmetryPlane{})
    doc["symmetry"] = {{"normal", json_fields::toJson(rig.symmetry.normal)}, {"offset", rig.symmetry.offset}};
  if (!rig.settings.empty()) {
    json settings = json::object();
    if (rig.settings.alpha) settings["alpha"] = *rig.settings.alpha;
    if (rig.settings.distance) settings["distance"] = distanceName(*rig.settings.distance);
    doc["settings"] = settings;
  }
  doc["handles"] = handles;
  if (!rig.ikChains.empty()) {
    json chains = json::array();
    for (const IkChain& chain : rig.ikChains) chains.push_back(ikChainToJson(chain));
    doc["ik"] = chains;
  }
  return doc;
}

}  // namespace posemls
