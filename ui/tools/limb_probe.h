#pragma once
// Where a click puts a joint while building a rig: the ray's first passage through the
// mesh (where it enters and where it next leaves), its midpoint and half its length, so
// the joint sits in the middle of the limb under the cursor. Pure, over core's TriangleGrid.

#include <Eigen/Core>
#include <optional>

#include "posemls/mesh/mesh_queries.h"
#include "posemls/rig/rig.h"
#include "viewport/view_ray.h"

namespace posemls::ui {

struct LimbCrossing {
  Eigen::Vector3f entry = Eigen::Vector3f::Zero();
  Eigen::Vector3f exit = Eigen::Vector3f::Zero();
  Eigen::Vector3f middle() const { return 0.5f * (entry + exit); }
  /// Half the chord through the limb: about the limb's radius there.
  float halfChord() const { return 0.5f * (exit - entry).norm(); }
};

/// The first stretch of `ray` inside the mesh: from its first crossing to its second (or
/// from the origin to the first when the origin is inside, by ray parity), whatever the
/// faces' winding. nullopt if it misses the mesh.
std::optional<LimbCrossing> firstCrossing(const TriangleGrid& grid, const Ray& ray);

/// The limb's radius at `p` across `axis`: the mean half chord of 8 rays around the axis
/// (opposite pairs, each to its first crossing), ignoring a pair with a ray longer than
/// `reach` (it ran into the torso or along the limb). `fallback` when p is outside or
/// no pair closes.
float sectionRadius(const TriangleGrid& grid, const Eigen::Vector3f& p, const Eigen::Vector3f& axis, float reach,
                    float fallback);

/// The bone of `rig` (an ellipsoid; or a point handle when there is no bone) nearest to
/// `p`, by distance to its axis segment; -1 for an empty rig.
int nearestHandle(const Rig& rig, const Eigen::Vector3f& p);

/// The first point where `ray` meets the surface, or nullopt.
std::optional<Eigen::Vector3f> surfacePoint(const TriangleGrid& grid, const Ray& ray);

}  // namespace posemls::ui
