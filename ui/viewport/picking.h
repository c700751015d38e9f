#pragma once
// Picking handles and joints under the cursor: rays against the drawn ellipsoids and
// spheres (through the mesh, as handles are drawn through it), and joints by their
// distance on screen. Pure Eigen.

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <optional>
#include <vector>

#include "posemls/rig/rig.h"
#include "viewport/camera.h"
#include "viewport/view_ray.h"

namespace posemls::ui {

/// The nearest t > 0 where `ray` meets the image of the unit sphere under `shape`, or nullopt.
std::optional<float> intersectShape(const Ray& ray, const Eigen::Affine3f& shape);

/// A picked handle: its index and the ray's distance to it.
struct HandlePick {
  int handle = -1;
  float t = 0.0f;
};

/// The handle the ray meets first (globals: one per handle), or nullopt. A ray through
/// several handles takes the nearest one whose centre is closest to the ray, so a small
/// handle inside a big one (a finger in a palm) can be clicked.
std::optional<HandlePick> pickHandle(const Rig& rig, const std::vector<Eigen::Affine3f>& globals, const Ray& ray);

/// A joint: a handle's head or tail.
struct JointRef {
  int handle = -1;
  bool tail = false;
  friend bool operator==(const JointRef&, const JointRef&) = default;
};

/// The joint drawn nearest `pixel` within `tolerancePixels`, or nullopt (points have only a head).
std::optional<JointRef> pickJoint(const Rig& rig, const std::vector<Eigen::Affine3f>& globals, const OrbitCamera& camera,
                                  const Eigen::Vector2f& pixel, const Eigen::Vector2f& viewport, float tolerancePixels);

/// The joints that coincide with `joint` in the rest rig (within 1e-5 of the mesh size
/// `scale`): a bone's tail and the heads of its children glued there. `joint` first.
std::vector<JointRef> connectedJoints(const Rig& rig, const JointRef& joint, float scale);

}  // namespace posemls::ui
