#include "posemls/mls/deformer.h"
#include "posemls/base/enum_names.h"

#include <omp.h>
#include <Eigen/Geometry>
#include <algorithm>

#include "mls/mls_kernels.h"
#include "posemls/base/errors.h"

namespace posemls {

namespace {

constexpr EnumName<TransformMode> kModeNames[] = {{TransformMode::Rigid, "rigid"},
                                                  {TransformMode::RigidFast, "rigid-fast"},
                                                  {TransformMode::Similarity, "similarity"},
                                                  {TransformMode::Affine, "affine"}};
constexpr EnumName<DistanceType> kDistanceNames[] = {{DistanceType::Euclidean, "euclidean"},
                                                     {DistanceType::Topological, "topological"}};

void copy3(const Eigen::Vector3f& v, float out[3]) { out[0] = v.x(), out[1] = v.y(), out[2] = v.z(); }

/// Deforms every vertex into `out`; returns the first vertex that came out non-finite, or n.
template <TransformMode Mode>
std::size_t deformBlocks(const std::vector<detail::HandleFrame>& frames, const std::vector<float>& rest, std::size_t n,
                         float* out, int threads) {
  using namespace kernels;
  const auto blocks = static_cast<std::ptrdiff_t>((n + kBlock - 1) / kBlock);
  const int handleCount = static_cast<int>(frames.size());
  const float* xs = rest.data();
  const float* ys = xs + n;
  const float* zs = ys + n;
  const bool reach = std::any_of(frames.begin(), frames.end(), [](const detail::HandleFrame& f) { return f.keeps != nullptr; });
  std::size_t firstBad = n;
#pragma omp parallel num_threads(threads) reduction(min : firstBad)
  {
    Block b;
#pragma omp for schedule(static)
    for (std::ptrdiff_t blockIndex = 0; blockIndex < blocks; ++blockIndex) {
      const std::size_t begin = std::size_t(blockIndex) * kBlock;
      const int count = static_cast<int>(std::min<std::size_t>(kBlock, n - begin));
      std::copy_n(xs + begin, count, b.x);
      std::copy_n(ys + begin, count, b.y);
      std::copy_n(zs + begin, count, b.z);
      if (count < kBlock) {  // the last block: the lane groups read whole registers
        std::fill(b.x + count, b.x + kBlock, 0.0f);
        std::fill(b.y + count, b.y + kBlock, 0.0f);
        std::fill(b.z + count, b.z + kBlock, 0.0f);
      }
      constexpr bool affine = Mode == TransformMode::Affine;
      constexpr bool similarity = Mode == TransformMode::Similarity || affine;
      constexpr bool covariance = Mode != TransformMode::RigidFast;
      if (reach) accumulate<affine, similarity, covariance, true>(b, frames.data(), handleCount, begin, count, n);
      else
        accumulate<affine, similarity, covariance, false>(b, frames.data(), handleCount, begin, count, n);
      if constexpr (Mode == TransformMode::RigidFast) {
        rotationVectorMean(b, frames.data(), handleCount, begin, count);
      } else {
        fitRotations<kBlock>(b.C, b.M, count);
        if constexpr (similarity) scaleRotations(b, count);
        if constexpr (affine) affineFits(b, count);
      }
      writePositions(b, out + 3 * begin, count);
      const int bad = firstNonFinite(out + 3 * begin, count);
      if (bad < count) firstBad = std::min(firstBad, begin + std::size_t(bad));
    }
  }
  return firstBad;
}

/// Throws for vertex `bad` < #V, the first that came out non-finite.
void reportNonFinite(std::size_t bad, const std::vector<Handle>& handles, const HandleWeights& weights, TransformMode mode) {
  // A rig or pose beyond what float arithmetic holds (sizes near 1e38, scales multiplying
  // to overflow) must fail here rather than be written or drawn as NaN.
  if (bad >= weights.vertexCount) return;
  std::size_t strongest = 0;
  for (std::size_t i = 1; i < handles.size(); ++i)
    if (weights.weightsOf(i)[bad] > weights.weightsOf(strongest)[bad]) strongest = i;
  throw SolveError("deform: vertex " + std::to_string(bad) + " came out non-finite (NaN, Inf or beyond 1e18) in mode " + modeName(mode) +
                   "; handle '" + handles[strongest].name +
                   "' weighs most there: check its position and radius, the pose's scales, and alpha");
}

void checkFrameOptions(const DeformOptions& options) {
  if (!std::isfinite(options.frameWeight) || options.frameWeight < 0.0f)
    throw SolveError("deformer: frame weight must be a finite number >= 0");
  if (options.threads < 0) throw SolveError("deformer: threads must be >= 0");
}

}  // namespace

DeformOptions deformOptionsWith(const DeformationDefaults& defaults) {
  DeformOptions o;
  o.weights.alpha = defaults.alpha;
  o.weights.distance = defaults.distance;
  o.weights.falloff = defaults.falloff;
  o.weights.band = defaults.band;
  o.frameWeight = defaults.frameWeight;
  o.weights.reach = defaults.reach;
  return o;
}

const char* modeName(TransformMode mode) { return enumName(kModeNames, mode); }

TransformMode modeFromName(const std::string& name) { return requireEnumName<SolveError>(kModeNames, name, "transform mode"); }

const char* distanceName(DistanceType distance) { return enumName(kDistanceNames, distance); }

DistanceType distanceFromName(const std::string& name) { return requireEnumName<SolveError>(kDistanceNames, name, "distance"); }

bool sameWeightOptions(const WeightOptions& a, const WeightOptions& b) {
  return a.alpha == b.alpha && a.distance == b.distance && a.falloff == b.falloff && a.band == b.band && a.reach == b.reach && a.cutoff == b.cutoff &&
         a.knnNeighbours == b.knnNeighbours;
}

Deformer::Deformer(const Mesh& rest, std::vector<Handle> handles, const DeformOptions& options, const ProgressCallback& progress)
    : handles_(std::move(handles)), options_(options) {
  if (handles_.size() > std::size_t(kMaxHandles))
    throw RigError("deformer: " + std::to_string(handles_.size()) + " handles, more than the limit of " +
                   std::to_string(kMaxHandles));
  for (std::size_t i = 0; i < handles_.size(); ++i)
    validateHandle(handles_[i], "deformer: handle " + std::to_string(i) + " '" + handles_[i].name + "'");
  checkFrameOptions(options);
  for (std::size_t v = 0; v < rest.positions.size(); ++v)
    if (!rest.positions[v].allFinite()) throw SolveError("deformer: vertex " + std::to_string(v) + " is not finite");
  weights_ = computeWeights(rest, handles_, options_.weights, progress);

  const std::size_t n = rest.positions.size();
  restSoA_.resize(3 * n);
  for (std::size_t v = 0; v < n; ++v)
    for (int a = 0; a < 3; ++a) restSoA_[a * n + v] = rest.positions[v][a];
  frame_.resize(handles_.size());
}

Deformer::Deformer(const Deformer& full, std::span<const std::uint32_t> subset)
    : handles_(full.handles_), options_(full.options_) {
  const std::size_t fullCount = full.vertexCount(), n = subset.size();
  for (std::size_t i = 0; i < n; ++i) {
    if (subset[i] >= fullCount) {
      throw SolveError("deformer: subset vertex " + std::to_string(subset[i]) + " of a mesh of " + std::to_string(fullCount));
    }
  }
  weights_.vertexCount = n;
  weights_.handleCount = full.weights_.handleCount;
  weights_.lambdaSlot = full.weights_.lambdaSlot;
  const auto gather = [&](const std::vector<float>& from, std::vector<float>& to) {
    const std::size_t rows = fullCount == 0 ? 0 : from.size() / fullCount;
    to.resize(rows * n);
    for (std::size_t r = 0; r < rows; ++r)
      for (std::size_t i = 0; i < n; ++i) to[r * n + i] = from[r * fullCount + subset[i]];
  };
  gather(full.weights_.weights, weights_.weights);
  gather(full.weights_.lambdas, weights_.lambdas);
  gather(full.weights_.keeps, weights_.keeps);
  gather(full.restSoA_, restSoA_);
  frame_.resize(handles_.size());
}

bool Deformer::weightsHoldFor(std::span<const Handle> handles, const DeformOptions& options) const {
  return sameWeightOptions(options.weights, options_.weights) && sameWeightInputs(handles, handles_);
}

void Deformer::setFrameOptions(const DeformOptions& options) {
  checkFrameOptions(options);
  options_.mode = options.mode;
  options_.frameWeight = options.frameWeight;
  options_.threads = options.threads;
}

std::size_t Deformer::stateBytes() const { return weights_.bytes() + restSoA_.size() * sizeof(float); }

void Deformer::deform(const std::vector<PosedHandle>& posed, std::span<Eigen::Vector3f> out) const {
  const std::size_t n = weights_.vertexCount;
  if (posed.size() != handles_.size())
    throw SolveError("deform: " + std::to_string(posed.size()) + " posed handles for a rig of " +
                     std::to_string(handles_.size()));
  if (out.size() != n)
    throw SolveError("deform: output has " + std::to_string(out.size()) + " positions, the mesh " + std::to_string(n));

  for (std::size_t i = 0; i < posed.size(); ++i) {
    const Handle& h = handles_[i];
    const PosedHandle& p = posed[i];
    detail::HandleFrame& f = frame_[i];
    f.weights = weights_.weightsOf(i);
    f.lambdas = weights_.lambdasOf(i);
    copy3(h.head, f.head);
    copy3(p.head, f.posedHead);
    copy3(f.lambdas ? Eigen::Vector3f(h.tail - h.head) : Eigen::Vector3f::Zero(), f.axis);
    copy3(f.lambdas ? Eigen::Vector3f(p.tail - p.head) : Eigen::Vector3f::Zero(), f.posedAxis);
    // The frame term of METHOD.md: a ring of points at radius l about e(v), moved by A.
    const float l2 = h.semiMajor() * h.semiMajor();
    f.frameScale = f.lambdas ? options_.frameWeight * l2 : 0.0f;
    for (int r = 0; r < 3; ++r)
      for (int c = 0; c < 3; ++c) f.frame[r * 3 + c] = f.frameScale * p.linear(r, c);
    f.keeps = weights_.keepsOf(i);
    for (int r = 0; r < 3; ++r)
      for (int c = 0; c < 3; ++c) f.linear[r * 3 + c] = p.linear(r, c);
    const Eigen::AngleAxisf log(p.rotation);
    copy3(log.axis() * log.angle(), f.logRotation);
    if (!std::isfinite(f.logRotation[0])) copy3(Eigen::Vector3f::Zero(), f.logRotation);
  }
  for (const auto& p : posed)
    if (!p.head.allFinite() || !p.tail.allFinite() || !p.linear.allFinite())
      throw SolveError("deform: a posed handle is not finite");

  const int threads = options_.threads > 0 ? options_.threads : omp_get_max_threads();
  float* target = out.data()->data();
  std::size_t bad = n;
  switch (options_.mode) {
    case TransformMode::Rigid: bad = deformBlocks<TransformMode::Rigid>(frame_, restSoA_, n, target, threads); break;
    case TransformMode::RigidFast: bad = deformBlocks<TransformMode::RigidFast>(frame_, restSoA_, n, target, threads); break;
    case TransformMode::Similarity: bad = deformBlocks<TransformMode::Similarity>(frame_, restSoA_, n, target, threads); break;
    case TransformMode::Affine: bad = deformBlocks<TransformMode::Affine>(frame_, restSoA_, n, target, threads); break;
  }
  reportNonFinite(bad, handles_, weights_, options_.mode);
}

}  // namespace posemls
