#include "baselines.h"

#include <Eigen/SVD>
#include <algorithm>

namespace posemls::bench {

void linearBlendSkinning(const Deformer& deformer, const std::vector<Eigen::Affine3f>& globals, const std::vector<float>& restSoA,
                         std::span<Eigen::Vector3f> out, int threads) {
  constexpr int kBlock = 64;
  const HandleWeights& w = deformer.weights();
  const std::size_t n = w.vertexCount;
  const auto blocks = static_cast<std::ptrdiff_t>((n + kBlock - 1) / kBlock);
  const float* xs = restSoA.data();
  const float* ys = xs + n;
  const float* zs = ys + n;
  float* target = out.data()->data();
  std::vector<std::array<float, 12>> matrices(globals.size());
  for (std::size_t h = 0; h < globals.size(); ++h)
    for (int r = 0; r < 3; ++r)
      for (int c = 0; c < 4; ++c) matrices[h][r * 4 + c] = globals[h].matrix()(r, c);
#pragma omp parallel num_threads(threads)
  {
    alignas(64) float m[12][kBlock];
#pragma omp for schedule(static)
    for (std::ptrdiff_t b = 0; b < blocks; ++b) {
      const std::size_t begin = std::size_t(b) * kBlock;
      const int count = static_cast<int>(std::min<std::size_t>(kBlock, n - begin));
      for (int e = 0; e < 12; ++e) std::fill_n(m[e], count, 0.0f);
      for (std::size_t h = 0; h < matrices.size(); ++h) {
        const float* __restrict wh = w.weightsOf(h) + begin;
        const auto& a = matrices[h];
        for (int e = 0; e < 12; ++e)
          for (int k = 0; k < count; ++k) m[e][k] += wh[k] * a[e];
      }
      for (int k = 0; k < count; ++k) {
        const float x = xs[begin + k], y = ys[begin + k], z = zs[begin + k];
        float* o = target + 3 * (begin + k);
        o[0] = m[0][k] * x + m[1][k] * y + m[2][k] * z + m[3][k];
        o[1] = m[4][k] * x + m[5][k] * y + m[6][k] * z + m[7][k];
        o[2] = m[8][k] * x + m[9][k] * y + m[10][k] * z + m[11][k];
      }
    }
  }
}

void naiveSvdRigid(const Deformer& deformer, const std::vector<PosedHandle>& posed, const Mesh& rest,
                   std::span<Eigen::Vector3f> out, int threads) {
  const HandleWeights& w = deformer.weights();
  const std::vector<Handle>& handles = deformer.handles();
  const auto n = static_cast<std::ptrdiff_t>(w.vertexCount);
  const std::size_t h = handles.size();
#pragma omp parallel for num_threads(threads) schedule(static)
  for (std::ptrdiff_t v = 0; v < n; ++v) {
    Eigen::Vector3f ps = Eigen::Vector3f::Zero(), qs = Eigen::Vector3f::Zero();
    for (std::size_t i = 0; i < h; ++i) {
      const float lambda = w.lambdasOf(i) ? w.lambdasOf(i)[v] : 0.0f;
      const Handle& handle = handles[i];
      ps += w.weightsOf(i)[v] * (handle.head + lambda * (handle.tail - handle.head));
      qs += w.weightsOf(i)[v] * (posed[i].head + lambda * (posed[i].tail - posed[i].head));
    }
    Eigen::Matrix3f c = Eigen::Matrix3f::Zero();
    for (std::size_t i = 0; i < h; ++i) {
      const float lambda = w.lambdasOf(i) ? w.lambdasOf(i)[v] : 0.0f;
      const Handle& handle = handles[i];
      const Eigen::Vector3f p = handle.head + lambda * (handle.tail - handle.head) - ps;
      const Eigen::Vector3f q = posed[i].head + lambda * (posed[i].tail - posed[i].head) - qs;
      c += w.weightsOf(i)[v] * q * p.transpose();
      if (w.lambdasOf(i)) c += w.weightsOf(i)[v] * handle.semiMajor() * handle.semiMajor() * posed[i].linear;
    }
    Eigen::JacobiSVD<Eigen::Matrix3f> svd(c, Eigen::ComputeFullU | Eigen::ComputeFullV);
    Eigen::Matrix3f d = Eigen::Matrix3f::Identity();
    d(2, 2) = (svd.matrixU() * svd.matrixV().transpose()).determinant() < 0 ? -1.0f : 1.0f;
    out[v] = svd.matrixU() * d * svd.matrixV().transpose() * (rest.positions[v] - ps) + qs;
  }
}

}  // namespace posemls::bench
