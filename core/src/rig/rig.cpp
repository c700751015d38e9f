#include "posemls/rig/rig.h"

#include <cctype>
#include <cmath>
#include <cstdio>
#include <unordered_map>
#include <unordered_set>

#include "posemls/base/errors.h"
#include "posemls/rig/ik.h"
#include "posemls/rig/rig_limits.h"

namespace posemls {

int Rig::find(const std::string& handleName) const {
  for (std::size_t i = 0; i < handles.size(); ++i)
    if (handles[i].name == handleName) return static_cast<int>(i);
  return -1;
}

namespace {

std::string handleLabel(const std::string& context, std::size_t index, const std::string& name) {
  return context + ": handle " + std::to_string(index) + " '" + name + "'";
}

bool finite(const Eigen::Vector3f& v) { return v.allFinite(); }

std::string formatVector(const Eigen::Vector3f& v) {
  char text[96];
  std::snprintf(text, sizeof text, "[%g, %g, %g]", double(v.x()), double(v.y()), double(v.z()));
  return text;
}

/// Where a name's side letter is: the index of the letter, or npos. `numberStart` gets
/// where a trailing ".001"-style number starts (name.size() if there is none).
std::size_t sideLetter(const std::string& name, std::size_t& numberStart) {
  numberStart = name.size();
  std::size_t end = name.size();
  // A trailing Blender duplicate number: ".001".
  std::size_t digits = end;
  while (digits > 0 && std::isdigit(static_cast<unsigned char>(name[digits - 1]))) --digits;
  if (digits < end && digits > 0 && name[digits - 1] == '.') {
    numberStart = digits - 1;
    end = digits - 1;
  }
  if (end < 3) return std::string::npos;  // at least one character before the separator
  const char letter = name[end - 1], separator = name[end - 2];
  const bool isSeparator = separator == '.' || separator == '_' || separator == '-' || separator == ' ';
  const bool isSide = letter == 'L' || letter == 'R' || letter == 'l' || letter == 'r';
  return isSeparator && isSide ? end - 1 : std::string::npos;
}

}  // namespace

HandleSide sideOfName(const std::string& name) {
  std::size_t numberStart = 0;
  const std::size_t at = sideLetter(name, numberStart);
  if (at == std::string::npos) return HandleSide::Centre;
  return name[at] == 'L' || name[at] == 'l' ? HandleSide::Left : HandleSide::Right;
}

std::string mirroredName(const std::string& name) {
  std::size_t numberStart = 0;
  const std::size_t at = sideLetter(name, numberStart);
  if (at == std::string::npos) return {};
  std::string out = name;
  switch (name[at]) {
    case 'L': out[at] = 'R'; break;
    case 'R': out[at] = 'L'; break;
    case 'l': out[at] = 'r'; break;
    default: out[at] = 'l'; break;
  }
  return out;
}

int mirrorOf(const Rig& rig, int index) {
  if (index < 0 || index >= static_cast<int>(rig.handles.size())) return -1;
  const RigHandle& h = rig.handles[index];
  if (!h.mirror.empty()) return rig.find(h.mirror);
  for (std::size_t j = 0; j < rig.handles.size(); ++j)
    if (rig.handles[j].mirror == h.name && static_cast<int>(j) != index) return static_cast<int>(j);
  const std::string other = mirroredName(h.name);
  if (other.empty()) return -1;
  const int j = rig.find(other);
  if (j < 0 || j == index) return -1;
  if (!rig.handles[j].mirror.empty() && rig.handles[j].mirror != h.name) return -1;
  return j;
}

HandleSide handleSide(const Rig& rig, int index) {
  if (index < 0 || index >= static_cast<int>(rig.handles.size())) return HandleSide::Centre;
  const HandleSide byName = sideOfName(rig.handles[index].name);
  if (byName != HandleSide::Centre) return byName;
  if (mirrorOf(rig, index) < 0) return HandleSide::Centre;
  const float d = rig.symmetry.signedDistance(rig.handles[index].head);
  return d > 0.0f ? HandleSide::Left : d < 0.0f ? HandleSide::Right : HandleSide::Centre;
}

Eigen::Vector3f sideColor(HandleSide side) {
  switch (side) {
    case HandleSide::Left: return {0.2f, 0.45f, 1.0f};
    case HandleSide::Right: return {1.0f, 0.3f, 0.25f};
    default: return {0.95f, 0.8f, 0.2f};
  }
}

Eigen::Vector3f handleColor(const Rig& rig, int index) {
  if (index >= 0 && index < static_cast<int>(rig.handles.size()) && rig.handles[index].color) return *rig.handles[index].color;
  return sideColor(handleSide(rig, index));
}

void validateRig(const Rig& rig, const std::string& context) {
  const SymmetryPlane& plane = rig.symmetry;
  if (!finite(plane.normal) || !std::isfinite(plane.offset))
    throw RigError(context + ": symmetry: plane is not finite (NaN or Inf)");
  const float length = plane.normal.norm();
  if (!(length > 0.0f)) throw RigError(context + ": symmetry: normal has zero length");
  if (std::abs(length - 1.0f) > 1e-4f)
    throw RigError(context + ": symmetry: normal must have unit length, got " + formatVector(plane.normal) + " of length " +
                   std::to_string(length));
  if (rig.settings.alpha && (!std::isfinite(*rig.settings.alpha) || *rig.settings.alpha < 0.0f))
    throw RigError(context + ": settings: alpha must be a number >= 0");

  if (rig.handles.size() > static_cast<std::size_t>(kMaxRigHandles))
    throw RigError(context + ": " + std::to_string(rig.handles.size()) + " handles, more than the limit of " +
                   std::to_string(kMaxRigHandles));
  std::unordered_set<std::string> names;
  const int count = static_cast<int>(rig.handles.size());
  for (int i = 0; i < count; ++i) {
    const RigHandle& h = rig.handles[i];
    const std::string label = handleLabel(context, i, h.name);
    if (h.name.empty()) throw RigError(label + ": name is empty");
    if (!names.insert(h.name).second) throw RigError(label + ": duplicate name '" + h.name + "'");
    validateHandle(h, label);
    if (h.parent < -1 || h.parent >= count) throw RigError(label + ": parent index out of range");
    if (h.parent == i) throw RigError(label + ": handle is its own parent");
    if (h.color && !(finite(*h.color) && h.color->minCoeff() >= 0.0f && h.color->maxCoeff() <= 1.0f))
      throw RigError(label + ": color must be 3 numbers in [0, 1], got " + formatVector(*h.color));
  }
  std::unordered_map<std::string, std::string> mirroredBy;  // mirror target -> the handle naming it
  for (int i = 0; i < count; ++i) {
    const RigHandle& h = rig.handles[i];
    if (h.mirror.empty()) continue;
    const std::string label = handleLabel(context, i, h.name);
    if (h.mirror == h.name)
      throw RigError(label + ": mirror names the handle itself (leave 'mirror' out for a handle on the plane)");
    const int other = rig.find(h.mirror);
    if (other < 0) throw RigError(label + ": mirror '" + h.mirror + "' does not exist");
    const std::string& back = rig.handles[other].mirror;
    if (!back.empty() && back != h.name)
      throw RigError(label + ": mirror '" + h.mirror + "' names '" + back + "' as its mirror, not '" + h.name + "'");
    if (const auto [it, fresh] = mirroredBy.emplace(h.mirror, h.name); !fresh)
      throw RigError(label + ": mirror '" + h.mirror + "' is already the mirror of '" + it->second + "'");
  }
  // Each handle's depth (ancestors above it), walking up only to a handle already known: O(handles).
  constexpr int kUnknown = -1, kOnWalk = -2;
  std::vector<int> depth(static_cast<std::size_t>(count), kUnknown);
  std::vector<int> walk;
  for (int i = 0; i < count; ++i) {
    walk.clear();
    int p = i;
    while (p != -1 && depth[p] == kUnknown) {
      depth[p] = kOnWalk;
      walk.push_back(p);
      p = rig.handles[p].parent;
    }
    if (p != -1 && depth[p] == kOnWalk)
      throw RigError(handleLabel(context, i, rig.handles[i].name) + ": parent chain forms a cycle");
    int d = p == -1 ? -1 : depth[p];
    for (auto it = walk.rbegin(); it != walk.rend(); ++it) depth[*it] = ++d;
    if (d > kMaxRigDepth)
      throw RigError(handleLabel(context, i, rig.handles[i].name) + ": parent chain is " + std::to_string(d) +
                     " handles deep, more than the limit of " + std::to_string(kMaxRigDepth));
  }
  validateIkChains(rig, context);
}

std::vector<int> parentFirstOrder(const Rig& rig) {
  const int count = static_cast<int>(rig.handles.size());
  std::vector<int> order;
  order.reserve(count);
  std::vector<char> placed(count, 0);
  // Repeated passes are O(h * depth): rigs have tens of handles.
  while (static_cast<int>(order.size()) < count) {
    for (int i = 0; i < count; ++i) {
      const int p = rig.handles[i].parent;
      if (!placed[i] && (p == -1 || placed[p])) {
        placed[i] = 1;
        order.push_back(i);
      }
    }
  }
  return order;
}

}  // namespace posemls
