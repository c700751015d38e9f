#pragma once
// Small builders the rig, pose and animation tests share.

#include <functional>
#include <string>

#include "posemls/base/errors.h"
#include "posemls/mls/handle.h"

namespace posemls::test {

/// The message of the E that `f` throws, or "(no error)": for checking error texts.
template <class E = Error>
std::string errorOf(const std::function<void()>& f) {
  try {
    f();
  } catch (const E& e) {
    return e.what();
  }
  return "(no error)";
}

/// An ellipsoid handle from head to tail.
inline RigHandle bone(const std::string& name, const Eigen::Vector3f& head, const Eigen::Vector3f& tail, int parent,
                      float radius = 0.05f) {
  RigHandle h;
  h.name = name;
  h.type = HandleType::Ellipsoid;
  h.head = head;
  h.tail = tail;
  h.parent = parent;
  h.radius = radius;
  return h;
}

/// A point handle.
inline RigHandle point(const std::string& name, const Eigen::Vector3f& at, int parent) {
  RigHandle h;
  h.name = name;
  h.head = h.tail = at;
  h.parent = parent;
  return h;
}

}  // namespace posemls::test
