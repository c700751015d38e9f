#include "posemls/rig/rig_ops.h"
#include "posemls/rig/rig_fit.h"

#include <algorithm>
#include <cctype>
#include <cstdio>

#include "posemls/base/errors.h"
#include "posemls/rig/ik.h"
#include "posemls/shape/shape_analysis.h"

namespace posemls {

namespace {

std::string rigLabel(const Rig& rig) { return "rig '" + (rig.name.empty() ? std::string("unnamed") : rig.name) + "'"; }

void checkIndex(const Rig& rig, int index, const char* what = "handle") {
  if (index < 0 || index >= static_cast<int>(rig.handles.size()))
    throw RigError(rigLabel(rig) + ": no " + what + " " + std::to_string(index) + " (the rig has " +
                   std::to_string(rig.handles.size()) + " handles)");
}

/// True if `ancestor` is `index` or one of its ancestors.
bool isAncestorOrSelf(const Rig& rig, int ancestor, int index) {
  for (int p = index, steps = 0; p != -1 && steps <= static_cast<int>(rig.handles.size()); p = rig.handles[p].parent, ++steps)
    if (p == ancestor) return true;
  return false;
}

}  // namespace

std::string uniqueHandleName(const Rig& rig, const std::string& wanted) {
  const std::string base = wanted.empty() ? std::string("bone") : wanted;
  if (rig.find(base) < 0) return base;
  // Count on from a trailing ".NNN".
  std::string stem = base;
  int number = 0;
  std::size_t digits = base.size();
  while (digits > 0 && std::isdigit(static_cast<unsigned char>(base[digits - 1]))) --digits;
  if (digits < base.size() && digits > 0 && base[digits - 1] == '.' && base.size() - digits <= 6) {
    stem = base.substr(0, digits - 1);
    number = std::stoi(base.substr(digits));
  }
  for (int n = number + 1;; ++n) {
    char suffix[16];
    std::snprintf(suffix, sizeof suffix, ".%03d", n);
    const std::string candidate = stem + suffix;
    if (rig.find(candidate) < 0) return candidate;
  }
}

int addHandle(Rig& rig, RigHandle handle) {
  handle.name = uniqueHandleName(rig, handle.name);
  Rig next = rig;
  next.handles.push_back(std::move(handle));
  validateRig(next, rigLabel(rig));
  rig = std::move(next);
  return static_cast<int>(rig.handles.size()) - 1;
}

void removeHandle(Rig& rig, int index) {
  checkIndex(rig, index);
  const int newParent = rig.handles[index].parent;
  const std::string removed = rig.handles[index].name;
  rig.handles.erase(rig.handles.begin() + index);
  for (RigHandle& h : rig.handles) {
    if (h.parent == index) h.parent = newParent;
    if (h.parent > index) --h.parent;
    if (h.mirror == removed) h.mirror.clear();
  }
  pruneIkChains(rig);  // a chain through the removed handle no longer holds
}

void renameHandle(Rig& rig, int index, const std::string& name) {
  checkIndex(rig, index);
  const std::string old = rig.handles[index].name;
  if (name == old) return;
  if (name.empty()) throw RigError(rigLabel(rig) + ": handle " + std::to_string(index) + " '" + old + "': new name is empty");
  if (rig.find(name) >= 0)
    throw RigError(rigLabel(rig) + ": cannot rename '" + old + "' to '" + name + "': another handle has that name");
  rig.handles[index].name = name;
  for (RigHandle& h : rig.handles)
    if (h.mirror == old) h.mirror = name;
  for (IkChain& c : rig.ikChains)
    for (std::string* ref : {&c.upper, &c.lower, &c.end, &c.targetParent, &c.poleHandle, &c.poleParent})
      if (*ref == old) *ref = name;
}

void reparentHandle(Rig& rig, int index, int parent) {
  checkIndex(rig, index);
  if (parent != -1) checkIndex(rig, parent, "parent handle");
  if (parent != -1 && isAncestorOrSelf(rig, index, parent)) {
    const std::string& child = rig.handles[index].name;
    const std::string& target = rig.handles[parent].name;
    throw RigError(rigLabel(rig) + ": cannot parent '" + child + "' to '" + target + "': " +
                   (parent == index ? "a handle cannot be its own parent"
                                    : "'" + target + "' is a descendant of '" + child + "' (that would make a cycle)"));
  }
  Rig next = rig;  // the depth limit holds for rigs edited in the program too
  next.handles[index].parent = parent;
  pruneIkChains(next);  // a chain whose bones are no longer parent and child is dropped
  validateRig(next, rigLabel(rig));
  rig = std::move(next);
}

std::vector<int> handleSubtree(const Rig& rig, int index) {
  checkIndex(rig, index);
  std::vector<int> out;
  for (int i : parentFirstOrder(rig))
    if (isAncestorOrSelf(rig, index, i)) out.push_back(i);
  return out;
}

std::string counterpartName(const Rig& rig, int index) {
  checkIndex(rig, index);
  const RigHandle& h = rig.handles[index];
  if (!h.mirror.empty()) return h.mirror;
  const int other = mirrorOf(rig, index);
  return other >= 0 ? rig.handles[other].name : mirroredName(h.name);
}

std::vector<int> mirrorHandles(Rig& rig, int index, bool withDescendants) {
  checkIndex(rig, index);
  Rig out = rig;
  const std::vector<int> chain = withDescendants ? handleSubtree(rig, index) : std::vector<int>{index};
  // The side being copied: that of `index`, or left for a centre handle.
  HandleSide from = handleSide(rig, index);
  if (from == HandleSide::Centre) from = HandleSide::Left;
  std::vector<char> inChain(rig.handles.size(), 0);
  for (int i : chain) inChain[i] = 1;

  std::vector<int> targets;
  for (int source : chain) {
    const std::string targetName = counterpartName(rig, source);
    if (targetName.empty()) continue;  // a centre handle stays as it is
    const int existing = out.find(targetName);
    // Both sides selected: copy only the chosen one.
    if (existing >= 0 && existing < static_cast<int>(rig.handles.size()) && inChain[existing] && handleSide(rig, source) != from)
      continue;
    const RigHandle s = out.handles[source];  // a copy: push_back below may move the vector
    RigHandle mirrored = existing >= 0 ? out.handles[existing] : RigHandle{};
    mirrored.name = targetName;
    mirrored.type = s.type;
    mirrored.head = out.symmetry.reflect(s.head);
    mirrored.tail = s.type == HandleType::Point ? mirrored.head : out.symmetry.reflect(s.tail);
    mirrored.radius = s.radius;
    mirrored.influence = s.influence;
    mirrored.alpha = s.alpha;
    if (existing < 0 && !s.mirror.empty()) mirrored.mirror = s.name;  // keep an explicit pair explicit
    int parent = -1;
    if (s.parent >= 0) {
      const int mirroredParent = mirrorOf(out, s.parent);
      parent = mirroredParent >= 0 ? mirroredParent : s.parent;
    }
    int target = existing;
    if (target < 0) {
      mirrored.parent = -1;
      out.handles.push_back(mirrored);
      target = static_cast<int>(out.handles.size()) - 1;
    } else {
      out.handles[target] = mirrored;
    }
    // A parent that would close a cycle (an odd rig) keeps the counterpart's old parent.
    if (parent != target && !(parent >= 0 && isAncestorOrSelf(out, target, parent))) out.handles[target].parent = parent;
    targets.push_back(target);
  }
  validateRig(out, rigLabel(rig));
  rig = std::move(out);
  return targets;
}

int nameSidesByPosition(Rig& rig, int index, float margin) {
  checkIndex(rig, index);
  int renamed = 0;
  for (int i : handleSubtree(rig, index)) {
    RigHandle& h = rig.handles[std::size_t(i)];
    if (sideOfName(h.name) != HandleSide::Centre || mirrorOf(rig, i) >= 0) continue;
    const float d = rig.symmetry.signedDistance(0.5f * (h.head + h.tail));
    if (std::abs(d) <= margin) continue;
    const std::string suffix = d > 0.0f ? ".L" : ".R";
    std::string name = h.name + suffix;
    for (int n = 1; rig.find(name) >= 0 || rig.find(mirroredName(name)) >= 0; ++n) {
      char number[16];
      std::snprintf(number, sizeof number, ".%03d", n);
      name = h.name + number + suffix;
    }
    h.name = name;
    ++renamed;
  }
  return renamed;
}

std::optional<SymmetryPlane> characterSymmetry(const Mesh& mesh) {
  const ShapeAnalysis shape = analyseShape(mesh);
  if (!shape.problem.empty()) return std::nullopt;
  return symmetryPlaneOf(shape.frame);
}

WeightOptions weightOptionsFor(const Rig& rig, WeightOptions defaults) {
  if (rig.settings.alpha) defaults.alpha = *rig.settings.alpha;
  if (rig.settings.distance) defaults.distance = *rig.settings.distance;
  return defaults;
}

void rotateRig(Rig& rig, const Eigen::Matrix3f& rotation) {
  for (RigHandle& h : rig.handles) {
    h.head = rotation * h.head;
    h.tail = rotation * h.tail;
  }
  rig.symmetry.normal = (rotation * rig.symmetry.normal).normalized();
}

}  // namespace posemls
