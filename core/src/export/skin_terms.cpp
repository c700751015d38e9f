#include "export/skin_terms.h"

namespace posemls::detail {

SkinTerms::SkinTerms(const BakedAnimation& baked, const std::vector<Eigen::Affine3f>& transforms, std::size_t joints, bool paired)
    : baked_(baked),
      transforms_(transforms),
      joints_(joints),
      frames_(baked.frameCount()),
      paired_(paired && joints <= kPairedJoints) {
  if (!paired_) return;
  stacked_.resize(Eigen::Index(4 * joints_), Eigen::Index(3 * frames_));
  for (std::size_t f = 0; f < frames_; ++f)
    for (std::size_t j = 0; j < joints_; ++j)
      stacked_.block<4, 3>(Eigen::Index(4 * j), Eigen::Index(3 * f)) =
          transforms_[f * joints_ + j].matrix().topRows<3>().transpose().cast<double>();
  gram_ = stacked_ * stacked_.transpose();
}

void SkinTerms::prepare(std::size_t start, std::size_t end) {
  start_ = start;
  if (!paired_) return;
  const auto count = Eigen::Index(end - start);
  Eigen::MatrixXd tracks(Eigen::Index(3 * frames_), count);  // column b: q_(start+b) over the frames
  for (std::size_t f = 0; f < frames_; ++f) {
    const auto positions = baked_.positionsAt(f);
    for (Eigen::Index b = 0; b < count; ++b)
      tracks.block<3, 1>(Eigen::Index(3 * f), b) = positions[start + std::size_t(b)].cast<double>();
  }
  u_.noalias() = stacked_ * tracks;
  squares_ = tracks.colwise().squaredNorm().transpose();
}

double SkinTerms::residual(std::size_t v, const Eigen::Vector3f& p, std::size_t j) const {
  if (!paired_) {
    double sum = 0.0;
    for (std::size_t f = 0; f < frames_; ++f)
      sum += double((transforms_[f * joints_ + j] * p - baked_.positionsAt(f)[v]).squaredNorm());
    return sum;
  }
  const Eigen::Vector4d q = p.cast<double>().homogeneous();
  const auto b = Eigen::Index(v - start_), at = Eigen::Index(4 * j);
  return q.dot(gram_.block<4, 4>(at, at) * q) - 2.0 * q.dot(u_.block<4, 1>(at, b)) + squares_[b];
}

void SkinTerms::system(std::size_t v, const Eigen::Vector3f& p, const std::vector<std::uint16_t>& candidates, CandidateMatrix& h,
                       CandidateVector& g) const {
  const auto n = Eigen::Index(candidates.size());
  h.resize(n, n);
  g.resize(n);
  if (!paired_) {
    Eigen::MatrixXd a(Eigen::Index(3 * frames_), n);
    Eigen::VectorXd target(Eigen::Index(3 * frames_));
    for (std::size_t f = 0; f < frames_; ++f) {
      const Eigen::Affine3f* frame = transforms_.data() + f * joints_;
      for (Eigen::Index c = 0; c < n; ++c)
        a.block<3, 1>(Eigen::Index(3 * f), c) = (frame[candidates[std::size_t(c)]] * p).cast<double>();
      target.segment<3>(Eigen::Index(3 * f)) = baked_.positionsAt(f)[v].cast<double>();
    }
    h.noalias() = a.transpose() * a;
    g.noalias() = a.transpose() * target;
    return;
  }
  const Eigen::Vector4d q = p.cast<double>().homogeneous();
  const auto b = Eigen::Index(v - start_);
  for (Eigen::Index c = 0; c < n; ++c) {
    const auto row = Eigen::Index(4 * candidates[std::size_t(c)]);
    g[c] = q.dot(u_.block<4, 1>(row, b));
    for (Eigen::Index d = c; d < n; ++d)
      h(c, d) = h(d, c) = q.dot(gram_.block<4, 4>(row, Eigen::Index(4 * candidates[std::size_t(d)])) * q);
  }
}

}  // namespace posemls::detail
