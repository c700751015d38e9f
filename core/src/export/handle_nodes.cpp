// The handles of a rig as glTF nodes baked per frame: empty nodes in world space, or a
// skin's joints in their hierarchy (see gltf_writer.h).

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

/// Appends one sample: the rotation is the nearest rotation of `linear`, the scale its
/// stretch along the node's axes.
void appendSample(HandleNodeTrack& track, const Eigen::Vector3f& translation, const Eigen::Matrix3f& linear) {
  const Eigen::Matrix3f rotation = nearestRotation(linear);
  const Eigen::Matrix3f stretch = rotation.transpose() * linear;
  Eigen::Quaternionf q(rotation);
  q.normalize();
  // Keep each quaternion in the previous one's hemisphere: interpolation takes the short way.
  if (!track.rotation.empty() && track.rotation.back().dot(q) < 0.0f) q.coeffs() = -q.coeffs();
  track.translation.push_back(translation);
  track.rotation.push_back(q);
  track.scale.push_back(stretch.diagonal());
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
    for (std::size_t i = 0; i < rig.handles.size(); ++i)
      appendSample(tracks[i], globals[i] * rig.handles[i].head, globals[i].linear() * rest[i]);
  }
  return tracks;
}

std::vector<Eigen::Affine3f> jointBindTransforms(const Rig& rig) {
  std::vector<Eigen::Affine3f> binds;
  for (const RigHandle& handle : rig.handles) {
    Eigen::Affine3f bind = Eigen::Affine3f::Identity();
    bind.linear() = restFrame(handle);
    bind.translation() = handle.head;
    binds.push_back(bind);
  }
  return binds;
}

std::vector<HandleNodeTrack> jointNodes(const Rig& rig, std::span<const Eigen::Affine3f> transforms) {
  const std::vector<Eigen::Affine3f> binds = jointBindTransforms(rig);
  const std::size_t joints = rig.handles.size();
  std::vector<HandleNodeTrack> tracks(joints);
  for (std::size_t i = 0; i < joints; ++i) {
    tracks[i].name = rig.handles[i].name;
    tracks[i].parent = rig.handles[i].parent;
  }
  for (std::size_t f = 0; joints > 0 && f < transforms.size() / joints; ++f) {
    const Eigen::Affine3f* frame = transforms.data() + f * joints;
    for (std::size_t i = 0; i < joints; ++i) {
      // Joint world J = M B (M: the skinning transform, B: the bind); local = J_parent^-1 J.
      // B is rigid and a handle's scale is diagonal in its bone frame (refined M are
      // rigid), so the local transform is a TRS.
      const int parent = rig.handles[i].parent;
      const Eigen::Affine3d world = (frame[i] * binds[i]).cast<double>();
      const Eigen::Affine3d local =
          parent < 0
              ? world
              : Eigen::Affine3d((frame[parent] * binds[std::size_t(parent)]).cast<double>().inverse(Eigen::Affine) * world);
      appendSample(tracks[i], local.translation().cast<float>(), local.linear().cast<float>());
    }
  }
  return tracks;
}

}  // namespace posemls::detail
