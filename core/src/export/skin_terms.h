#pragma once
// Private to core: the least-squares terms of the skin fit (skin_fit.cpp) for one set of
// joint transforms. For vertex v at rest position p, joint j's skinned track is
// M_j(f) p over the baked frames f; the fit needs, per vertex, each joint's residual
// sum_f |M_j(f) p - q_v(f)|^2 and, over a few candidate joints, H = A^T A and g = A^T b
// (A's columns the candidates' tracks, b the baked track q_v). Summed over the frames
// once per fit, as the products G_jk = sum_f [M_j | t_j]^T [M_k | t_k] and, per block of
// vertices (one matrix product), u_vj = sum_f [M_j | t_j]^T q_v(f), each costs O(joints)
// rather than O(joints x frames). Rigs of more than kPairedJoints joints, whose products
// would not fit in memory, sum over the frames per vertex instead.

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <cstdint>
#include <vector>

#include "posemls/animation/bake.h"

namespace posemls::detail {

/// The most candidate joints a vertex's system has (2 x 8 influences, and 8 more): its
/// matrices live on the stack.
inline constexpr int kMaxCandidates = 24;
using CandidateMatrix = Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::ColMajor, kMaxCandidates, kMaxCandidates>;
using CandidateVector = Eigen::Matrix<double, Eigen::Dynamic, 1, Eigen::ColMajor, kMaxCandidates, 1>;

class SkinTerms {
 public:
  /// The most joints whose pairwise products are kept (256: 8 MB).
  static constexpr std::size_t kPairedJoints = 256;

  /// `transforms`: frames x joints, frame-major. `paired` false forces the per-frame
  /// sums (the tests compare the two).
  SkinTerms(const BakedAnimation& baked, const std::vector<Eigen::Affine3f>& transforms, std::size_t joints, bool paired = true);

  /// Sums the baked positions of vertices [start, end) over the frames; the queries
  /// below ask about those vertices only. Not concurrently with the queries.
  void prepare(std::size_t start, std::size_t end);

  /// sum_f |M_j(f) p - q_v(f)|^2.
  double residual(std::size_t v, const Eigen::Vector3f& p, std::size_t j) const;

  /// H = A^T A and g = A^T b over `candidates` (at most kMaxCandidates; see the top).
  void system(std::size_t v, const Eigen::Vector3f& p, const std::vector<std::uint16_t>& candidates, CandidateMatrix& h,
              CandidateVector& g) const;

 private:
  const BakedAnimation& baked_;
  const std::vector<Eigen::Affine3f>& transforms_;
  std::size_t joints_, frames_;
  bool paired_;
  Eigen::MatrixXd stacked_;  ///< 4J x 3F: [M_j(f) | t_j(f)]^T in block (j, f)
  Eigen::MatrixXd gram_;     ///< 4J x 4J: block (j, k) is G_jk
  std::size_t start_ = 0;
  Eigen::MatrixXd u_;        ///< 4J x block: u_vj
  Eigen::VectorXd squares_;  ///< per vertex of the block: sum_f |q_v(f)|^2
};

}  // namespace posemls::detail
