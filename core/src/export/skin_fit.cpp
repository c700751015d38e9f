#include "posemls/export/skin_fit.h"

#include <Eigen/Cholesky>
#include <Eigen/SVD>
#include <algorithm>
#include <array>
#include <atomic>
#include <cmath>
#include <numeric>

#include "export/skin_encoding.h"
#include "export/skin_terms.h"
#include "posemls/animation/animation.h"
#include "posemls/animation/pose_evaluation.h"
#include "posemls/base/errors.h"
#include "posemls/mls/edge_graph.h"
#include "posemls/rig/pose.h"
#include "posemls/rig/rig.h"

namespace posemls {

namespace {

/// Vertices per block between progress reports (and cancellation checks).
constexpr std::size_t kBlock = 2048;

/// min 1/2 w^T H w - g^T w subject to w >= 0, sum w = 1 (H positive definite), by a
/// primal active-set method. Starts from `start` when it is a feasible point (the weights
/// of a fit before, whose support is usually already the answer's: one solve and the
/// optimality check), else from the best single corner. Nothing on the heap.
detail::CandidateVector solveSimplexQp(const detail::CandidateMatrix& h, const detail::CandidateVector& g,
                                       const detail::CandidateVector& start) {
  using detail::CandidateMatrix;
  using detail::CandidateVector;
  const Eigen::Index n = g.size();
  CandidateVector w = CandidateVector::Zero(n);
  std::array<Eigen::Index, detail::kMaxCandidates> active{};  // the free (positive) weights
  Eigen::Index m = 0;
  if (start.size() == n && start.minCoeff() >= 0.0 && std::abs(start.sum() - 1.0) < 1e-9) {
    for (Eigen::Index i = 0; i < n; ++i)
      if (start[i] > 0.0) w[i] = start[i], active[std::size_t(m++)] = i;
  } else {
    Eigen::Index best = 0;
    for (Eigen::Index i = 1; i < n; ++i)
      if (0.5 * h(i, i) - g[i] < 0.5 * h(best, best) - g[best]) best = i;
    w[best] = 1.0;
    active[0] = best;
    m = 1;
  }
  const auto isActive = [&](Eigen::Index j) { return std::find(active.begin(), active.begin() + m, j) != active.begin() + m; };
  const double tolerance = 1e-12 * (h.diagonal().cwiseAbs().maxCoeff() + g.cwiseAbs().maxCoeff() + 1e-300);
  for (int iteration = 0; iteration < 4 * int(n) + 8; ++iteration) {
    // The equality-constrained optimum on the active set: x = H^-1 (g - nu 1), 1^T x = 1.
    CandidateMatrix hp(m, m);
    CandidateVector gp(m);
    for (Eigen::Index a = 0; a < m; ++a) {
      gp[a] = g[active[std::size_t(a)]];
      for (Eigen::Index b = 0; b < m; ++b) hp(a, b) = h(active[std::size_t(a)], active[std::size_t(b)]);
    }
    const Eigen::LDLT<CandidateMatrix> ldlt(hp);
    const CandidateVector hg = ldlt.solve(gp), h1 = ldlt.solve(CandidateVector::Ones(m));
    const double nu = (hg.sum() - 1.0) / h1.sum();
    const CandidateVector x = hg - nu * h1;
    if (x.minCoeff() > 0.0) {
      for (Eigen::Index a = 0; a < m; ++a) w[active[std::size_t(a)]] = x[a];
      // KKT: the multiplier of w_j >= 0 is (H w - g)_j + nu; a negative one joins the set.
      const CandidateVector gradient = h * w - g;
      Eigen::Index entering = -1;
      double most = -tolerance;
      for (Eigen::Index j = 0; j < n; ++j) {
        if (isActive(j)) continue;
        if (gradient[j] + nu < most) most = gradient[j] + nu, entering = j;
      }
      if (entering < 0) break;
      active[std::size_t(m++)] = entering;
      continue;
    }
    // Step from w towards x until the first weight reaches zero; it leaves the set.
    double step = 1.0;
    Eigen::Index leaving = 0;
    for (Eigen::Index a = 0; a < m; ++a) {
      const double wa = w[active[std::size_t(a)]], xa = x[a];
      if (xa <= 0.0 && wa - xa > 0.0 && wa / (wa - xa) < step) step = wa / (wa - xa), leaving = a;
    }
    for (Eigen::Index a = 0; a < m; ++a) w[active[std::size_t(a)]] += step * (x[a] - w[active[std::size_t(a)]]);
    w[active[std::size_t(leaving)]] = 0.0;
    std::copy(active.begin() + leaving + 1, active.begin() + m, active.begin() + leaving);
    --m;
    for (Eigen::Index a = 0; a < m; ++a) w[active[std::size_t(a)]] = std::max(w[active[std::size_t(a)]], 0.0);
  }
  return w / w.sum();
}

/// Vertex v's weights in `previous` over `candidates`, renormalised: where the QP starts
/// (empty when they share no joint, or there is no fit before).
detail::CandidateVector previousWeights(const SkinWeights* previous, std::size_t v, const std::vector<std::uint16_t>& candidates) {
  detail::CandidateVector start;
  if (!previous) return start;
  start = detail::CandidateVector::Zero(Eigen::Index(candidates.size()));
  const auto k = std::size_t(previous->influences);
  for (std::size_t s = 0; s < k; ++s) {
    const float w = previous->weights[v * k + s];
    if (w <= 0.0f) continue;
    const auto at = std::find(candidates.begin(), candidates.end(), previous->joints[v * k + s]);
    if (at != candidates.end()) start[at - candidates.begin()] += double(w);
  }
  if (!(start.sum() > 0.0)) return {};
  return start / start.sum();
}

/// The weights of one vertex: the QP over `candidates`, then again over its `influences`
/// largest weights; written into the vertex's slots, largest first, summing to 1 in float.
/// The QP's system is H + beta I and g + beta prior (skin_terms.h: H, g); it starts from
/// the vertex's weights in `previous` when given (the same optimum, fewer steps).
void fitVertex(const detail::SkinTerms& terms, std::size_t v, const Eigen::Vector3f& p, std::vector<std::uint16_t> candidates,
               const detail::CandidateVector& prior, double beta, const SkinWeights* previous, SkinWeights& skin) {
  struct {
    detail::CandidateMatrix h;
    detail::CandidateVector g;
  } system;
  terms.system(v, p, candidates, system.h, system.g);
  system.h.diagonal().array() += beta;
  system.g += beta * prior;
  detail::CandidateVector w = solveSimplexQp(system.h, system.g, previousWeights(previous, v, candidates));
  const auto k = std::size_t(skin.influences);
  if (candidates.size() > k) {
    std::vector<Eigen::Index> order(candidates.size());
    std::iota(order.begin(), order.end(), Eigen::Index(0));
    std::partial_sort(order.begin(), order.begin() + std::ptrdiff_t(k), order.end(),
                      [&](Eigen::Index x, Eigen::Index y) { return w[x] > w[y]; });
    order.resize(k);
    const auto kk = Eigen::Index(k);
    detail::CandidateMatrix h(kk, kk);
    detail::CandidateVector g(kk);
    detail::CandidateVector top(kk);  // the first solution's k largest: a feasible start once renormalised
    std::vector<std::uint16_t> kept(k);
    for (std::size_t a = 0; a < k; ++a) {
      kept[a] = candidates[std::size_t(order[a])];
      g[Eigen::Index(a)] = system.g[order[a]];
      top[Eigen::Index(a)] = w[order[a]];
      for (std::size_t b = 0; b < k; ++b) h(Eigen::Index(a), Eigen::Index(b)) = system.h(order[a], order[b]);
    }
    w = solveSimplexQp(h, g, top / top.sum());
    candidates = std::move(kept);
  }
  // In steps of 1/kSkinWeightSteps (what an UNSIGNED_SHORT normalized WEIGHTS_n holds),
  // the largest taking up the rounding so that the steps sum to exactly kSkinWeightSteps.
  std::vector<std::pair<long, std::uint16_t>> slots;
  for (std::size_t c = 0; c < candidates.size(); ++c)
    if (w[Eigen::Index(c)] > 0.0) slots.emplace_back(std::lround(w[Eigen::Index(c)] * kSkinWeightSteps), candidates[c]);
  std::sort(slots.begin(), slots.end(), [](const auto& x, const auto& y) { return x.first > y.first; });
  long others = 0;
  for (std::size_t s = 1; s < slots.size(); ++s) others += slots[s].first;
  slots[0].first = long(kSkinWeightSteps) - others;
  std::sort(slots.begin(), slots.end(), [](const auto& x, const auto& y) { return x.first > y.first; });
  while (!slots.empty() && slots.back().first == 0) slots.pop_back();  // an unused slot is joint 0, weight 0
  for (std::size_t s = 0; s < k; ++s) {
    skin.joints[v * k + s] = s < slots.size() ? slots[s].second : 0;
    skin.weights[v * k + s] = s < slots.size() ? float(slots[s].first) / kSkinWeightSteps : 0.0f;
  }
}

/// Indices of the `count` largest of `values` (or all of them), largest first.
std::vector<std::uint16_t> largest(const Eigen::VectorXd& values, std::size_t count) {
  std::vector<std::uint16_t> order(std::size_t(values.size()));
  std::iota(order.begin(), order.end(), std::uint16_t(0));
  count = std::min(count, order.size());
  std::partial_sort(order.begin(), order.begin() + std::ptrdiff_t(count), order.end(),
                    [&](std::uint16_t a, std::uint16_t b) { return values[a] > values[b]; });
  order.resize(count);
  return order;
}

/// Runs work(v) for every vertex on all cores, block by block (`terms` prepared for each),
/// reporting progress in [from, to] per block.
template <class Work>
void forEachVertex(std::size_t vertexCount, detail::SkinTerms& terms, const ProgressCallback& progress, double from, double to,
                   Work&& work) {
  for (std::size_t start = 0; start < vertexCount; start += kBlock) {
    const auto end = std::int64_t(std::min(vertexCount, start + kBlock));
    terms.prepare(start, std::size_t(end));
#pragma omp parallel for schedule(dynamic, 32)
    for (std::int64_t v = std::int64_t(start); v < end; ++v) work(std::size_t(v));
    if (progress && !progress(from + (to - from) * double(end) / double(vertexCount))) throw Cancelled();
  }
}

/// The rigid transform M minimising sum_i a_i |M p_i - t_i|^2 (Kabsch), given the
/// weighted sums of the points, targets and their products.
Eigen::Affine3f procrustes(double weight, const Eigen::Vector3d& sumP, const Eigen::Vector3d& sumT,
                           const Eigen::Matrix3d& sumPT) {
  const Eigen::Vector3d p = sumP / weight, t = sumT / weight;
  const Eigen::Matrix3d covariance = sumPT - weight * p * t.transpose();  // sum a (p - p̄)(t - t̄)^T
  const Eigen::JacobiSVD<Eigen::Matrix3d> svd(covariance, Eigen::ComputeFullU | Eigen::ComputeFullV);
  Eigen::Matrix3d d = Eigen::Matrix3d::Identity();
  d(2, 2) = (svd.matrixV() * svd.matrixU().transpose()).determinant() < 0.0 ? -1.0 : 1.0;
  const Eigen::Matrix3d r = svd.matrixV() * d * svd.matrixU().transpose();
  Eigen::Affine3f m = Eigen::Affine3f::Identity();
  m.linear() = r.cast<float>();
  m.translation() = (t - r * p).cast<float>();
  return m;
}

/// The nearest rigid transform, keeping where `m` takes `anchor`.
Eigen::Affine3f nearestRigid(const Eigen::Affine3f& m, const Eigen::Vector3f& anchor) {
  Eigen::Affine3f r = Eigen::Affine3f::Identity();
  r.linear() = nearestRotation(m.linear());
  r.translation() = m * anchor - r.linear() * anchor;
  return r;
}

/// The most vertices the joint transforms are fitted to: a few dozen rigid transforms per
/// frame are fixed long before that, and beyond it the sweep would cost as much as the
/// weights (a 692k-vertex mesh samples every 7th vertex).
constexpr std::size_t kRefinementSamples = 100000;

/// One Gauss-Seidel sweep over the joints of every frame: each joint's transform the
/// rigid one that best fits the baked positions given the weights and the other joints.
void refineTransforms(const BakedAnimation& baked, const Mesh& rest, const SkinWeights& skin,
                      std::vector<Eigen::Affine3f>& transforms) {
  const std::size_t vertexCount = rest.vertexCount(), jointCount = skin.jointCount;
  const auto k = std::size_t(skin.influences);
  const std::size_t stride = (vertexCount + kRefinementSamples - 1) / kRefinementSamples;
  std::vector<std::uint32_t> samples;  // every stride-th vertex
  for (std::size_t v = 0; v < vertexCount; v += stride) samples.push_back(std::uint32_t(v));
  // The samples (by their index in `samples`) and slots each joint influences noticeably.
  std::vector<std::vector<std::pair<std::uint32_t, float>>> influenced(jointCount);
  for (std::size_t i = 0; i < samples.size(); ++i)
    for (std::size_t s = 0; s < k; ++s)
      if (skin.weights[samples[i] * k + s] > 1e-3f)
        influenced[skin.joints[samples[i] * k + s]].emplace_back(std::uint32_t(i), skin.weights[samples[i] * k + s]);
  const auto frames = std::int64_t(baked.frameCount());
#pragma omp parallel for schedule(dynamic, 1)
  for (std::int64_t f = 0; f < frames; ++f) {
    Eigen::Affine3f* frame = transforms.data() + std::size_t(f) * jointCount;
    const auto positions = baked.positionsAt(std::size_t(f));
    std::vector<Eigen::Vector3f> predicted(samples.size());
    for (std::size_t i = 0; i < samples.size(); ++i)
      predicted[i] = skinPoint(skin, transforms, std::size_t(f), samples[i], rest.positions[samples[i]]);
    for (std::size_t j = 0; j < jointCount; ++j) {
      if (influenced[j].size() < 4) continue;  // too few vertices to fix a rotation: the handle's stays
      // Target of joint j at v: what the others leave, divided by w (weight w^2).
      double weight = 0.0;
      Eigen::Vector3d sumP = Eigen::Vector3d::Zero(), sumT = Eigen::Vector3d::Zero();
      Eigen::Matrix3d sumPT = Eigen::Matrix3d::Zero();
      for (const auto& [i, w] : influenced[j]) {
        const std::uint32_t v = samples[i];
        const Eigen::Vector3d p = rest.positions[v].cast<double>();
        const Eigen::Vector3d r = (positions[v] - predicted[i] + w * (frame[j] * rest.positions[v])).cast<double>();
        const double a = double(w) * double(w);
        const Eigen::Vector3d t = r / double(w);
        weight += a;
        sumP += a * p;
        sumT += a * t;
        sumPT += a * p * t.transpose();
      }
      const Eigen::Affine3f updated = procrustes(weight, sumP, sumT, sumPT);
      for (const auto& [i, w] : influenced[j])
        predicted[i] += w * (updated * rest.positions[samples[i]] - frame[j] * rest.positions[samples[i]]);
      frame[j] = updated;
    }
  }
}

}  // namespace

namespace {

/// What every weight fit needs: the candidates per vertex, the prior's scale.
struct FitSetup {
  std::size_t vertexCount = 0, jointCount = 0, k = 0;
  std::size_t candidateCount = 0;  ///< joints tried per vertex
  double unit = 0.0;               ///< frames x the diagonal squared: the betas' unit
};

FitSetup checkedSetup(const BakedAnimation& baked, const Mesh& rest, const std::vector<Eigen::Affine3f>& transforms,
                      const HandleWeights& prior, const SkinFitOptions& options) {
  FitSetup setup;
  setup.vertexCount = rest.vertexCount();
  setup.jointCount = prior.handleCount;
  if (options.influences < 1 || options.influences > 8)
    throw ExportError("skin: influences must be 1 to 8, got " + std::to_string(options.influences));
  if (setup.jointCount == 0 || setup.jointCount > 65536)
    throw ExportError("skin: " + std::to_string(setup.jointCount) + " joints (1 to 65536)");
  if (baked.vertexCount != setup.vertexCount || prior.vertexCount != setup.vertexCount || baked.frameCount() == 0 ||
      transforms.size() != baked.frameCount() * setup.jointCount)
    throw ExportError("skin: the bake, the weights and the transforms do not match the mesh");
  if (!(options.priorWeight > 0.0) || !(options.smoothing >= 0.0) || options.smoothingPasses < 0)
    throw ExportError("skin: the prior weight must be positive, the smoothing and its passes not negative");
  setup.k = std::size_t(options.influences);
  const BoundingBox box = boundingBox(rest.positions);
  setup.unit = double(baked.frameCount()) * std::max(double((box.max - box.min).squaredNorm()), 1e-30);
  // Candidates per vertex: the joints the MLS weights favour, and those that alone follow it best.
  setup.candidateCount = std::min(setup.jointCount, std::max<std::size_t>(2 * setup.k, 10));
  return setup;
}

/// The first pass: each vertex's weights pulled (weakly) towards the MLS weights.
SkinWeights firstPass(const BakedAnimation& baked, const Mesh& rest, const std::vector<Eigen::Affine3f>& transforms,
                      const HandleWeights& prior, const SkinFitOptions& options, const FitSetup& setup,
                      const ProgressCallback& progress, const SkinWeights* previous = nullptr) {
  const std::size_t vertexCount = setup.vertexCount, jointCount = setup.jointCount, k = setup.k;
  const std::size_t candidateCount = setup.candidateCount;
  const double unit = setup.unit;
  SkinWeights skin;
  skin.vertexCount = vertexCount;
  skin.jointCount = jointCount;
  skin.influences = options.influences;
  skin.joints.assign(vertexCount * k, 0);
  skin.weights.assign(vertexCount * k, 0.0f);
  detail::SkinTerms terms(baked, transforms, jointCount);
  forEachVertex(vertexCount, terms, progress, 0.0, 1.0, [&](std::size_t v) {
    const Eigen::Vector3f& p = rest.positions[v];
    const auto joints = Eigen::Index(jointCount);
    Eigen::VectorXd mls(joints), fit(joints);
    for (std::size_t j = 0; j < jointCount; ++j) {
      mls[Eigen::Index(j)] = prior.weightsOf(j)[v];
      fit[Eigen::Index(j)] = -terms.residual(v, p, j);
    }
    std::vector<std::uint16_t> candidates = largest(mls, candidateCount);
    for (std::uint16_t j : largest(fit, k))
      if (std::find(candidates.begin(), candidates.end(), j) == candidates.end()) candidates.push_back(j);
    detail::CandidateVector target(Eigen::Index(candidates.size()));
    for (std::size_t c = 0; c < candidates.size(); ++c) target[Eigen::Index(c)] = mls[candidates[c]];
    fitVertex(terms, v, p, std::move(candidates), target, options.priorWeight * unit, previous, skin);
  });
  return skin;
}

/// options.smoothingPasses passes, each vertex pulled towards its neighbours' mean of the
/// pass before, so that neighbouring vertices do not jump.
void smoothWeights(SkinWeights& skin, const BakedAnimation& baked, const Mesh& rest,
                   const std::vector<Eigen::Affine3f>& transforms, const SkinFitOptions& options, const FitSetup& setup,
                   const ProgressCallback& progress) {
  const std::size_t vertexCount = setup.vertexCount, jointCount = setup.jointCount, k = setup.k;
  const std::size_t candidateCount = setup.candidateCount;
  const double unit = setup.unit;
  if (!(options.smoothing > 0.0) || options.smoothingPasses == 0) return;
  const EdgeGraph graph = buildEdgeGraph(rest);
  detail::SkinTerms terms(baked, transforms, jointCount);
  const int passes = options.smoothingPasses;
  for (int pass = 0; pass < passes; ++pass) {
    const SkinWeights first = skin;
    const double from = double(pass) / passes, to = double(pass + 1) / passes;
    forEachVertex(vertexCount, terms, progress, from, to, [&](std::size_t v) {
      std::vector<std::pair<std::uint16_t, double>> mean;  // joint, summed weight
      const auto add = [&](std::size_t u, double scale) {
        for (std::size_t s = 0; s < k; ++s) {
          const float w = first.weights[u * k + s];
          if (w <= 0.0f) continue;
          const std::uint16_t j = first.joints[u * k + s];
          auto it = std::find_if(mean.begin(), mean.end(), [&](const auto& e) { return e.first == j; });
          if (it == mean.end()) mean.emplace_back(j, scale * w);
          else
            it->second += scale * w;
        }
      };
      const std::uint32_t begin = graph.offsets[v], end = graph.offsets[v + 1];
      if (begin == end) return;  // isolated: keeps the first pass
      for (std::uint32_t e = begin; e < end; ++e) add(graph.neighbours[e], 1.0 / double(end - begin));
      std::sort(mean.begin(), mean.end(), [](const auto& a, const auto& b) { return a.second > b.second; });
      if (mean.size() > candidateCount) mean.resize(candidateCount);
      std::vector<std::uint16_t> candidates;
      for (const auto& [j, w] : mean) candidates.push_back(j);
      for (std::size_t s = 0; s < k; ++s)  // its own joints stay candidates
        if (first.weights[v * k + s] > 0.0f &&
            std::find(candidates.begin(), candidates.end(), first.joints[v * k + s]) == candidates.end())
          candidates.push_back(first.joints[v * k + s]);
      detail::CandidateVector target = detail::CandidateVector::Zero(Eigen::Index(candidates.size()));
      for (std::size_t c = 0; c < mean.size(); ++c) target[Eigen::Index(c)] = mean[c].second;
      fitVertex(terms, v, rest.positions[v], std::move(candidates), target, options.smoothing * unit, &first, skin);
    });
  }
}

}  // namespace

SkinWeights fitSkinWeights(const BakedAnimation& baked, const Mesh& rest, const std::vector<Eigen::Affine3f>& transforms,
                           const HandleWeights& prior, const SkinFitOptions& options, const ProgressCallback& progress) {
  const FitSetup setup = checkedSetup(baked, rest, transforms, prior, options);
  const bool smooth = options.smoothing > 0.0 && options.smoothingPasses > 0;
  SkinWeights skin = firstPass(baked, rest, transforms, prior, options, setup, progressStage(progress, 0.0, smooth ? 0.5 : 1.0));
  smoothWeights(skin, baked, rest, transforms, options, setup, progressStage(progress, 0.5, 1.0));
  return skin;
}

SkinFit fitSkin(const BakedAnimation& baked, const Mesh& rest, const std::vector<Eigen::Affine3f>& transforms,
                const HandleWeights& prior, const SkinFitOptions& options, const ProgressCallback& progress) {
  const FitSetup setup = checkedSetup(baked, rest, transforms, prior, options);
  const int rounds = std::max(0, options.refinements);
  // Steps: the first pass, one per round, and the smoothing passes of the weights kept.
  const double step = 1.0 / double(rounds + 1 + std::max(1, options.smoothingPasses));
  SkinFit posed;
  posed.transforms = transforms;
  posed.weights = firstPass(baked, rest, transforms, prior, options, setup, progressStage(progress, 0.0, step));
  SkinFit best = posed;
  if (rounds > 0) {
    SkinFit refined;
    refined.refined = true;
    refined.weights = posed.weights;
    refined.transforms = transforms;
    // Rigid throughout, so that every joint's local transform in the hierarchy stays TRS.
    const BoundingBox box = boundingBox(rest.positions);
    for (auto& t : refined.transforms)
      if (!t.linear().isApprox(nearestRotation(t.linear()), 1e-5f)) t = nearestRigid(t, 0.5f * (box.min + box.max));
    for (int round = 0; round < rounds; ++round) {
      refineTransforms(baked, rest, refined.weights, refined.transforms);
      refined.weights = firstPass(baked, rest, refined.transforms, prior, options, setup,
                                  progressStage(progress, step * (round + 1), step * (round + 2)), &refined.weights);
    }
    const double before = skinError(baked, rest.positions, posed.weights, posed.transforms).rms;
    const double after = skinError(baked, rest.positions, refined.weights, refined.transforms).rms;
    if (after < before) best = std::move(refined);
  }
  // Smoothed once, at the end: the rounds' weights only steer the transforms.
  smoothWeights(best.weights, baked, rest, best.transforms, options, setup, progressStage(progress, step * (rounds + 1), 1.0));
  return best;
}

std::vector<Eigen::Affine3f> skinningTransforms(const Rig& rig, const std::vector<const Clip*>& clips,
                                                const BakedAnimation& baked) {
  std::vector<Eigen::Affine3f> transforms;
  transforms.reserve(baked.frameCount() * rig.handles.size());
  for (std::size_t c = 0; c < clips.size() && c + 1 < baked.clipStarts.size(); ++c)
    for (std::size_t f = baked.clipStarts[c]; f < baked.clipStarts[c + 1]; ++f)
      for (const auto& global : globalTransforms(rig, evaluatePose(*clips[c], rig, baked.frames[f])))
        transforms.push_back(global);
  return transforms;
}

Eigen::Affine3f blendedTransform(const SkinWeights& skin, const std::vector<Eigen::Affine3f>& transforms, std::size_t frame,
                                 std::size_t v) {
  const auto k = std::size_t(skin.influences);
  Eigen::Affine3f blended;
  blended.matrix().setZero();
  for (std::size_t s = 0; s < k; ++s) {
    const float w = skin.weights[v * k + s];
    if (w != 0.0f) blended.matrix() += w * transforms[frame * skin.jointCount + skin.joints[v * k + s]].matrix();
  }
  blended.matrix().row(3) << 0.0f, 0.0f, 0.0f, 1.0f;
  return blended;
}

Eigen::Vector3f skinPoint(const SkinWeights& skin, const std::vector<Eigen::Affine3f>& transforms, std::size_t frame,
                          std::size_t v, const Eigen::Vector3f& point) {
  return blendedTransform(skin, transforms, frame, v) * point;
}

SkinError skinError(const BakedAnimation& baked, const std::vector<Eigen::Vector3f>& rest, const SkinWeights& skin,
                    const std::vector<Eigen::Affine3f>& transforms, const std::vector<Eigen::Vector3f>& restOffsets) {
  double squares = 0.0, largestSquare = 0.0;
  const auto frames = std::int64_t(baked.frameCount());
#pragma omp parallel for reduction(+ : squares) reduction(max : largestSquare) schedule(dynamic, 1)
  for (std::int64_t f = 0; f < frames; ++f) {
    const auto frame = std::size_t(f);
    for (std::size_t v = 0; v < rest.size(); ++v) {
      Eigen::Vector3f p = rest[v];
      if (!restOffsets.empty()) p += restOffsets[frame * rest.size() + v];
      const double e = double((skinPoint(skin, transforms, frame, v, p) - baked.positionsAt(frame)[v]).squaredNorm());
      squares += e;
      largestSquare = std::max(largestSquare, e);
    }
  }
  const double count = double(baked.frameCount() * rest.size());
  return {count > 0.0 ? std::sqrt(squares / count) : 0.0, std::sqrt(largestSquare)};
}

}  // namespace posemls
