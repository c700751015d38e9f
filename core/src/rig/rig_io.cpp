#include "posemls/rig/rig_io.h"

#include "base/json_fields.h"
#include "posemls/base/atomic_file.h"
#include "posemls/base/errors.h"
#include "rig/rig_json.h"

namespace posemls {

namespace {

using json_fields::json;
constexpr int kPoseVersion = 1;

std::string fileLabel(const char* kind, const std::filesystem::path& path) {
  return std::string(kind) + " '" + path.filename().string() + "'";
}

}  // namespace

Rig rigFromJsonText(const std::string& text, const std::string& source) {
  const std::string where = "rig '" + source + "'";
  const json doc = json_fields::parseText<RigError>(text, where);
  json_fields::checkFormat<RigError>(doc, "posemls-rig", kRigFormatVersion, where);
  return rigFromJson(doc, where);
}

Rig loadRig(const std::filesystem::path& path) {
  const std::string where = fileLabel("rig", path);
  Rig rig = rigFromJsonText(withErrorType<RigError>([&] { return readJsonInputFile(path, where); }), path.filename().string());
  if (rig.name.empty()) rig.name = path.stem().string();
  return rig;
}

std::string rigToJsonText(const Rig& rig) { return rigToJson(rig).dump(2) + "\n"; }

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
    if (entry.contains("translation"))
      local.translation = json_fields::vector<RigError, 3>(entry["translation"], "translation", label);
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
  const std::string text = withErrorType<RigError>([&] { return readJsonInputFile(path, fileLabel("pose", path)); });
  return poseFromJsonText(text, rig, path.filename().string());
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
