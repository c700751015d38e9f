#pragma once
// Where a click puts a joint while building a rig: the ray's first passage through the
// mesh (where it enters and where it next leaves), its midpoint and half its length, so
// the joint sits in the middle of the limb under the cursor. Pure, over core's TriangleGrid.

#include <Eigen/Core>
#include <optional>

#include "posemls/mesh/mesh_queries.h"
#include "viewport/view_ray.h"

namespace posemls::ui {

struct LimbCrossing {
  Eigen::Vector3f entry = Eigen::Vector3f::Zero();
  Eigen::Vector3f exit = Eigen::Vector3f::Zero();
  Eigen::Vector3f middle() const { return 0.5f * (entry + exit); }
  /// Half the chord through the limb: about the limb's radius there.
  float halfChord() const { return 0.5f * (exit - entry).norm(); }
};

/// The first stretch of `ray` inside the mesh: from its first entering hit (or the origin
/// when the ray starts inside) to the next leaving one. nullopt if it misses the mesh.
std::optional<LimbCrossing> firstCrossing(const TriangleGrid& grid, const Ray& ray);

/// The first point where `ray` meets the surface, or nullopt.
std::optional<Eigen::Vector3f> surfacePoint(const TriangleGrid& grid, const Ray& ray);

}  // namespace posemls::ui
