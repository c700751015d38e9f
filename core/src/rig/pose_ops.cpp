#include "posemls/rig/pose_ops.h"

#include <algorithm>
#include <cmath>
#include <set>

#include "posemls/base/errors.h"

namespace posemls {

namespace {

void checkSize(const Rig& rig, const Pose& pose) {
  if (pose.locals.size() != rig.handles.size())
    throw SolveError("pose has " + std::to_string(pose.locals.size()) + " transforms for a rig of " +
                     std::to_string(rig.handles.size()) + " handles");
}

int indexOf(const Rig& rig, const std::string& name) {
  const int index = rig.find(name);
  if (index < 0) throw RigError("handle '" + name + "': not in the rig" + (rig.name.empty() ? "" : " '" + rig.name + "'"));
  return index;
}

/// The unit plane normal; throws RigError when it has none.
Eigen::Vector3f unitNormal(const Eigen::Vector3f& n) {
  const float length = n.norm();
  if (!(std::isfinite(length) && length > 0.0f)) throw RigError("mirror plane: normal must be a finite non-zero vector");
  return length == 1.0f ? n : Eigen::Vector3f(n / length);
}

LocalTransform reflect(const LocalTransform& local, const Eigen::Vector3f& n) {
  LocalTransform out = local;
  out.translation = local.translation - 2.0f * local.translation.dot(n) * n;
  const Eigen::Vector3f v = local.rotation.vec();
  out.rotation.vec() = 2.0f * v.dot(n) * n - v;
  return out;
}

/// The counterpart of handle `index`, or `index` itself when it has none.
int counterpartOf(const Rig& rig, int index) {
  const int other = mirrorOf(rig, index);
  return other >= 0 ? other : index;
}

}  // namespace

void resetPose(Pose& pose) { std::fill(pose.locals.begin(), pose.locals.end(), LocalTransform{}); }

void resetHandles(Pose& pose, const Rig& rig, const std::vector<std::string>& handles) {
  checkSize(rig, pose);
  std::vector<int> indices;
  for (const std::string& name : handles) indices.push_back(indexOf(rig, name));
  for (int i : indices) pose.locals[i] = LocalTransform{};
}

PoseClipboard copyPose(const Rig& rig, const Pose& pose, const std::vector<std::string>& handles) {
  checkSize(rig, pose);
  PoseClipboard out;
  if (handles.empty()) {
    for (std::size_t i = 0; i < rig.handles.size(); ++i) out.transforms[rig.handles[i].name] = pose.locals[i];
  } else {
    for (const std::string& name : handles) out.transforms[name] = pose.locals[indexOf(rig, name)];
  }
  return out;
}

std::size_t pastePose(const PoseClipboard& clipboard, const Rig& rig, Pose& pose, const PasteOptions& options) {
  checkSize(rig, pose);
  std::set<int> only;
  for (const std::string& name : options.only) only.insert(indexOf(rig, name));
  const Eigen::Vector3f n =
      options.flipped ? unitNormal(options.planeNormal.value_or(rig.symmetry.normal)) : Eigen::Vector3f::UnitX();
  std::size_t written = 0;
  for (const auto& [name, local] : clipboard.transforms) {
    int index = rig.find(name);
    if (options.flipped) {
      if (index >= 0) {
        index = counterpartOf(rig, index);
      } else {
        const std::string other = mirroredName(name);
        index = other.empty() ? -1 : rig.find(other);
      }
    }
    if (index < 0 || (!only.empty() && !only.contains(index))) continue;
    pose.locals[index] = options.flipped ? reflect(local, n) : local;
    ++written;
  }
  return written;
}

LocalTransform mirrorTransform(const LocalTransform& local, const Eigen::Vector3f& n) { return reflect(local, unitNormal(n)); }

Pose mirrorPose(const Rig& rig, const Pose& pose, const MirrorOptions& options) {
  checkSize(rig, pose);
  const Eigen::Vector3f n = unitNormal(options.planeNormal.value_or(rig.symmetry.normal));
  std::vector<int> counterpart(rig.handles.size());
  for (std::size_t i = 0; i < rig.handles.size(); ++i) counterpart[i] = counterpartOf(rig, static_cast<int>(i));
  std::vector<bool> selected(rig.handles.size(), options.only.empty());
  for (const std::string& name : options.only) {
    const int index = indexOf(rig, name);
    selected[index] = selected[counterpart[index]] = true;
  }
  Pose out = pose;
  for (std::size_t i = 0; i < rig.handles.size(); ++i)
    if (selected[i]) out.locals[i] = reflect(pose.locals[counterpart[i]], n);
  return out;
}

LocalTransform blendTransforms(const LocalTransform& a, const LocalTransform& b, float t) {
  if (!(t > 0.0f)) return a;  // also a NaN t
  if (t >= 1.0f) return b;
  LocalTransform out;
  out.translation = (1.0f - t) * a.translation + t * b.translation;
  out.scale = (1.0f - t) * a.scale + t * b.scale;
  out.rotation = a.rotation.normalized().slerp(t, b.rotation.normalized()).normalized();  // Eigen's slerp takes the short way
  return out;
}

Pose blendPoses(const Pose& a, const Pose& b, float t) {
  if (a.locals.size() != b.locals.size())
    throw SolveError("cannot blend a pose of " + std::to_string(a.locals.size()) + " transforms with one of " +
                     std::to_string(b.locals.size()));
  Pose out;
  out.locals.reserve(a.locals.size());
  for (std::size_t i = 0; i < a.locals.size(); ++i) out.locals.push_back(blendTransforms(a.locals[i], b.locals[i], t));
  return out;
}

}  // namespace posemls
