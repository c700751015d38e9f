#include "posemls/export/morph_targets.h"
#include "posemls/base/enum_names.h"

#include <Eigen/Eigenvalues>
#include <algorithm>
#include <atomic>
#include <cmath>
#include <cstdio>

#include "posemls/base/errors.h"

namespace posemls {

namespace {

using MatrixXfCol = Eigen::Matrix<float, Eigen::Dynamic, Eigen::Dynamic, Eigen::ColMajor>;
using ConstMap = Eigen::Map<const MatrixXfCol>;

/// Rows of a displacement matrix per work block: a multiple of 3 (whole vertices).
constexpr Eigen::Index kBlockRows = 3 * 1024;

std::string frameName(double frame) {
  char text[48];
  std::snprintf(text, sizeof text, "frame %g", frame);
  return text;
}

std::string basisName(std::size_t k) {
  char text[32];
  std::snprintf(text, sizeof text, "basis %03zu", k);
  return text;
}

/// The frames' displacements from the rest state as a 3V x F matrix (one column per
/// frame), read in blocks of whole vertices so that it is never stored whole.
class Displacements {
 public:
  Displacements(const std::vector<Eigen::Vector3f>& frames, std::size_t frameCount, const std::vector<Eigen::Vector3f>& rest)
      : frames_(frames.data()->data(), Eigen::Index(3 * rest.size()), Eigen::Index(frameCount)),
        rest_(rest.data()->data(), Eigen::Index(3 * rest.size())) {}

  Eigen::Index rows() const { return frames_.rows(); }
  Eigen::Index cols() const { return frames_.cols(); }
  /// Rows [r, r + n): n x F.
  MatrixXfCol block(Eigen::Index r, Eigen::Index n) const { return frames_.middleRows(r, n).colwise() - rest_.segment(r, n); }
  /// Calls work(r, block) for every block of rows on all cores (`work` must be thread-safe).
  template <class Work>
  void forEachBlock(Work&& work) const {
#pragma omp parallel for schedule(dynamic, 4)
    for (Eigen::Index r = 0; r < rows(); r += kBlockRows) work(r, block(r, std::min(kBlockRows, rows() - r)));
  }

 private:
  ConstMap frames_;
  Eigen::Map<const Eigen::VectorXf> rest_;
};

/// G = D^T D in double, accumulated per block of rows on all cores.
Eigen::MatrixXd gramMatrix(const Displacements& d) {
  const Eigen::Index n = d.cols();
  Eigen::MatrixXd gram = Eigen::MatrixXd::Zero(n, n);
#pragma omp parallel
  {
    Eigen::MatrixXd local = Eigen::MatrixXd::Zero(n, n);
#pragma omp for schedule(dynamic, 4)
    for (Eigen::Index r = 0; r < d.rows(); r += kBlockRows) {
      const Eigen::MatrixXd block = d.block(r, std::min(kBlockRows, d.rows() - r)).cast<double>();
      local.selfadjointView<Eigen::Lower>().rankUpdate(block.transpose());
    }
#pragma omp critical(gram_sum)
    gram += local;
  }
  return gram.selfadjointView<Eigen::Lower>();
}

/// The largest vertex length over the columns of a residual block (rows: whole vertices).
double largestVertexError(const MatrixXfCol& residual) {
  float worst = 0.0f;
  for (Eigen::Index f = 0; f < residual.cols(); ++f)
    for (Eigen::Index v = 0; v < residual.rows(); v += 3) worst = std::max(worst, residual.col(f).segment<3>(v).squaredNorm());
  return std::sqrt(double(worst));
}

/// The largest vertex error of D - D V V^T (V: F x K orthonormal columns), or, as soon as
/// one is found, any value above `stopAbove`.
double projectionError(const Displacements& d, const MatrixXfCol& basis, double stopAbove) {
  double worst = 0.0;
  std::atomic<bool> stop = false;
  d.forEachBlock([&](Eigen::Index, const MatrixXfCol& block) {
    if (stop.load(std::memory_order_relaxed)) return;
    const MatrixXfCol coefficients = block * basis;
    const double error = largestVertexError(block - coefficients * basis.transpose());
#pragma omp critical(projection_error)
    worst = std::max(worst, error);
    if (error > stopAbove) stop = true;
  });
  return worst;
}

}  // namespace

namespace {
constexpr EnumName<TargetEncoding> kTargetEncodingNames[] = {{TargetEncoding::PerFrame, "per-frame"},
                                                             {TargetEncoding::Compressed, "compressed"}};
}  // namespace

const char* targetEncodingName(TargetEncoding encoding) { return enumName(kTargetEncodingNames, encoding); }

TargetEncoding targetEncodingFromName(const std::string& name) {
  return requireEnumName<ExportError>(kTargetEncodingNames, name, "target encoding");
}

MorphTargets perFrameTargets(const BakedAnimation& baked, const std::vector<Eigen::Vector3f>& rest,
                             const std::vector<Eigen::Vector3f>& restNormals) {
  MorphTargets targets;
  targets.vertexCount = rest.size();
  targets.frameCount = targets.targetCount = baked.frameCount();
  targets.positionDeltas.resize(baked.positions.size());
  const bool normals = !baked.normals.empty() && restNormals.size() == rest.size();
  if (normals) targets.normalDeltas.resize(baked.normals.size());
  for (std::size_t f = 0; f < baked.frameCount(); ++f) {
    for (std::size_t v = 0; v < rest.size(); ++v) {
      targets.positionDeltas[f * rest.size() + v] = baked.positionsAt(f)[v] - rest[v];
      if (normals) targets.normalDeltas[f * rest.size() + v] = baked.normalsAt(f)[v] - restNormals[v];
    }
    targets.names.push_back(frameName(baked.frames[f]));
  }
  targets.weights.assign(targets.frameCount * targets.targetCount, 0.0f);
  for (std::size_t f = 0; f < targets.frameCount; ++f) targets.weights[f * targets.targetCount + f] = 1.0f;
  return targets;
}

MorphTargets compressedTargets(const BakedAnimation& baked, const std::vector<Eigen::Vector3f>& rest,
                               const std::vector<Eigen::Vector3f>& restNormals, const CompressionOptions& options,
                               const ProgressCallback& progress) {
  if (!(options.maxError > 0.0f) || !std::isfinite(options.maxError))
    throw ExportError("compressed targets: the error bound must be a positive number, got " + std::to_string(options.maxError));
  MorphTargets targets;
  targets.vertexCount = rest.size();
  targets.frameCount = baked.frameCount();
  const Displacements d(baked.positions, baked.frameCount(), rest);
  const Eigen::MatrixXd gram = gramMatrix(d);
  reportProgress(progress, 0.4);

  // Eigenvectors of the Gram matrix by decreasing eigenvalue (= squared singular value).
  const Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> eigen(gram);
  const Eigen::VectorXd lambda = eigen.eigenvalues().reverse();
  const Eigen::MatrixXd v = eigen.eigenvectors().rowwise().reverse();
  // Directions with a singular value under 1e-6 of the largest are noise of the float data.
  std::size_t rank = 0;
  while (rank < std::size_t(lambda.size()) && lambda[Eigen::Index(rank)] > 1e-12 * lambda[0] && lambda[Eigen::Index(rank)] > 0.0)
    ++rank;
  const std::size_t cap = options.maxTargets == 0 ? rank : std::min(rank, options.maxTargets);
  const auto fits = [&](std::size_t k) {
    const MatrixXfCol basis = v.leftCols(Eigen::Index(k)).cast<float>();
    return projectionError(d, basis, options.maxError) <= options.maxError;
  };

  // Gallop up (1, 2, 4, ...) then bisect, so the cost follows the K found, not the frame count.
  std::size_t k = 0;
  if (cap > 0 && projectionError(d, MatrixXfCol(d.cols(), 0), options.maxError) > options.maxError) {
    std::size_t low = 0, high = 1;
    bool highFits = fits(high);
    while (!highFits && high < cap) {
      low = high;
      high = std::min(cap, 2 * high);
      highFits = fits(high);
      reportProgress(progress, 0.4 + 0.4 * double(high) / double(cap));
    }
    while (highFits && high - low > 1) {  // low never fits, high does
      const std::size_t middle = (low + high) / 2;
      (fits(middle) ? high : low) = middle;
    }
    k = high;
  }
  reportProgress(progress, 0.85);

  // Targets U = D V_K S^-1 (unit columns), weights W = S V_K^T; normals share W.
  targets.targetCount = k;
  const Eigen::VectorXd sigma = lambda.head(Eigen::Index(k)).cwiseSqrt();
  const MatrixXfCol toTargets = (v.leftCols(Eigen::Index(k)) * sigma.cwiseInverse().asDiagonal()).cast<float>();
  targets.positionDeltas.resize(k * rest.size());
  // No target (k = 0): an empty map over no data (data()->data() on an empty vector is UB).
  Eigen::Map<MatrixXfCol> positionTargets(k > 0 ? targets.positionDeltas.data()->data() : nullptr, d.rows(), Eigen::Index(k));
  d.forEachBlock([&](Eigen::Index r, const MatrixXfCol& block) {
    positionTargets.middleRows(r, block.rows()).noalias() = block * toTargets;
  });
  if (!baked.normals.empty() && restNormals.size() == rest.size() && k > 0) {
    const Displacements normalDeltas(baked.normals, baked.frameCount(), restNormals);
    targets.normalDeltas.resize(k * rest.size());
    Eigen::Map<MatrixXfCol> normalTargets(targets.normalDeltas.data()->data(), d.rows(), Eigen::Index(k));
    normalDeltas.forEachBlock([&](Eigen::Index r, const MatrixXfCol& block) {
      normalTargets.middleRows(r, block.rows()).noalias() = block * toTargets;
    });
  }
  targets.weights.resize(targets.frameCount * k);
  for (std::size_t f = 0; f < targets.frameCount; ++f)
    for (std::size_t j = 0; j < k; ++j)
      targets.weights[f * k + j] = float(sigma[Eigen::Index(j)] * v(Eigen::Index(f), Eigen::Index(j)));
  for (std::size_t j = 0; j < k; ++j) targets.names.push_back(basisName(j));
  reportProgress(progress, 1.0);
  return targets;
}

double reconstructionError(const BakedAnimation& baked, const std::vector<Eigen::Vector3f>& rest, const MorphTargets& targets) {
  const Displacements d(baked.positions, baked.frameCount(), rest);
  const auto k = Eigen::Index(targets.targetCount);
  const ConstMap deltas(k > 0 ? targets.positionDeltas.data()->data() : nullptr, d.rows(), k);
  // weights are frame-major F x K: column f of this K x F map holds frame f's weights.
  const ConstMap weights(targets.weights.data(), k, d.cols());
  double worst = 0.0;
  d.forEachBlock([&](Eigen::Index r, const MatrixXfCol& block) {
    const double error =
        k > 0 ? largestVertexError(block - deltas.middleRows(r, block.rows()) * weights) : largestVertexError(block);
#pragma omp critical(reconstruction_error)
    worst = std::max(worst, error);
  });
  return worst;
}

std::size_t dropTinyDeltas(MorphTargets& targets, float threshold) {
  std::size_t dropped = 0;
  const float squared = threshold * threshold;
  for (std::size_t i = 0; i < targets.positionDeltas.size(); ++i) {
    if (targets.positionDeltas[i].isZero(0.0f) || targets.positionDeltas[i].squaredNorm() >= squared) continue;
    targets.positionDeltas[i].setZero();
    if (!targets.normalDeltas.empty()) targets.normalDeltas[i].setZero();
    ++dropped;
  }
  return dropped;
}

bool TargetOffset::isZero() const {
  const auto zero = [](const std::vector<Eigen::Vector3f>& values) {
    return std::all_of(values.begin(), values.end(), [](const Eigen::Vector3f& v) { return v.isZero(0.0f); });
  };
  return zero(positions) && zero(normals);
}

TargetOffset weightsIntoUnitRange(MorphTargets& targets) {
  const std::size_t frames = targets.frameCount, count = targets.targetCount, vertices = targets.vertexCount;
  const bool normals = !targets.normalDeltas.empty();
  TargetOffset offset;
  offset.positions.assign(vertices, Eigen::Vector3f::Zero());
  if (normals) offset.normals.assign(vertices, Eigen::Vector3f::Zero());
  if (targets.defaultWeights.size() != count)
    targets.defaultWeights.assign(targets.weights.begin(), targets.weights.begin() + std::ptrdiff_t(frames > 0 ? count : 0));
  for (std::size_t k = 0; k < count; ++k) {
    float lo = 0.0f, hi = 0.0f;
    for (std::size_t f = 0; f < frames; ++f) {
      lo = std::min(lo, targets.weights[f * count + k]);
      hi = std::max(hi, targets.weights[f * count + k]);
    }
    if (lo == 0.0f && hi <= 1.0f) continue;  // already in [0, 1], from 0: as it is
    const float range = hi - lo;
    const auto shift = [&](std::vector<Eigen::Vector3f>& deltas, std::vector<Eigen::Vector3f>& left) {
      Eigen::Vector3f* target = deltas.data() + k * vertices;
      for (std::size_t v = 0; v < vertices; ++v) {
        left[v] += lo * target[v];
        target[v] *= range;
      }
    };
    shift(targets.positionDeltas, offset.positions);
    if (normals) shift(targets.normalDeltas, offset.normals);
    for (std::size_t f = 0; f < frames; ++f) targets.weights[f * count + k] = (targets.weights[f * count + k] - lo) / range;
    targets.defaultWeights[k] = (targets.defaultWeights[k] - lo) / range;
  }
  return offset;
}

void appendOffsetTarget(MorphTargets& targets, const TargetOffset& offset) {
  if (offset.isZero()) return;
  const std::size_t count = targets.targetCount;
  std::vector<float> weights;
  weights.reserve(targets.frameCount * (count + 1));
  for (std::size_t f = 0; f < targets.frameCount; ++f) {
    weights.insert(weights.end(), targets.weights.begin() + std::ptrdiff_t(f * count),
                   targets.weights.begin() + std::ptrdiff_t((f + 1) * count));
    weights.push_back(1.0f);
  }
  targets.weights = std::move(weights);
  targets.positionDeltas.insert(targets.positionDeltas.end(), offset.positions.begin(), offset.positions.end());
  if (!targets.normalDeltas.empty())
    targets.normalDeltas.insert(targets.normalDeltas.end(), offset.normals.begin(), offset.normals.end());
  targets.defaultWeights.push_back(1.0f);
  targets.names.push_back("offset");
  ++targets.targetCount;
}

std::size_t roundDeltasToShorts(MorphTargets& targets) {
  if (!targets.normalDeltas.empty()) throw ExportError("short deltas: targets with normal deltas are not supported");
  std::size_t rounded = 0;
  for (std::size_t k = 0; k < targets.targetCount; ++k) {
    Eigen::Vector3f* deltas = targets.positionDeltas.data() + k * targets.vertexCount;
    float largest = 0.0f;
    for (std::size_t v = 0; v < targets.vertexCount; ++v) largest = std::max(largest, deltas[v].cwiseAbs().maxCoeff());
    if (!(largest <= 1.0f)) continue;  // beyond a normalized short: stays float
    for (std::size_t v = 0; v < targets.vertexCount; ++v)
      deltas[v] = (deltas[v] * kShortDeltaSteps).array().round() / kShortDeltaSteps;
    ++rounded;
  }
  return rounded;
}

bool onShortGrid(std::span<const Eigen::Vector3f> deltas) {
  for (const Eigen::Vector3f& d : deltas)
    for (int c = 0; c < 3; ++c) {
      const float steps = d[c] * kShortDeltaSteps;
      if (!(std::abs(d[c]) <= 1.0f) || std::abs(steps - std::round(steps)) > 1e-3f) return false;
    }
  return true;
}

}  // namespace posemls
