#pragma once
// Where a click puts a joint while building a rig: the ray's first passage through the
// mesh (core's firstPassage: where it enters and where it next leaves), its midpoint and
// half its length, so the joint sits in the middle of the limb under the cursor; the
// limb's radius is core's sectionRadius (mesh/geometry.h).

#include <Eigen/Core>
#include <optional>

#include "posemls/mesh/geometry.h"
#include "posemls/mesh/mesh_queries.h"
#include "posemls/rig/rig.h"
#include "viewport/view_ray.h"

namespace posemls::ui {

/// The first stretch of `ray` inside the mesh (core's firstPassage).
inline std::optional<MeshPassage> firstCrossing(const TriangleGrid& grid, const Ray& ray) {
  return firstPassage(grid, ray.origin, ray.direction);
}

/// The bone of `rig` (an ellipsoid; or a point handle when there is no bone) nearest to
/// `p`, by distance to its axis segment; -1 for an empty rig.
int nearestHandle(const Rig& rig, const Eigen::Vector3f& p);

/// The first point where `ray` meets the surface, or nullopt.
std::optional<Eigen::Vector3f> surfacePoint(const TriangleGrid& grid, const Ray& ray);

}  // namespace posemls::ui
