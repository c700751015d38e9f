// The rig's IK chains as data: validation, pruning after rig edits, a new chain.

#include <algorithm>
#include <cmath>
#include <unordered_map>
#include <unordered_set>

#include "posemls/base/errors.h"
#include "posemls/rig/ik.h"

namespace posemls {

namespace {

bool movesWith(const Rig& rig, int handle, int ancestor) {
  // Iterative walk up the hierarchy (bounded: validateRig has ruled out cycles).
  for (std::size_t steps = 0; handle >= 0 && steps <= rig.handles.size(); ++steps, handle = rig.handles[handle].parent)
    if (handle == ancestor) return true;
  return false;
}

// Throws RigError for the first problem of chain `c`, else returns normally.
void checkChain(const Rig& rig, std::size_t c, const std::string& context,
                std::unordered_map<std::string, std::string>& boneOwner) {
  const IkChain& chain = rig.ikChains[c];
  const std::string label = context + ": ik chain '" + chain.name + "'";
  if (chain.name.empty()) throw RigError(context + ": ik chain " + std::to_string(c) + ": name is empty");
  for (const std::string& name : {chain.name, ikPoleTrack(chain), ikBlendTrack(chain)})
    if (rig.find(name) >= 0) throw RigError(label + ": the name '" + name + "' is also a handle's name");
  const auto handle = [&](const std::string& name, const char* role) {
    if (name.empty()) throw RigError(label + ": missing " + role);
    const int index = rig.find(name);
    if (index < 0) throw RigError(label + ": " + role + " '" + name + "' does not exist");
    return index;
  };
  const int upper = handle(chain.upper, "upper bone");
  const int lower = handle(chain.lower, "lower bone");
  const int end = handle(chain.end, "end bone");
  if (rig.handles[lower].parent != upper)
    throw RigError(label + ": '" + chain.lower + "' is not a child of '" + chain.upper +
                   "' (a chain is upper, its child, its grandchild)");
  if (rig.handles[end].parent != lower)
    throw RigError(label + ": '" + chain.end + "' is not a child of '" + chain.lower +
                   "' (a chain is upper, its child, its grandchild)");
  for (const std::string& bone : {chain.upper, chain.lower, chain.end})
    if (const auto [it, fresh] = boneOwner.emplace(bone, chain.name); !fresh)
      throw RigError(label + ": '" + bone + "' is already in the chain '" + it->second + "'");
  const Eigen::Vector3f root = rig.handles[upper].pivot(), knee = rig.handles[lower].pivot(), ankle = rig.handles[end].pivot();
  const float length = (knee - root).norm() + (ankle - knee).norm();
  if (!((knee - root).norm() > 1e-6f * std::max(1.0f, length)) || !((ankle - knee).norm() > 1e-6f * std::max(1.0f, length)))
    throw RigError(label + ": a bone has no length (the pivots of '" + chain.upper + "', '" + chain.lower + "' and '" +
                   chain.end + "' must be apart)");
  if (!chain.target.allFinite() || !chain.pole.allFinite()) throw RigError(label + ": target or pole is not finite (NaN or Inf)");
  if (!std::isfinite(chain.blend) || chain.blend < 0.0f || chain.blend > 1.0f)
    throw RigError(label + ": blend must be in [0, 1], got " + std::to_string(chain.blend));
  const auto space = [&](const std::string& name, const char* role) {
    if (name.empty()) return;
    const int index = handle(name, role);
    if (movesWith(rig, index, upper))
      throw RigError(label + ": " + role + " '" + name + "' moves with the chain (it is '" + chain.upper + "' or below it)");
  };
  space(chain.targetParent, "target parent");
  space(chain.poleHandle, "pole handle");
  if (chain.poleHandle.empty()) space(chain.poleParent, "pole parent");
  const Eigen::Vector3f pole = chain.poleHandle.empty() ? chain.pole : rig.handles[rig.find(chain.poleHandle)].pivot();
  const Eigen::Vector3f axis = (ankle - root).normalized();
  const Eigen::Vector3f across = (pole - root) - (pole - root).dot(axis) * axis;
  if (!(across.norm() > 1e-3f * length))
    throw RigError(label + ": the pole lies on the chain (on the line from '" + chain.upper + "' to '" + chain.end +
                   "'): it must be off to the side the middle joint bends to");
}

}  // namespace

void validateIkChains(const Rig& rig, const std::string& context) {
  std::unordered_set<std::string> names;
  std::unordered_map<std::string, std::string> boneOwner;
  for (std::size_t c = 0; c < rig.ikChains.size(); ++c) {
    const IkChain& chain = rig.ikChains[c];
    for (const std::string& name : {chain.name, ikPoleTrack(chain), ikBlendTrack(chain)})
      if (!chain.name.empty() && !names.insert(name).second)
        throw RigError(context + ": ik chain '" + chain.name + "': duplicate name '" + name + "'");
    checkChain(rig, c, context, boneOwner);
  }
}

std::size_t pruneIkChains(Rig& rig) {
  std::vector<IkChain> kept;
  std::unordered_map<std::string, std::string> boneOwner;
  Rig trial = rig;
  trial.ikChains.clear();
  for (const IkChain& chain : rig.ikChains) {
    trial.ikChains.push_back(chain);
    auto owners = boneOwner;
    try {
      checkChain(trial, trial.ikChains.size() - 1, "", owners);
      boneOwner = std::move(owners);
    } catch (const RigError&) {
      trial.ikChains.pop_back();
    }
  }
  const std::size_t dropped = rig.ikChains.size() - trial.ikChains.size();
  rig.ikChains = std::move(trial.ikChains);
  return dropped;
}

IkChain makeIkChain(const Rig& rig, int end, const std::vector<Eigen::Affine3f>& posed) {
  if (end < 0 || end >= static_cast<int>(rig.handles.size())) throw RigError("ik chain: no such handle");
  const RigHandle& endHandle = rig.handles[end];
  const int lower = endHandle.parent;
  const int upper = lower >= 0 ? rig.handles[lower].parent : -1;
  if (upper < 0)
    throw RigError("ik chain: '" + endHandle.name +
                   "' needs a parent and a grandparent (upper, lower, end) for a two-bone chain");
  IkChain chain;
  chain.upper = rig.handles[upper].name;
  chain.lower = rig.handles[lower].name;
  chain.end = endHandle.name;
  std::string name = endHandle.name + ".ik";
  for (int n = 2;; ++n) {
    const IkChain probe{name};
    const bool taken = rig.find(name) >= 0 || rig.find(ikPoleTrack(probe)) >= 0 || rig.find(ikBlendTrack(probe)) >= 0 ||
                       std::any_of(rig.ikChains.begin(), rig.ikChains.end(), [&](const IkChain& c) { return c.name == name; });
    if (!taken) break;
    name = endHandle.name + ".ik." + std::to_string(n);
  }
  chain.name = name;
  const auto joint = [&](int h) -> Eigen::Vector3f {
    const Eigen::Vector3f rest = rig.handles[std::size_t(h)].pivot();
    return posed.size() == rig.handles.size() ? Eigen::Vector3f(posed[std::size_t(h)] * rest) : rest;
  };
  const Eigen::Vector3f root = joint(upper), knee = joint(lower), ankle = joint(end);
  chain.target = ankle;
  const float length = (knee - root).norm() + (ankle - knee).norm();
  const Eigen::Vector3f axis = (ankle - root).normalized();
  Eigen::Vector3f bend = (knee - root) - (knee - root).dot(axis) * axis;
  if (bend.norm() < 1e-3f * length) {
    bend = Eigen::Vector3f::UnitZ() - axis.z() * axis;  // straight: forward (+Z)
    // A unit vector's part here, so an absolute bound: applied to the knee's own offset it
    // had turned every bent leg of a mesh in millimetres-as-metres (x0.001) sideways.
    if (bend.norm() < 1e-3f) bend = axis.unitOrthogonal();
  }
  chain.pole = knee + 0.5f * length * bend.normalized();
  Rig trial = rig;
  trial.ikChains.push_back(chain);
  validateIkChains(trial, "rig '" + rig.name + "'");
  return chain;
}

}  // namespace posemls
