#pragma once
// MLS weights w_i(v) = 1 / max(d_i(v), eps)^(2 alpha), precomputed from the rest state.

#include <cstdint>
#include <span>
#include <string>
#include <vector>

#include "posemls/base/progress.h"
#include "posemls/mesh/mesh.h"
#include "posemls/mls/handle.h"

namespace posemls {

enum class DistanceType {
  Euclidean,    ///< |v - p| / r for points, the elliptic distance for ellipsoids
  Topological,  ///< shortest paths over the mesh's edges (or a k-NN graph), METHOD.md Sec. "Weights"
};

/// What a handle's distance is measured from (docs/DEFORMATION.md).
enum class Falloff {
  Focal,    ///< the paper's metric as is: d = 1 on the drawn ellipsoid, falling off from its focal segment
  Surface,  ///< from the drawn capsule (focal segment widened by the radius) in mesh units: a vertex on a limb's skin is "at" its
            ///< bone
  Heat,     ///< bone heat (Baran & Popovic 2007): diffused over the surface from each vertex's nearest visible handle, raised to alpha
};

/// The settings of a new deformer, project and CLI run, in one place (weights.cpp; the
/// quality benchmark tests/bench/quality_main.cpp measured them, docs/DEFORMATION.md says why).
/// "focal", "surface" or "heat".
const char* falloffName(Falloff falloff);
/// Inverse of falloffName; throws SolveError listing the valid names.
Falloff falloffFromName(const std::string& name);

struct DeformationDefaults {
  float alpha;
  DistanceType distance;
  Falloff falloff;
  float band;
  float frameWeight;
  float reach;  ///< WeightOptions::reach
};
extern const DeformationDefaults kDeformationDefaults;
/// The defaults before the surface falloff (focal, alpha 2, frame weight 1): what a project
/// saved without a `falloff` opened with, and still does.
extern const DeformationDefaults kDeformationDefaultsBeforeSurface;

struct WeightOptions {
  /// Falloff exponent, >= 0 (paper Fig. 3: 0, 0.5, 1, 2; the paper's default is 1).
  float alpha = kDeformationDefaults.alpha;
  DistanceType distance = kDeformationDefaults.distance;
  /// Focal is the paper's weighting (and that of projects saved before the surface falloff).
  Falloff falloff = kDeformationDefaults.falloff;
  /// Surface falloff only: the width of the blend band at the joints, in the rig's median
  /// handle size (> 0). Smaller gives each bone's own part more of its weight and
  /// narrows the blend at joints.
  float band = kDeformationDefaults.band;
  /// How far an ellipsoid's point pair leaves its focal segment toward the vertex, in the
  /// bone's radius (>= 0; docs/DEFORMATION.md "Point pairs toward the skin"): 0 is the
  /// paper's point e(v) on the segment; r moves it up to r radii toward v (all the way for
  /// a vertex that near), and its posed point moves with the bone, so a twist turns it.
  float reach = kDeformationDefaults.reach;
  /// Weights under this (after normalising) are dropped, those under twice it faded, then
  /// each vertex normalised again, as Blender's bone heat limits its groups (0: none). A
  /// vertex one bone then holds alone moves exactly with it. Kept where no ellipsoid
  /// handle would remain (point handles alone leave the rigid fit underdetermined).
  float cutoff = 0.0f;
  int knnNeighbours = 8;  ///< graph degree for a mesh without faces
};

/// Normalised weights and ellipsoid parameters of one rest mesh and rig.
/// Stored handle-major (all vertices of handle 0, then handle 1...) as float32, the layout
/// the deformer streams through.
struct HandleWeights {
  std::size_t vertexCount = 0;
  std::size_t handleCount = 0;
  /// weights[h * vertexCount + v], summing to 1 over h for every vertex.
  std::vector<float> weights;
  /// For each ellipsoid handle (slot s), lambdas[s * vertexCount + v] in [0, 1]: where v's
  /// point e(v) lies between head (0) and tail (1). Point handles have no slot.
  std::vector<float> lambdas;
  /// Per handle: its slot in `lambdas`, or -1 for a point handle (or a zero-length ellipsoid).
  std::vector<int> lambdaSlot;
  /// With a reach > 0, per ellipsoid slot as `lambdas`: keeps[s * vertexCount + v] =
  /// 1 - min(1, reach * radius / |v - e(v)|), so that the point pair is
  /// p = v + keep (e(v) - v). Empty with no reach.
  std::vector<float> keeps;

  const float* weightsOf(std::size_t handle) const { return weights.data() + handle * vertexCount; }
  const float* lambdasOf(std::size_t handle) const {
    return lambdaSlot[handle] < 0 ? nullptr : lambdas.data() + std::size_t(lambdaSlot[handle]) * vertexCount;
  }
  /// nullptr for a point handle or without a reach.
  const float* keepsOf(std::size_t handle) const {
    return lambdaSlot[handle] < 0 || keeps.empty() ? nullptr : keeps.data() + std::size_t(lambdaSlot[handle]) * vertexCount;
  }
  std::size_t bytes() const { return (weights.size() + lambdas.size() + keeps.size()) * sizeof(float); }
};

/// Computes normalised weights for every vertex of `rest` (unused vertices included) and
/// each of `handles` (a rig's: Rig::deformationHandles()). Runs on all cores. Throws
/// RigError for no handles or a bad option, Cancelled if
/// `progress` returns false.
HandleWeights computeWeights(const Mesh& rest, std::span<const Handle> handles, const WeightOptions& options,
                             const ProgressCallback& progress = {});

/// The raw distance d_i(v) of every vertex to every handle, handle-major (#handles * #V),
/// already divided by the handle's size (so d = 1 on the drawn sphere or ellipsoid).
std::vector<float> handleDistances(const Mesh& rest, std::span<const Handle> handles, const WeightOptions& options,
                                   const ProgressCallback& progress = {});

}  // namespace posemls
