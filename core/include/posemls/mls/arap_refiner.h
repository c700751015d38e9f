#pragma once
// An as-rigid-as-possible post-pass (Sorkine & Alexa 2007) over a deformation: starting
// from the MLS result x0, a few local/global iterations of
//   E(x) = sum_ij w_ij |(x_i - x_j) - R_i (p_i - p_j)|^2 + pull sum_i m_i |x_i - x0_i|^2 / l^2
// (w_ij cotangent weights, p the rest mesh, m_i vertex areas, l the mean edge length), the
// system prefactored once at rest. It straightens edges a blend stretched and unfolds
// triangles while the pull keeps the parts where the bones put them.

#include <Eigen/Core>
#include <memory>
#include <span>

#include "posemls/mesh/mesh.h"

namespace posemls {

class ArapRefiner {
 public:
  /// Factorises the system for `rest` (throws SolveError if it cannot). `pull` > 0: larger
  /// keeps closer to the MLS result; `pullScale` (empty, or one factor > 0 per vertex)
  /// scales it per vertex (strong where one bone holds a vertex, weak at its joints).
  ArapRefiner(const Mesh& rest, float pull, std::span<const float> pullScale = {});
  ~ArapRefiner();
  ArapRefiner(ArapRefiner&&) noexcept;
  ArapRefiner& operator=(ArapRefiner&&) noexcept;

  /// Refines `positions` (the rest order, the MLS result on entry) in place.
  void refine(std::span<Eigen::Vector3f> positions, int iterations) const;

 private:
  struct State;
  std::unique_ptr<State> state_;
};

}  // namespace posemls
