#pragma once
// MLS weights w_i(v) = 1 / max(d_i(v), eps)^(2 alpha), precomputed from the rest state.

#include <cstdint>
#include <vector>

#include "posemls/base/progress.h"
#include "posemls/mesh/mesh.h"
#include "posemls/rig/rig.h"

namespace posemls {

enum class DistanceType {
  Euclidean,    ///< |v - p| / r for points, the elliptic distance for ellipsoids
  Topological,  ///< shortest paths over the mesh's edges (or a k-NN graph), METHOD.md Sec. "Weights"
};

struct WeightOptions {
  /// Falloff exponent, >= 0 (paper Fig. 3: 0, 0.5, 1, 2; the paper's default is 1). 2 is ours:
  /// on the armadillo with an elbow and a knee bent 60 degrees it cut the mean edge-length
  /// change from 4.1% to 3.7% and let the hand follow its bone 62% instead of 48% of the way
  /// (tests/core/mls/test_rigidity_report.cpp prints the table).
  float alpha = 2.0f;
  DistanceType distance = DistanceType::Euclidean;
  int knnNeighbours = 8;                          ///< graph degree for a mesh without faces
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

  const float* weightsOf(std::size_t handle) const { return weights.data() + handle * vertexCount; }
  const float* lambdasOf(std::size_t handle) const {
    return lambdaSlot[handle] < 0 ? nullptr : lambdas.data() + std::size_t(lambdaSlot[handle]) * vertexCount;
  }
  std::size_t bytes() const { return (weights.size() + lambdas.size()) * sizeof(float); }
};

/// Computes normalised weights for every vertex of `rest` (unused vertices included).
/// Runs on all cores. Throws RigError for an empty rig or a bad option, Cancelled if
/// `progress` returns false.
HandleWeights computeWeights(const Mesh& rest, const Rig& rig, const WeightOptions& options,
                             const ProgressCallback& progress = {});

/// The raw distance d_i(v) of every vertex to every handle, handle-major (#handles * #V),
/// already divided by the handle's size (so d = 1 on the drawn sphere or ellipsoid).
std::vector<float> handleDistances(const Mesh& rest, const Rig& rig, const WeightOptions& options,
                                   const ProgressCallback& progress = {});

}  // namespace posemls
