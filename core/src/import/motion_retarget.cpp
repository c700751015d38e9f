#include "posemls/import/motion_retarget.h"

#include <Eigen/Geometry>
#include <algorithm>
#include <cctype>
#include <limits>
#include <nlohmann/json.hpp>
#include <set>

#include "base/json_fields.h"
#include "posemls/base/errors.h"
#include "posemls/rig/pose.h"

namespace posemls {

namespace {

/// A joint name as the tables compare it: without a `prefix:` namespace, lower case.
std::string plain(const std::string& name) {
  std::string s = name.substr(name.find(':') == std::string::npos ? 0 : name.find(':') + 1);
  std::transform(s.begin(), s.end(), s.begin(), [](unsigned char c) { return char(std::tolower(c)); });
  return s;
}

/// The bundled templates' bones and the names other schemes give them, first match wins;
/// the left side's (".L": Left / L / l), the right side's made from them.
const std::vector<std::pair<std::string, std::vector<std::string>>>& centreTable() {
  static const std::vector<std::pair<std::string, std::vector<std::string>>> table = {
      {"hips", {"hips", "pelvis", "hip", "root"}},
      {"spine", {"lowerback", "spine", "abdomen", "spine0"}},
      {"chest", {"spine2", "spine1", "chest", "upperchest", "spine3"}},
      {"neck", {"neck", "neck1"}},
      {"head", {"head"}},
      {"tail", {"tail", "tail1"}},
  };
  return table;
}

const std::vector<std::pair<std::string, std::vector<std::string>>>& sideTable() {
  // "%" is the side: Left / L / l (and Right / R / r).
  static const std::vector<std::pair<std::string, std::vector<std::string>>> table = {
      {"shoulder", {"%shoulder", "%collar", "%_shoulder", "%clavicle"}},
      {"upper_arm", {"%arm", "%uparm", "%shldr", "%upperarm", "%_upperarm"}},
      {"forearm", {"%forearm", "%lowarm", "%lowerarm", "%_forearm"}},
      {"hand", {"%hand", "%_hand"}},
      {"thigh", {"%upleg", "%thigh", "%upperleg", "%hip", "%_thigh"}},
      {"shin", {"%leg", "%shin", "%lowerleg", "%knee", "%_calf"}},
      {"foot", {"%foot", "%ankle", "%_foot"}},
  };
  return table;
}

/// The candidate joint names (plain) for a rig bone named `bone`.
std::vector<std::string> candidatesFor(const std::string& bone) {
  std::vector<std::string> out{plain(bone)};
  for (const auto& [name, names] : centreTable())
    if (bone == name) out.insert(out.end(), names.begin(), names.end());
  for (const char* side : {"L", "R"}) {
    const std::string suffix = std::string(".") + side;
    if (bone.size() <= 2 || bone.compare(bone.size() - 2, 2, suffix) != 0) continue;
    const std::string base = bone.substr(0, bone.size() - 2);
    for (const auto& [name, names] : sideTable()) {
      if (name != base) continue;
      const std::vector<std::string> prefixes = side[0] == 'L' ? std::vector<std::string>{"left", "l"} : std::vector<std::string>{"right", "r"};
      for (const std::string& pattern : names)
        for (const std::string& prefix : prefixes) {
          std::string n = pattern;
          n.replace(n.find('%'), 1, prefix);
          out.push_back(n);
        }
    }
  }
  return out;
}

[[noreturn]] void fail(const std::string& problem) { throw ProjectError("motion: " + problem); }

Eigen::Quaternionf shortestArc(const Eigen::Vector3f& from, const Eigen::Vector3f& to) {
  return Eigen::Quaternionf::FromTwoVectors(from, to).normalized();
}

}  // namespace

MotionMapping mapMotion(const Rig& rig, const MotionCapture& motion, const std::map<std::string, std::string>& given) {
  std::map<std::string, std::size_t> byPlain;  // the first joint of each plain name
  for (std::size_t j = 0; j < motion.joints.size(); ++j)
    if (!motion.joints[j].endSite) byPlain.emplace(plain(motion.joints[j].name), j);
  for (const auto& entry : given) {
    if (rig.find(entry.first) < 0) fail("the mapping names bone '" + entry.first + "', which the rig does not have");
    const std::string& joint = entry.second;
    if (std::none_of(motion.joints.begin(), motion.joints.end(), [&](const CaptureJoint& j) { return j.name == joint && !j.endSite; }))
      fail("the mapping names joint '" + joint + "', which the motion does not have");
  }
  MotionMapping mapping;
  std::set<std::string> taken;
  for (const RigHandle& h : rig.handles) {
    std::string joint;
    if (const auto it = given.find(h.name); it != given.end()) {
      joint = it->second;
    } else {
      for (const std::string& candidate : candidatesFor(h.name))
        if (const auto found = byPlain.find(candidate); found != byPlain.end() && !taken.count(motion.joints[found->second].name)) {
          joint = motion.joints[found->second].name;
          break;
        }
    }
    if (joint.empty()) mapping.unmappedBones.push_back(h.name);
    else {
      taken.insert(joint);
      mapping.pairs.emplace_back(h.name, joint);
    }
  }
  for (const CaptureJoint& j : motion.joints)
    if (!j.endSite && !taken.count(j.name)) mapping.droppedJoints.push_back(j.name);
  return mapping;
}

Clip retargetMotion(const Rig& rig, const MotionCapture& motion, const MotionMapping& mapping, const std::string& name) {
  if (mapping.pairs.empty()) fail("no bone of the rig is mapped to a joint of the motion");
  if (motion.frames == 0 || motion.rootPositions.size() != motion.frames || motion.turns.size() != motion.frames * motion.joints.size())
    fail("the motion has no frames");
  const std::size_t joints = motion.joints.size();
  std::vector<int> jointOfBone(rig.handles.size(), -1);
  for (const auto& [bone, joint] : mapping.pairs)
    for (std::size_t j = 0; j < joints; ++j)
      if (motion.joints[j].name == joint) jointOfBone[std::size_t(rig.find(bone))] = int(j);
  const auto restAt = [&](std::size_t j) { return motion.joints[j].rest; };
  // A joint's bone direction in the rest pose: to its farthest child.
  const auto directionOf = [&](std::size_t j) -> Eigen::Vector3f {
    Eigen::Vector3f best = Eigen::Vector3f::Zero();
    for (std::size_t c = 0; c < joints; ++c) {
      const Eigen::Vector3f offset = motion.joints[c].rest - motion.joints[j].rest;
      if (motion.joints[c].parent == int(j) && offset.norm() > best.norm()) best = offset;
    }
    return best;
  };
  const auto descends = [&](int c, int j) {
    for (int k = c; k >= 0; k = motion.joints[std::size_t(k)].parent)
      if (k == j) return true;
    return false;
  };
  // A bone's direction in the capture: to the joint of the rig child that goes on from its
  // tail (a chest to the neck, not to a shoulder nearer in the capture), else as directionOf.
  const auto boneDirectionOf = [&](std::size_t b) -> Eigen::Vector3f {
    const int j = jointOfBone[b];
    int onward = -1;
    float nearest = std::numeric_limits<float>::infinity();
    for (std::size_t c = 0; c < rig.handles.size(); ++c) {
      if (rig.handles[c].parent != int(b) || jointOfBone[c] < 0 || jointOfBone[c] == j || !descends(jointOfBone[c], j)) continue;
      const float gap = (rig.handles[c].head - rig.handles[b].tail).norm();
      if (gap < nearest) nearest = gap, onward = jointOfBone[c];
    }
    if (onward >= 0) return motion.joints[std::size_t(onward)].rest - motion.joints[std::size_t(j)].rest;
    return directionOf(std::size_t(j));
  };
  const auto bone = [&](const char* n) { return rig.find(n); };
  const auto jointOf = [&](const char* n) { return bone(n) >= 0 ? jointOfBone[std::size_t(bone(n))] : -1; };
  // The heading: the capture's left-to-right hip axis turned onto the rig's (about +Y).
  Eigen::Matrix3f heading = Eigen::Matrix3f::Identity();
  if (jointOf("thigh.L") >= 0 && jointOf("thigh.R") >= 0) {
    Eigen::Vector3f ours = rig.handles[std::size_t(bone("thigh.L"))].head - rig.handles[std::size_t(bone("thigh.R"))].head;
    Eigen::Vector3f theirs = restAt(std::size_t(jointOf("thigh.L"))) - restAt(std::size_t(jointOf("thigh.R")));
    ours.y() = theirs.y() = 0.0f;
    if (ours.norm() > 0.0f && theirs.norm() > 0.0f)
      heading = shortestArc(theirs.normalized(), ours.normalized()).toRotationMatrix();
  }
  // Root motion's scale: the rig's leg over the capture's.
  float scale = 1.0f;
  for (const char* side : {"L", "R"}) {
    const int thigh = bone((std::string("thigh.") + side).c_str()), shin = bone((std::string("shin.") + side).c_str());
    if (thigh < 0 || shin < 0 || jointOfBone[std::size_t(thigh)] < 0 || jointOfBone[std::size_t(shin)] < 0) continue;
    const float ours = (rig.handles[std::size_t(thigh)].tail - rig.handles[std::size_t(thigh)].head).norm() +
                       (rig.handles[std::size_t(shin)].tail - rig.handles[std::size_t(shin)].head).norm();
    const float theirs = directionOf(std::size_t(jointOfBone[std::size_t(thigh)])).norm() + directionOf(std::size_t(jointOfBone[std::size_t(shin)])).norm();
    if (theirs > 0.0f) scale = ours / theirs;
    break;
  }
  // Per mapped bone, the rest alignment: the rig's rest direction onto the capture's; a
  // joint the capture gives no direction (a glTF skin's last joint) turns as its parent.
  const std::vector<int> order = parentFirstOrder(rig);
  std::vector<Eigen::Matrix3f> align(rig.handles.size(), Eigen::Matrix3f::Identity());
  for (const int i : order) {
    const std::size_t b = std::size_t(i);
    const RigHandle& h = rig.handles[b];
    if (h.parent >= 0) align[b] = align[std::size_t(h.parent)];
    if (jointOfBone[b] < 0 || (h.tail - h.head).norm() <= 0.0f) continue;
    const Eigen::Vector3f theirs = heading * boneDirectionOf(b);
    if (theirs.norm() > 0.0f) align[b] = shortestArc((h.tail - h.head).normalized(), theirs.normalized()).toRotationMatrix();
  }
  Clip clip;
  clip.name = name;
  clip.fps = std::round(motion.fps * 1000.0) / 1000.0;
  clip.startFrame = 0.0;
  clip.endFrame = double(motion.frames - 1);
  std::vector<Eigen::Affine3f> globals(rig.handles.size());
  Pose pose = Pose::rest(rig.handles.size());
  std::vector<std::string> keyed;  // the mapped bones and the root: the rest follow their parents unkeyed
  for (std::size_t b = 0; b < rig.handles.size(); ++b)
    if (jointOfBone[b] >= 0 || rig.handles[b].parent < 0) keyed.push_back(rig.handles[b].name);
  for (std::size_t f = 0; f < motion.frames; ++f) {
    const Eigen::Quaternionf* world = motion.turnsAt(f);
    const Eigen::Vector3f rootMove = scale * (heading * (motion.rootPositions[f] - motion.rootOrigin));
    for (const int i : order) {
      const std::size_t b = std::size_t(i);
      const RigHandle& h = rig.handles[b];
      const Eigen::Affine3f parent = h.parent >= 0 ? globals[std::size_t(h.parent)] : Eigen::Affine3f(Eigen::Translation3f(rootMove));
      if (jointOfBone[b] < 0) {
        globals[b] = parent;  // follows its parent
        continue;
      }
      const Eigen::Matrix3f rotation = heading * world[std::size_t(jointOfBone[b])].toRotationMatrix() * heading.transpose() * align[b];
      const Eigen::Vector3f at = parent * h.head;
      globals[b] = Eigen::Translation3f(at) * Eigen::Affine3f(rotation) * Eigen::Translation3f(-h.head);
    }
    for (std::size_t b = 0; b < rig.handles.size(); ++b) {
      const RigHandle& h = rig.handles[b];
      const Eigen::Affine3f local = h.parent >= 0 ? globals[std::size_t(h.parent)].inverse() * globals[b] : globals[b];
      pose.locals[b] = localTransformOf(h, local);
    }
    insertPoseKeys(clip, rig, pose, double(f), keyed, ChannelSet{true, true, false}, Interpolation::Linear);
  }
  return clip;
}

std::map<std::string, std::string> loadMotionMap(const std::filesystem::path& path) {
  const std::string where = "motion map '" + path.filename().string() + "'";
  const nlohmann::json doc = json_fields::parseFile<ProjectError>(path, where);
  if (!doc.is_object()) throw ProjectError(where + ": expected an object {\"rig bone\": \"capture joint\", ...}");
  std::map<std::string, std::string> map;
  for (const auto& [bone, joint] : doc.items()) {
    if (!joint.is_string()) throw ProjectError(where + ": field '" + bone + "': expected a joint's name (a string)");
    map[bone] = joint.get<std::string>();
  }
  return map;
}

}  // namespace posemls
