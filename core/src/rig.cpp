#include "posemls/rig.h"

#include <unordered_set>

#include "posemls/errors.h"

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

}  // namespace

void validateRig(const Rig& rig, const std::string& context) {
  std::unordered_set<std::string> names;
  const int count = static_cast<int>(rig.handles.size());
  for (int i = 0; i < count; ++i) {
    const Handle& h = rig.handles[i];
    const std::string label = handleLabel(context, i, h.name);
    if (h.name.empty()) throw RigError(label + ": name is empty");
    if (!names.insert(h.name).second) throw RigError(label + ": duplicate name '" + h.name + "'");
    if (!finite(h.head) || !finite(h.tail)) throw RigError(label + ": position is not finite (NaN or Inf)");
    if (!std::isfinite(h.radius)) throw RigError(label + ": radius is not finite");
    if (h.radius <= 0.0f) throw RigError(label + ": radius must be positive, got " + std::to_string(h.radius));
    if (!std::isfinite(h.influence) || h.influence <= 0.0f)
      throw RigError(label + ": weight size must be a positive number");
    if (h.alpha && (!std::isfinite(*h.alpha) || *h.alpha < 0.0f))
      throw RigError(label + ": weight alpha must be a number >= 0");
    if (h.type == HandleType::Point && h.head != h.tail)
      throw RigError(label + ": a point handle has one position");
    if (h.parent < -1 || h.parent >= count) throw RigError(label + ": parent index out of range");
    if (h.parent == i) throw RigError(label + ": handle is its own parent");
  }
  // Walk up from each handle; more steps than handles means a cycle.
  for (int i = 0; i < count; ++i) {
    int steps = 0;
    for (int p = rig.handles[i].parent; p != -1; p = rig.handles[p].parent) {
      if (++steps > count)
        throw RigError(handleLabel(context, i, rig.handles[i].name) + ": parent chain forms a cycle");
    }
  }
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
