#pragma once
// A rig: named handles with a hierarchy.

#include <string>
#include <vector>

#include "posemls/handle.h"

namespace posemls {

struct Rig {
  std::string name;
  std::vector<Handle> handles;

  /// Index of the handle called `name`, or -1.
  int find(const std::string& name) const;
};

/// Checks names (non-empty, unique), geometry (finite, radius > 0, a point's tail equal
/// to its head), parents (in range, no cycle). Throws RigError whose message starts with
/// `context` (e.g. "rig 'arm.json'") and names the handle: "rig 'arm.json': handle 3
/// 'forearm': parent is part of a cycle".
void validateRig(const Rig& rig, const std::string& context);

/// Handle indices ordered so that every parent comes before its children.
/// Precondition: validateRig passed.
std::vector<int> parentFirstOrder(const Rig& rig);

}  // namespace posemls
