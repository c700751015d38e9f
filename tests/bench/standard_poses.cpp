#include "standard_poses.h"

#include <cmath>

namespace posemls::bench {

namespace {

const Eigen::Vector3f kUp = Eigen::Vector3f::UnitY(), kForward = Eigen::Vector3f::UnitZ();

Eigen::Vector3f direction(const RigHandle& h) {
  const Eigen::Vector3f d = h.tail - h.head;
  return d.norm() > 0.0f ? Eigen::Vector3f(d.normalized()) : kUp;
}

Eigen::Quaternionf turn(float degrees, const Eigen::Vector3f& axis) {
  return Eigen::Quaternionf(Eigen::AngleAxisf(degrees * float(M_PI) / 180.0f, axis.normalized()));
}

// A hinge: about the axis across the bone and its parent, or across the bone and the
// facing direction where the two are straight (a T-pose's arm, a straight leg).
Eigen::Vector3f hingeAxis(const Rig& rig, const RigHandle& bone) {
  const Eigen::Vector3f d = direction(bone);
  Eigen::Vector3f axis =
      bone.parent >= 0 ? Eigen::Vector3f(direction(rig.handles[bone.parent]).cross(d)) : Eigen::Vector3f::Zero();
  if (axis.norm() < 0.2f) axis = d.cross(kForward);
  if (axis.norm() < 0.2f) axis = Eigen::Vector3f::UnitX();
  return axis.normalized();
}

// Sets `child`'s local transform to undo its parent's global one, so the child stays at rest.
void holdAtRest(const Rig& rig, Pose& pose, int child) {
  const Eigen::Affine3f parent = globalTransforms(rig, pose)[std::size_t(rig.handles[child].parent)];
  const Eigen::Affine3f local = parent.inverse();
  const Eigen::Matrix3f r = nearestRotation(local.linear());
  const Eigen::Vector3f& p = rig.handles[child].pivot();
  LocalTransform& l = pose.locals[std::size_t(child)];
  l.rotation = Eigen::Quaternionf(r);
  l.translation = local.translation() - p + r * p;  // L x = r (x - p) + p + t
}

struct PoseBuilder {
  const Rig& rig;
  std::vector<NamedPose>& out;

  // Rotations of named handles (all must exist), then fix-ups.
  Pose* add(const std::string& name, const std::vector<std::pair<std::string, Eigen::Quaternionf>>& turns) {
    Pose pose = Pose::rest(rig.handles.size());
    for (const auto& [handle, rotation] : turns) {
      const int i = rig.find(handle);
      if (i < 0) return nullptr;
      pose.locals[std::size_t(i)].rotation = rotation;
    }
    out.push_back({name, std::move(pose)});
    return &out.back().pose;
  }
  const RigHandle* handle(const std::string& name) const {
    const int i = rig.find(name);
    return i < 0 ? nullptr : &rig.handles[std::size_t(i)];
  }
};

}  // namespace

std::vector<NamedPose> standardPoses(const Rig& rig) {
  std::vector<NamedPose> poses;
  PoseBuilder b{rig, poses};
  if (const RigHandle* forearm = b.handle("forearm.L")) b.add("elbow 60", {{"forearm.L", turn(60, hingeAxis(rig, *forearm))}});
  if (const RigHandle* shin = b.handle("shin.L")) b.add("knee 45", {{"shin.L", turn(-45, hingeAxis(rig, *shin))}});
  if (const RigHandle* head = b.handle("head")) {
    // About the neck's axis; a rig without a neck turns the head about its parent's axis.
    const RigHandle* neck = b.handle("neck");
    if (!neck && head->parent >= 0) neck = &rig.handles[std::size_t(head->parent)];
    b.add("head twist 30", {{"head", turn(30, direction(neck ? *neck : *head))}});
  }
  const RigHandle* armL = b.handle("upper_arm.L");
  const RigHandle* armR = b.handle("upper_arm.R");
  if (armL && armR)  // raised sideways: each arm's direction turns toward up
    b.add("shoulders raised 80",
          {{"upper_arm.L", turn(80, direction(*armL).cross(kUp))}, {"upper_arm.R", turn(80, direction(*armR).cross(kUp))}});
  if (b.handle("spine")) {
    // Forward: up turns toward +Z. A root spine (the hips) also carries the legs and the
    // tail: hold them at rest, so the upper body bends over planted legs.
    if (Pose* pose = b.add("spine bent 30", {{"spine", turn(30, kUp.cross(kForward))}})) {
      const int spine = rig.find("spine");
      if (rig.handles[std::size_t(spine)].parent < 0)
        for (std::size_t i = 0; i < rig.handles.size(); ++i)
          if (rig.handles[i].parent == spine &&
              (rig.handles[i].name.rfind("thigh", 0) == 0 || rig.handles[i].name.rfind("tail", 0) == 0))
            holdAtRest(rig, *pose, int(i));
    }
  }
  // Forward: down turns toward +Z.
  if (b.handle("thigh.L")) b.add("hip lift 50", {{"thigh.L", turn(50, kForward.cross(kUp))}});
  return poses;
}

}  // namespace posemls::bench
