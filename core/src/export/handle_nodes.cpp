// The handles of a rig as glTF empty nodes, baked per frame (see gltf_writer.h).

#include "export/gltf_writer.h"
#include "posemls/animation/animation.h"
#include "posemls/animation/pose_evaluation.h"
#include "posemls/rig/pose.h"
#include "posemls/rig/rig.h"

namespace posemls::detail {

namespace {

/// The rest orientation of a handle's node: local +Y along head -> tail (identity for a point).
Eigen::Matrix3f restFrame(const Handle& handle) {
  const Eigen::Vector3f axis = handle.tail - handle.head;
  if (handle.type == HandleType::Point || axis.squaredNorm() == 0.0f) return Eigen::Matrix3f::Identity();
  return Eigen::Quaternionf::FromTwoVectors(Eigen::Vector3f::UnitY(), axis).toRotationMatrix();
}

}  // namespace

std::vector<HandleNodeTrack> bakeHandleNodes(const Rig& rig, const Clip& clip, const std::vector<double>& frames) {
  std::vector<HandleNodeTrack> tracks(rig.handles.size());
  std::vector<Eigen::Matrix3f> rest;
  for (std::size_t i = 0; i < rig.handles.size(); ++i) {
    tracks[i].name = rig.handles[i].name;
    rest.push_back(restFrame(rig.handles[i]));
  }
  for (double frame : frames) {
    const auto globals = globalTransforms(rig, evaluatePose(clip, rig, frame));
    for (std::size_t i = 0; i < rig.handles.size(); ++i) {
      const Eigen::Matrix3f posed = globals[i].linear() * rest[i];
      const Eigen::Matrix3f rotation = nearestRotation(posed);
      const Eigen::Matrix3f stretch = rotation.transpose() * posed;
      Eigen::Quaternionf q(rotation);
      q.normalize();
      // Keep each quaternion in the previous one's hemisphere: interpolation takes the short way.
      if (!tracks[i].rotation.empty() && tracks[i].rotation.back().dot(q) < 0.0f) q.coeffs() = -q.coeffs();
      tracks[i].translation.push_back(globals[i] * rig.handles[i].head);
      tracks[i].rotation.push_back(q);
      tracks[i].scale.push_back(stretch.diagonal());
    }
  }
  return tracks;
}

}  // namespace posemls::detail
