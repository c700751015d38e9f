#pragma once
// Linear-blend-skinning weights fitted to a baked MLS animation (the skinning-decomposition
// problem with the bones' transforms known): for every vertex v, at most `influences`
// joints j with weights w_vj >= 0, sum_j w_vj = 1, minimising over all baked frames f
//   sum_f | sum_j w_vj M_j(f) p_v - q_v(f) |^2  +  beta | w_v - prior_v |^2,
// where M_j(f) is joint j's skinning transform (rest space to posed space: the handle's
// global transform), p_v the rest position and q_v(f) the MLS result. The prior is the
// deformer's own MLS weights on the first pass (it decides between joints that move
// alike, e.g. ones that never move in the clip) and, on the smoothing passes, the
// neighbours' mean of the pass before, so that neighbouring vertices do not jump.

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <cstdint>
#include <vector>

#include "posemls/animation/bake.h"
#include "posemls/base/progress.h"
#include "posemls/mesh/mesh.h"
#include "posemls/mls/weights.h"

namespace posemls {

struct Rig;
struct Clip;

struct SkinFitOptions {
  int influences = 4;         ///< joints per vertex, 1..8 (glTF: 4 per JOINTS_n/WEIGHTS_n set)
  double priorWeight = 1e-7;  ///< beta of the first pass, per frame, in units of the diagonal squared
  /// beta of the smoothing passes, the same units (0: none). 1e-3 and 3 passes take a
  /// quarter off the weights' mean jump along an edge on figure_wave for 8% more RMS
  /// error (rigs/SCHEMA.md, "Skinned export").
  double smoothing = 1e-3;
  int smoothingPasses = 3;  ///< each towards the neighbours' mean of the pass before
  int refinements = 3;      ///< fitSkin: rounds of rigid joint transforms fitted to the weights (0: none)
};

/// The steps of a skin weight: what an UNSIGNED_SHORT normalized WEIGHTS_n holds exactly.
inline constexpr float kSkinWeightSteps = 65535.0f;

/// Per vertex, `influences` (joint, weight) pairs: weights non-negative multiples of
/// 1/kSkinWeightSteps whose steps sum to exactly kSkinWeightSteps, unused slots joint 0
/// with weight 0, slots by decreasing weight.
struct SkinWeights {
  std::size_t vertexCount = 0;
  std::size_t jointCount = 0;
  int influences = 4;
  std::vector<std::uint16_t> joints;  ///< #V x influences
  std::vector<float> weights;         ///< #V x influences
};

/// The skinning transforms of `rig`'s handles (rest to posed: each handle's global
/// transform) at every frame of `baked`, which bakes `clips` in order: frames x handles,
/// frame-major.
std::vector<Eigen::Affine3f> skinningTransforms(const Rig& rig, const std::vector<const Clip*>& clips,
                                                const BakedAnimation& baked);

/// Fits the weights (see the top of this file). `transforms` from skinningTransforms,
/// `prior` the deformer's weights (its handle count is the joint count); the smoothing
/// pass's neighbours are `rest`'s edges (k nearest neighbours for points, see
/// buildEdgeGraph). Throws ExportError on bad options, Cancelled when `progress` returns false.
SkinWeights fitSkinWeights(const BakedAnimation& baked, const Mesh& rest, const std::vector<Eigen::Affine3f>& transforms,
                           const HandleWeights& prior, const SkinFitOptions& options = {}, const ProgressCallback& progress = {});

/// The weights and the joints' skinning transforms of a fit (see fitSkin).
struct SkinFit {
  SkinWeights weights;
  std::vector<Eigen::Affine3f> transforms;  ///< frames x joints, frame-major
  bool refined = false;                     ///< the transforms were refined (rigid, fitted), not the handles' posed ones
};

/// Weights fitted to `transforms` (the handles' posed ones), then options.refinements
/// rounds of Dem Bones' alternation: per frame, each joint's transform the rigid one
/// (weighted Procrustes) that best fits the baked positions given the other joints, then
/// the weights again. Keeps whichever of the two lowers the RMS error over the frames,
/// and smooths only its weights (the rounds' weights only steer the transforms).
/// Progress and errors as fitSkinWeights.
SkinFit fitSkin(const BakedAnimation& baked, const Mesh& rest, const std::vector<Eigen::Affine3f>& transforms,
                const HandleWeights& prior, const SkinFitOptions& options = {}, const ProgressCallback& progress = {});

/// Vertex v skinned at frame f: (sum_j w_vj M_j(f)) applied to `point` (a rest-space point).
Eigen::Vector3f skinPoint(const SkinWeights& skin, const std::vector<Eigen::Affine3f>& transforms, std::size_t frame,
                          std::size_t v, const Eigen::Vector3f& point);

/// The blended transform sum_j w_vj M_j(f) of vertex v at frame f.
Eigen::Affine3f blendedTransform(const SkinWeights& skin, const std::vector<Eigen::Affine3f>& transforms, std::size_t frame,
                                 std::size_t v);

struct SkinError {
  double rms = 0.0;      ///< root mean square vertex distance over all frames and vertices
  double largest = 0.0;  ///< the largest vertex distance
};

/// The distance between the skinned rest mesh (plus `restOffsets`, frames x #V, if not
/// empty: the correctives' displacement in rest space) and the baked positions.
SkinError skinError(const BakedAnimation& baked, const std::vector<Eigen::Vector3f>& rest, const SkinWeights& skin,
                    const std::vector<Eigen::Affine3f>& transforms, const std::vector<Eigen::Vector3f>& restOffsets = {});

}  // namespace posemls
