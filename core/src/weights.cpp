#include "posemls/weights.h"

#include <algorithm>
#include <atomic>
#include <cmath>
#include <limits>
#include <mutex>

#include "posemls/edge_graph.h"
#include "posemls/errors.h"

namespace posemls {

namespace {

// Keeps a vertex exactly on a point handle finite: its weight dominates by 1/eps^(2 alpha).
constexpr float kMinDistance = 1e-6f;
constexpr std::size_t kChunk = 1024;

float handleSize(const Handle& h) { return h.semiMajor() * h.influence; }

// d of every vertex to one handle, normalised by its size: 1 on the drawn surface.
void euclideanDistances(const Mesh& rest, const Handle& h, float* out) {
  const auto n = static_cast<std::ptrdiff_t>(rest.positions.size());
  const Eigen::Vector3f a = h.head, b = h.tail;
  const float scale = 1.0f / (2.0f * handleSize(h));
#pragma omp parallel for schedule(static)
  for (std::ptrdiff_t v = 0; v < n; ++v) {
    const Eigen::Vector3f& x = rest.positions[v];
    out[v] = ((x - a).norm() + (x - b).norm()) * scale;  // a point: 2|x - p| / (2 r)
  }
}

void ellipsoidLambdas(const Mesh& rest, const Handle& h, float* out) {
  const auto n = static_cast<std::ptrdiff_t>(rest.positions.size());
  const float c = h.halfLength();
  const float scale = 1.0f / (4.0f * c);
#pragma omp parallel for schedule(static)
  for (std::ptrdiff_t v = 0; v < n; ++v) {
    const Eigen::Vector3f& x = rest.positions[v];
    // lambda = |e(v) - a| / 2c with |e - a| = c + (|x - a| - |x - b|) / 2 (METHOD.md Eq. 10-11).
    out[v] = std::clamp(0.5f + ((x - h.head).norm() - (x - h.tail).norm()) * scale, 0.0f, 1.0f);
  }
}

// Shortest-path seeds: an ellipsoid starts from the vertices inside it (at their elliptic
// distance, in length units), a point from its nearest vertex; either from the nearest
// vertex when nothing is inside.
std::vector<Seed> topologicalSeeds(const Mesh& rest, const Handle& h, const float* elliptic) {
  std::vector<Seed> seeds;
  const float size = handleSize(h);
  std::uint32_t nearest = 0;
  for (std::uint32_t v = 0; v < rest.positions.size(); ++v) {
    if (elliptic[v] < elliptic[nearest]) nearest = v;
    if (h.type == HandleType::Ellipsoid && elliptic[v] <= 1.0f) seeds.push_back({v, elliptic[v] * size});
  }
  if (seeds.empty()) seeds.push_back({nearest, elliptic[nearest] * size});
  return seeds;
}

void topologicalDistances(const Mesh& rest, const Rig& rig, const WeightOptions& options,
                          std::vector<float>& distances, const ProgressCallback& progress) {
  const std::size_t n = rest.positions.size();
  const EdgeGraph graph = buildEdgeGraph(rest, options.knnNeighbours);
  const auto handleCount = static_cast<std::ptrdiff_t>(rig.handles.size());
  std::atomic<int> done{0};
  std::atomic<bool> cancelled{false};
  std::mutex progressMutex;
#pragma omp parallel
  {
    std::vector<float> path;
#pragma omp for schedule(dynamic, 1)
    for (std::ptrdiff_t i = 0; i < handleCount; ++i) {
      if (cancelled) continue;
      const Handle& h = rig.handles[i];
      float* d = distances.data() + std::size_t(i) * n;  // holds the Euclidean distance on entry
      shortestPaths(graph, topologicalSeeds(rest, h, d), path);
      const float inverseSize = 1.0f / handleSize(h);
      // Components the handle does not reach keep the Euclidean distance (METHOD.md's fallback).
      for (std::size_t v = 0; v < n; ++v)
        if (std::isfinite(path[v])) d[v] = path[v] * inverseSize;
      const int finished = ++done;
      if (progress) {
        std::lock_guard lock(progressMutex);
        if (!progress(0.1 + 0.8 * finished / double(handleCount))) cancelled = true;
      }
    }
  }
  if (cancelled) throw Cancelled();
}

// w_h = (d_min / d_h)^(2 alpha) then normalised: the same ratios as 1/d^(2 alpha) without
// overflow for a vertex on a handle or a large alpha.
void distancesToWeights(const Rig& rig, float alpha, std::vector<float>& values, std::size_t n) {
  const std::size_t h = rig.handles.size();
  bool uniformAlpha = true;
  std::vector<float> exponent(h);
  for (std::size_t i = 0; i < h; ++i) {
    exponent[i] = 2.0f * rig.handles[i].alpha.value_or(alpha);
    uniformAlpha = uniformAlpha && exponent[i] == exponent[0];
  }
  const auto chunks = static_cast<std::ptrdiff_t>((n + kChunk - 1) / kChunk);
#pragma omp parallel
  {
    std::vector<float> reference(kChunk), sum(kChunk);
#pragma omp for schedule(static)
    for (std::ptrdiff_t c = 0; c < chunks; ++c) {
      const std::size_t begin = std::size_t(c) * kChunk, count = std::min(kChunk, n - begin);
      std::fill_n(sum.data(), count, 0.0f);
      if (uniformAlpha) {
        std::fill_n(reference.data(), count, std::numeric_limits<float>::max());
        for (std::size_t i = 0; i < h; ++i) {
          float* d = values.data() + i * n + begin;
          for (std::size_t k = 0; k < count; ++k) {
            d[k] = std::max(d[k], kMinDistance);
            reference[k] = std::min(reference[k], d[k]);
          }
        }
        const float e = exponent[0];
        for (std::size_t i = 0; i < h; ++i) {
          float* d = values.data() + i * n + begin;
          for (std::size_t k = 0; k < count; ++k) {
            const float ratio = reference[k] / d[k];
            const float w = e == 2.0f ? ratio * ratio : e == 0.0f ? 1.0f : e == 4.0f ? (ratio * ratio) * (ratio * ratio) : std::pow(ratio, e);
            d[k] = w;
            sum[k] += w;
          }
        }
      } else {  // per-handle alphas: log domain, shifted by the largest log weight
        std::fill_n(reference.data(), count, std::numeric_limits<float>::lowest());
        for (std::size_t i = 0; i < h; ++i) {
          float* d = values.data() + i * n + begin;
          for (std::size_t k = 0; k < count; ++k) {
            d[k] = -exponent[i] * std::log(std::max(d[k], kMinDistance));
            reference[k] = std::max(reference[k], d[k]);
          }
        }
        for (std::size_t i = 0; i < h; ++i) {
          float* d = values.data() + i * n + begin;
          for (std::size_t k = 0; k < count; ++k) {
            d[k] = std::exp(d[k] - reference[k]);
            sum[k] += d[k];
          }
        }
      }
      for (std::size_t k = 0; k < count; ++k) sum[k] = 1.0f / sum[k];
      for (std::size_t i = 0; i < h; ++i) {
        float* w = values.data() + i * n + begin;
        for (std::size_t k = 0; k < count; ++k) w[k] *= sum[k];
      }
    }
  }
}

void checkInputs(const Mesh& rest, const Rig& rig, const WeightOptions& options) {
  if (rig.handles.empty()) throw RigError("weights: the rig has no handles");
  if (rest.positions.empty()) throw SolveError("weights: the mesh has no vertices");
  if (!std::isfinite(options.alpha) || options.alpha < 0.0f)
    throw SolveError("weights: alpha must be a finite number >= 0, got " + std::to_string(options.alpha));
}

}  // namespace

std::vector<float> handleDistances(const Mesh& rest, const Rig& rig, const WeightOptions& options,
                                   const ProgressCallback& progress) {
  checkInputs(rest, rig, options);
  const std::size_t n = rest.positions.size();
  std::vector<float> distances(n * rig.handles.size());
  for (std::size_t i = 0; i < rig.handles.size(); ++i)
    euclideanDistances(rest, rig.handles[i], distances.data() + i * n);
  if (progress && !progress(0.1)) throw Cancelled();
  if (options.distance == DistanceType::Topological) topologicalDistances(rest, rig, options, distances, progress);
  return distances;
}

HandleWeights computeWeights(const Mesh& rest, const Rig& rig, const WeightOptions& options,
                             const ProgressCallback& progress) {
  HandleWeights result;
  result.vertexCount = rest.positions.size();
  result.handleCount = rig.handles.size();
  result.weights = handleDistances(rest, rig, options, progress);
  distancesToWeights(rig, options.alpha, result.weights, result.vertexCount);

  result.lambdaSlot.assign(rig.handles.size(), -1);
  int slots = 0;
  for (std::size_t i = 0; i < rig.handles.size(); ++i)
    if (rig.handles[i].type == HandleType::Ellipsoid && rig.handles[i].halfLength() > 0.0f) result.lambdaSlot[i] = slots++;
  result.lambdas.resize(std::size_t(slots) * result.vertexCount);
  for (std::size_t i = 0; i < rig.handles.size(); ++i)
    if (result.lambdaSlot[i] >= 0)
      ellipsoidLambdas(rest, rig.handles[i], result.lambdas.data() + std::size_t(result.lambdaSlot[i]) * result.vertexCount);
  if (progress && !progress(1.0)) throw Cancelled();
  return result;
}

}  // namespace posemls
