#pragma once
// Bone heat (Baran & Popovic 2007, "Automatic rigging and animation of 3D characters"):
// each handle's weight is the steady state of heat diffusing over the surface from the
// vertices that see it as their nearest handle, (L + M H) w_h = M H p_h, with L the
// cotangent Laplacian, M the lumped vertex areas, H = 1 / d^2 to the nearest visible
// handle and p_h = 1 where that handle is h. One sparse Cholesky factorisation
// (SimplicialLDLT) and one solve per handle. Scale-free: a 0.25-unit mesh weighs as its
// copy scaled by 1000 does.

#include <span>
#include <vector>

#include "posemls/base/progress.h"
#include "posemls/mesh/mesh.h"
#include "posemls/mls/handle.h"

namespace posemls::detail {

/// Handle-major weights (weights[h * #V + v]), each vertex's summing to 1, raised to
/// `power` before normalising (1: bone heat as is) and floored at 1e-4 of the largest.
/// Vertices no face uses take their nearest handle's weight alone. Throws Cancelled if
/// `progress` returns false.
std::vector<float> heatWeights(const Mesh& rest, std::span<const Handle> handles, float power,
                               const ProgressCallback& progress);

}  // namespace posemls::detail
