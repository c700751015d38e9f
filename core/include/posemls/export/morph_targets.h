#pragma once
// Morph targets from a baked animation: the per-frame deformation written as a few
// displacement fields (targets) and per-frame weights, as glTF morph animation plays it:
//   position(frame f) = rest + sum_k weights[f][k] * positionDeltas[k].
//
// Two encodings:
// - per-frame: one target per baked frame, weights one-hot per frame: exact at every
//   baked frame; between frames a viewer's LINEAR interpolation blends neighbours.
// - compressed: a basis of K targets from a truncated SVD of the frames' displacements
//   (the eigenvectors of their F x F Gram matrix), with the smallest K found by bisection
//   whose largest vertex error over all baked frames is within a bound, and dense
//   weights (the projections of each frame on the basis).

#include <Eigen/Core>
#include <span>
#include <string>
#include <vector>

#include "posemls/animation/bake.h"
#include "posemls/base/progress.h"

namespace posemls {

enum class TargetEncoding { PerFrame, Compressed };

/// "per-frame" or "compressed".
const char* targetEncodingName(TargetEncoding encoding);
/// Inverse of targetEncodingName; throws ExportError listing the valid names.
TargetEncoding targetEncodingFromName(const std::string& name);

struct MorphTargets {
  std::size_t vertexCount = 0;
  std::size_t frameCount = 0;
  std::size_t targetCount = 0;
  std::vector<Eigen::Vector3f> positionDeltas;  ///< targetCount x #V, target-major
  std::vector<Eigen::Vector3f> normalDeltas;    ///< the same shape, or empty
  std::vector<float> weights;                   ///< frameCount x targetCount, frame-major
  std::vector<float> defaultWeights;            ///< with no animation playing (glTF mesh.weights); empty: frame 0's
  std::vector<std::string> names;               ///< one per target

  /// Target k's position deltas (#V).
  std::span<const Eigen::Vector3f> positionsOf(std::size_t k) const {
    return {positionDeltas.data() + k * vertexCount, vertexCount};
  }
  /// Target k's normal deltas (#V); empty without normals.
  std::span<const Eigen::Vector3f> normalsOf(std::size_t k) const {
    if (normalDeltas.empty()) return {};
    return {normalDeltas.data() + k * vertexCount, vertexCount};
  }
};

/// One target per baked frame (target f = frame f's displacement from `rest`), one-hot
/// weights. Normal deltas when `baked` has normals and `restNormals` is given.
MorphTargets perFrameTargets(const BakedAnimation& baked, const std::vector<Eigen::Vector3f>& rest,
                             const std::vector<Eigen::Vector3f>& restNormals = {});

struct CompressionOptions {
  float maxError = 0.0f;         ///< the largest vertex error allowed over all frames, in mesh units (> 0)
  std::size_t maxTargets = 256;  ///< never more targets than this (0: no limit but the frame count)
};

/// The smallest basis (by bisection on K) whose reconstruction error over all baked frames
/// is within options.maxError, capped at options.maxTargets (then the error reached may
/// be larger: see reconstructionError). No targets when nothing moves. Normal deltas use
/// the same weights (least squares on the basis). Throws ExportError on a bad bound,
/// Cancelled when `progress` returns false.
MorphTargets compressedTargets(const BakedAnimation& baked, const std::vector<Eigen::Vector3f>& rest,
                               const std::vector<Eigen::Vector3f>& restNormals, const CompressionOptions& options,
                               const ProgressCallback& progress = {});

/// The largest distance, over all baked frames and vertices, between the baked position
/// and rest + sum_k w_k target_k.
double reconstructionError(const BakedAnimation& baked, const std::vector<Eigen::Vector3f>& rest, const MorphTargets& targets);

/// Sets to zero every position delta shorter than `threshold` (and the normal delta of
/// the same vertex), so that targets which move few vertices can be stored sparsely.
/// Returns the number of deltas zeroed.
std::size_t dropTinyDeltas(MorphTargets& targets, float threshold);

/// What weightsIntoUnitRange moves out of the targets, per vertex (normals empty when
/// the targets have none).
struct TargetOffset {
  std::vector<Eigen::Vector3f> positions, normals;
  bool isZero() const;
};

/// Maps each target's weights into [0, 1], for viewers that clamp them there (Blender's
/// glTF importer keeps a shape key's value in [0, 1], widened only by the first frame's
/// and the default weight): with [lo, hi] the target's weight range and 0,
///   w' = (w - lo) / (hi - lo),  target' = (hi - lo) target,
/// and the rest, sum_k lo_k target_k, returned: the caller adds it to the base mesh, or
/// appends it as a target (appendOffsetTarget). defaultWeights become -lo / (hi - lo),
/// which show the base as it was. The same animation, in real arithmetic.
TargetOffset weightsIntoUnitRange(MorphTargets& targets);

/// Appends `offset` as one more target ("offset"), at weight 1 in every frame and by
/// default: where the base must keep its positions and unit normals. Nothing if zero.
void appendOffsetTarget(MorphTargets& targets, const TargetOffset& offset);

/// The steps of a SHORT normalized delta (KHR_mesh_quantization): a multiple of 1/32767.
inline constexpr float kShortDeltaSteps = 32767.0f;

/// Rounds the deltas of every target that lies within [-1, 1] (per component) to
/// multiples of 1/kShortDeltaSteps, which a SHORT normalized accessor holds exactly: half
/// the bytes of floats for an error of at most 1/65534 per component and unit weight.
/// Other targets stay floats. Returns how many were rounded. Position targets only.
std::size_t roundDeltasToShorts(MorphTargets& targets);

/// True if every delta of `deltas` is within [-1, 1] and on the 1/kShortDeltaSteps grid.
bool onShortGrid(std::span<const Eigen::Vector3f> deltas);

}  // namespace posemls
