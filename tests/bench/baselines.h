#pragma once
// The two baselines every mode is compared with, over the deformer's own weights:
// linear blend skinning (the cheapest per-vertex blend, a lower bound) and a naive
// exact rigid MLS with Eigen's JacobiSVD per vertex.

#include <Eigen/Geometry>
#include <span>
#include <vector>

#include "posemls/mls/deformer.h"

namespace posemls::bench {

/// v' = sum_i w_i (A_i v + t_i) with each handle's global transform; blocked and
/// vectorised like the deformer, on `threads` threads.
void linearBlendSkinning(const Deformer& deformer, const std::vector<Eigen::Affine3f>& globals, const std::vector<float>& restSoA,
                         std::span<Eigen::Vector3f> out, int threads);

/// Rigid MLS per vertex, written plainly: sums per vertex, then a 3x3 JacobiSVD.
void naiveSvdRigid(const Deformer& deformer, const std::vector<PosedHandle>& posed, const Mesh& rest,
                   std::span<Eigen::Vector3f> out, int threads);

}  // namespace posemls::bench
