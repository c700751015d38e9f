#include "posemls/rig_io.h"

#include "json_fields.h"
#include "posemls/atomic_file.h"
#include "posemls/errors.h"

namespace posemls {

namespace {

using json_fields::json;
constexpr int kRigVersion = 1;
constexpr int kPoseVersion = 1;

std::string fileLabel(const char* kind, const std::filesystem::path& path) {
  return std::string(kind) + " '" + path.filename().string() + "'";
}

std::string handleLabel(const std::string& where, std::size_t index, const std::string& name) {
  return where + ": handle " + std::to_string(index) + (name.empty() ? "" : " '" + name + "'");
}

Handle readHandle(const json& h, const std::string& where) {
  Handle handle;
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
    const json& w = h["weight"];
    if (!w.is_object()) throw RigError(where + ": field 'weight': expected an object");
    if (w.contains("size")) handle.influence = json_fields::number<RigError>(w["size"], "weight.size", where);
    if (w.contains("alpha") && !w["alpha"].is_null())
      handle.alpha = json_fields::number<RigError>(w["alpha"], "weight.alpha", where);
  }
  return handle;
}

}  // namespace

Rig rigFromJsonText(const std::string& text, const std::string& source) {
  const std::string where = "rig '" + source + "'";
  const json doc = json_fields::parseText<RigError>(text, where);
  json_fields::checkFormat<RigError>(doc, "posemls-rig", kRigVersion, where);
  Rig rig;
  if (doc.contains("name")) rig.name = json_fields::stringField<RigError>(doc, "name", where);
  if (!doc.contains("handles") || !doc["handles"].is_array()) throw RigError(where + ": field 'handles': expected an array");
  const json& handles = doc["handles"];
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
  validateRig(rig, where);
  return rig;
}

Rig loadRig(const std::filesystem::path& path) {
  const std::string where = fileLabel("rig", path);
  std::ifstream in(path, std::ios::binary);
  if (!in) throw RigError(where + ": cannot open file");
  std::stringstream text;
  text << in.rdbuf();
  Rig rig = rigFromJsonText(text.str(), path.filename().string());
  if (rig.name.empty()) rig.name = path.stem().string();
  return rig;
}

std::string rigToJsonText(const Rig& rig) {
  json handles = json::array();
  for (const Handle& h : rig.handles) {
    json out = {{"name", h.name}, {"type", h.type == HandleType::Point ? "point" : "ellipsoid"}};
    if (h.type == HandleType::Point) {
      out["position"] = json_fields::toJson(h.head);
    } else {
      out["head"] = json_fields::toJson(h.head);
      out["tail"] = json_fields::toJson(h.tail);
    }
    out["radius"] = h.radius;
    out["parent"] = h.parent >= 0 ? json(rig.handles[h.parent].name) : json();
    if (h.influence != 1.0f || h.alpha) {
      out["weight"] = {{"size", h.influence}};
      if (h.alpha) out["weight"]["alpha"] = *h.alpha;
    }
    handles.push_back(out);
  }
  json doc = {{"format", "posemls-rig"}, {"version", kRigVersion}, {"name", rig.name}, {"handles", handles}};
  return doc.dump(2) + "\n";
}

void saveRig(const Rig& rig, const std::filesystem::path& path) {
  validateRig(rig, fileLabel("rig", path));
  try {
    writeFileAtomically(path, rigToJsonText(rig));
  } catch (const Error& e) {
    throw RigError(e.what());
  }
}

Pose poseFromJsonText(const std::string& text, const Rig& rig, const std::string& source) {
  const std::string where = "pose '" + source + "'";
  const json doc = json_fields::parseText<RigError>(text, where);
  json_fields::checkFormat<RigError>(doc, "posemls-pose", kPoseVersion, where);
  Pose pose = Pose::rest(rig.handles.size());
  if (!doc.contains("handles")) return pose;
  if (!doc["handles"].is_object()) throw RigError(where + ": field 'handles': expected an object of handle names");
  for (const auto& [name, entry] : doc["handles"].items()) {
    const std::string label = where + ": handle '" + name + "'";
    const int index = rig.find(name);
    if (index < 0) throw RigError(label + ": not in the rig" + (rig.name.empty() ? "" : " '" + rig.name + "'"));
    if (!entry.is_object()) throw RigError(label + ": expected an object");
    LocalTransform& local = pose.locals[index];
    if (entry.contains("translation")) local.translation = json_fields::vector<RigError, 3>(entry["translation"], "translation", label);
    if (entry.contains("rotation")) {
      const Eigen::Vector4f q = json_fields::vector<RigError, 4>(entry["rotation"], "rotation", label);
      if (!(q.norm() > 1e-12f)) throw RigError(label + ": field 'rotation': quaternion has zero length");
      local.rotation = Eigen::Quaternionf(q[3], q[0], q[1], q[2]).normalized();  // file order x, y, z, w
    }
    if (entry.contains("scale")) {
      const json& s = entry["scale"];
      local.scale = s.is_number() ? Eigen::Vector2f::Constant(json_fields::number<RigError>(s, "scale", label))
                                  : json_fields::vector<RigError, 2>(s, "scale", label);
      if (!(local.scale.minCoeff() > 0.0f)) throw RigError(label + ": field 'scale': must be positive");
    }
  }
  return pose;
}

Pose loadPose(const std::filesystem::path& path, const Rig& rig) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw RigError(fileLabel("pose", path) + ": cannot open file");
  std::stringstream text;
  text << in.rdbuf();
  return poseFromJsonText(text.str(), rig, path.filename().string());
}

std::string poseToJsonText(const Pose& pose, const Rig& rig) {
  json handles = json::object();
  for (std::size_t i = 0; i < pose.locals.size() && i < rig.handles.size(); ++i) {
    const LocalTransform& l = pose.locals[i];
    if (l.isIdentity()) continue;
    const Eigen::Quaternionf& q = l.rotation;
    json entry = {{"translation", json_fields::toJson(l.translation)}, {"rotation", {q.x(), q.y(), q.z(), q.w()}}};
    entry["scale"] = rig.handles[i].type == HandleType::Point ? json(l.scale.x()) : json::array({l.scale.x(), l.scale.y()});
    handles[rig.handles[i].name] = entry;
  }
  json doc = {{"format", "posemls-pose"}, {"version", kPoseVersion}, {"handles", handles}};
  return doc.dump(2) + "\n";
}

void savePose(const Pose& pose, const Rig& rig, const std::filesystem::path& path) {
  try {
    writeFileAtomically(path, poseToJsonText(pose, rig));
  } catch (const Error& e) {
    throw RigError(e.what());
  }
}

}  // namespace posemls
