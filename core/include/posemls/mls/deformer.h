#pragma once
// Moving-least-squares deformation with point and ellipsoidal handles (METHOD.md).
//
//   Deformer deformer(restMesh, rig.deformationHandles(), options);  // precomputes weights (slow, once)
//   deformer.deform(posedHandles, positions);                       // per frame (fast, no allocation)
//
// A rig's pose reaches deform() through the pose path (animation/pose_evaluation.h:
// evaluatePose, then deformPose), the one sequence every caller uses.

#include <span>
#include <vector>

#include "posemls/base/progress.h"
#include "posemls/mesh/mesh.h"
#include "posemls/mls/handle.h"
#include "posemls/mls/posed_handle.h"
#include "posemls/mls/weights.h"

namespace posemls {

enum class TransformMode {
  Rigid,       ///< exact rigid fit per vertex (polar decomposition), the default
  RigidFast,   ///< the paper's weighted mean of rotation vectors (Eq. 4-6, 12)
  Similarity,  ///< rotation and uniform scale (Eq. 7, 8)
  Affine,      ///< general linear fit; falls back to similarity where ill-conditioned
};

/// Name used in files and on the command line: "rigid", "rigid-fast", "similarity", "affine".
const char* modeName(TransformMode mode);
/// Inverse of modeName; throws SolveError listing the valid names.
TransformMode modeFromName(const std::string& name);
/// "euclidean" or "topological".
const char* distanceName(DistanceType distance);
/// Inverse of distanceName; throws SolveError listing the valid names.
DistanceType distanceFromName(const std::string& name);

namespace detail {
/// Per-frame constants of one handle, in the form the kernels stream through.
struct HandleFrame {
  float head[3];         ///< rest head a
  float axis[3];         ///< rest b - a (zero for a point)
  float posedHead[3];    ///< a'
  float posedAxis[3];    ///< b' - a'
  float frame[9];        ///< frameWeight * l^2 * A, row-major (zero for a point)
  float frameScale;      ///< frameWeight * l^2 (zero for a point)
  float logRotation[3];  ///< axis * angle of the handle's rotation (rigid-fast)
  const float* keeps;    ///< #V factors (1 - reach share) of the point pair's offset, or nullptr (HandleWeights::keeps)
  float linear[9];       ///< A, row-major: carries the point pair's offset from the segment
  const float* weights;  ///< #V weights of this handle
  const float* lambdas;  ///< #V lambdas, or nullptr for a point
};
}  // namespace detail

/// How a deformer deforms. The weights depend only on `weights` (and the handles); the
/// mode, the frame weight and the threads are per-frame settings a deformer changes in
/// place (Deformer::setFrameOptions).
struct DeformOptions {
  TransformMode mode = TransformMode::Rigid;  ///< the exact rigid fit: best quality at about the fast mode's cost
  WeightOptions weights;                      ///< see kDeformationDefaults
  /// Scale of an ellipsoid's frame term w l^2 A (METHOD.md "An ellipsoid's rotation"):
  /// 1 is the point-cloud derivation; larger makes bones' rotations more local.
  float frameWeight = kDeformationDefaults.frameWeight;
  int threads = 0;  ///< worker threads for deform(); 0 uses every core
};

/// Whether two weight options give the same weights.
bool sameWeightOptions(const WeightOptions& a, const WeightOptions& b);

/// Options with the given defaults (rigid mode, every core).
DeformOptions deformOptionsWith(const DeformationDefaults& defaults);
/// What a project saved before the surface falloff opens with (kDeformationDefaultsBeforeSurface).
inline DeformOptions deformOptionsBeforeSurfaceFalloff() { return deformOptionsWith(kDeformationDefaultsBeforeSurface); }

/// A deformer for one rest mesh and list of handles (a rig's: Rig::deformationHandles()).
/// Construction computes the weights (the paper's Step 2); deform() evaluates one pose
/// (Step 3) on all cores without allocating. deform() may not be called concurrently on
/// one object.
class Deformer {
 public:
  /// Throws RigError/SolveError on an invalid handle, no handles, an empty mesh or a bad
  /// option; Cancelled if `progress` returns false.
  Deformer(const Mesh& rest, std::vector<Handle> handles, const DeformOptions& options = {},
           const ProgressCallback& progress = {});

  /// A deformer of the rest vertices `subset` of `full` (indices < full.vertexCount()),
  /// with their weights copied, not recomputed: deform() then writes subset.size()
  /// positions, vertex i being full's vertex subset[i], equal to what full computes for
  /// it. For the display proxy. Throws SolveError for an index out of range.
  Deformer(const Deformer& full, std::span<const std::uint32_t> subset);

  /// Writes the deformed position of every rest vertex into `out` (#V, the rest order).
  /// `posed` holds one PosedHandle per handle (see poseRig). Throws SolveError if a
  /// size does not match.
  void deform(const std::vector<PosedHandle>& posed, std::span<Eigen::Vector3f> out) const;

  /// Whether this deformer's weights are those of `handles` with `options`: the same
  /// handle shapes and falloffs in the same order (names aside) and the same weight
  /// options. What decides whether cached weights still hold after an edit.
  bool weightsHoldFor(std::span<const Handle> handles, const DeformOptions& options) const;

  /// Changes the transform mode; weights are kept (they do not depend on it).
  void setMode(TransformMode mode) { options_.mode = mode; }
  /// Takes `options`' per-frame settings (mode, frame weight, threads), keeping the weights.
  /// Throws SolveError for a bad value.
  void setFrameOptions(const DeformOptions& options);
  /// Worker threads for deform(); 0 uses every core.
  void setThreads(int threads) { options_.threads = threads < 0 ? 0 : threads; }
  const DeformOptions& options() const { return options_; }
  const HandleWeights& weights() const { return weights_; }
  /// The handles the weights were computed for (rig order).
  const std::vector<Handle>& handles() const { return handles_; }
  std::size_t vertexCount() const { return weights_.vertexCount; }
  /// Bytes the deformer keeps per frame: weights, lambdas and rest positions.
  std::size_t stateBytes() const;

 private:
  std::vector<Handle> handles_;
  DeformOptions options_;
  HandleWeights weights_;
  std::vector<float> restSoA_;                      ///< x of all vertices, then y, then z
  mutable std::vector<detail::HandleFrame> frame_;  ///< per-frame handle constants, sized once
};

}  // namespace posemls
