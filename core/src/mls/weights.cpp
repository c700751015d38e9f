#include "posemls/mls/weights.h"
#include "posemls/base/enum_names.h"

#include <algorithm>
#include <atomic>
#include <cmath>
#include <limits>
#include <mutex>

#include "base/huge_pages.h"
#include "heat_weights.h"
#include "mesh/spatial_order.h"
#include "posemls/base/errors.h"
#include "posemls/mls/edge_graph.h"

namespace posemls {

// The surface falloff since issue 16 (docs/DEFORMATION.md "What was chosen": of the
// settings posemls_bench_quality measured, the one that follows the bones best without
// folding the joints more than the paper's alpha 1). Projects saved before it keep theirs.
const DeformationDefaults kDeformationDefaults{4.0f, DistanceType::Euclidean, Falloff::Surface, 1.0f, 4.0f, 0.0f};
const DeformationDefaults kDeformationDefaultsBeforeSurface{2.0f, DistanceType::Euclidean, Falloff::Focal, 1.0f, 1.0f, 0.0f};

namespace {
constexpr EnumName<Falloff> kFalloffNames[] = {{Falloff::Focal, "focal"}, {Falloff::Surface, "surface"}, {Falloff::Heat, "heat"}};
}  // namespace

const char* falloffName(Falloff falloff) { return enumName(kFalloffNames, falloff); }

Falloff falloffFromName(const std::string& name) { return requireEnumName<SolveError>(kFalloffNames, name, "falloff"); }

namespace {

// Keeps a vertex exactly on a point handle finite: its weight dominates by 1/eps^(2 alpha).
constexpr float kMinDistance = 1e-6f;
constexpr std::size_t kChunk = 1024;
// The surface falloff's floor on a weight relative to the largest at its vertex. Its
// ratios reach 1e-30 and below, and where one point handle then holds nearly all of a
// vertex's weight the fit's C is nearly singular: at 1e-10 a rigid motion of the rig came
// back 2.5-5e-5 of the diagonal off (METHOD.md wants 1e-5), and up to 1e-6 so many
// vertices took the rotation fit's 4x4 eigensolver fallback that a frame cost 1.5-4 times
// the focal falloff's (posemls_bench, random rigs); at 1e-4 both are gone and the quality
// benchmark barely moves (1e-3 lowers the parts' follow by 2 points). The price: a
// vertex on a point handle lands on it to about 1e-4 of the handles' spread, and every
// handle's motion reaches every vertex at that level times its lever arm (less than the
// focal falloff's own weights at alpha 2 five handle-distances away, but a per-frame
// glTF's sparse morph target is no longer sparse). It fades out toward a point handle's
// centre (surfaceFloors), so a vertex there still lands on the handle.
constexpr float kSurfaceMinWeight = 1e-4f;

float handleSize(const Handle& h) { return h.semiMajor() * h.influence; }

// d of vertices [begin, end) to one handle, normalised by its size: 1 on the drawn surface.
void euclideanDistances(const Mesh& rest, const Handle& h, std::size_t begin, std::size_t end, float* out) {
  const Eigen::Vector3f a = h.head, b = h.tail;
  const float scale = 1.0f / (2.0f * handleSize(h));
  for (std::size_t v = begin; v < end; ++v) {
    const Eigen::Vector3f& x = rest.positions[v];
    out[v] = ((x - a).norm() + (x - b).norm()) * scale;  // a point: 2|x - p| / (2 r)
  }
}

void ellipsoidLambdas(const Mesh& rest, const Handle& h, std::size_t begin, std::size_t end, float* out) {
  const float c = h.halfLength();
  const float scale = 1.0f / (4.0f * c);
  for (std::size_t v = begin; v < end; ++v) {
    const Eigen::Vector3f& x = rest.positions[v];
    // lambda = |e(v) - a| / 2c with |e - a| = c + (|x - a| - |x - b|) / 2 (METHOD.md Eq. 10-11).
    out[v] = std::clamp(0.5f + ((x - h.head).norm() - (x - h.tail).norm()) * scale, 0.0f, 1.0f);
  }
}

// The reach's factor keep = 1 - min(1, reach / |v - e(v)|) for vertices [begin, end), from
// their lambdas (WeightOptions::reach): the point pair p = v + keep (e - v) lies `reach`
// out from the segment toward v, or at v itself when v is nearer.
void ellipsoidKeeps(const Mesh& rest, const Handle& h, float reach, const float* lambdas, std::size_t begin, std::size_t end,
                    float* out) {
  const Eigen::Vector3f ab = h.tail - h.head;
  for (std::size_t v = begin; v < end; ++v) {
    const float distance = (rest.positions[v] - (h.head + lambdas[v] * ab)).norm();
    out[v] = distance > reach ? 1.0f - reach / distance : 0.0f;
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

void topologicalDistances(const Mesh& rest, std::span<const Handle> handles, const WeightOptions& options,
                          std::vector<float>& distances, const ProgressCallback& progress) {
  const std::size_t n = rest.positions.size();
  // A point cloud's graph and paths run on its points renumbered along a space-filling
  // curve (rank i is vertex order[i]): in the file's order neighbours are far apart in memory.
  std::vector<std::uint32_t> order, rank;
  Mesh renumbered;
  if (rest.triangles.empty()) {
    order = mesh_detail::spatialOrder(rest.positions);
    rank.resize(n);
    renumbered.positions.resize(n);
#pragma omp parallel for schedule(static)
    for (std::int64_t i = 0; i < std::int64_t(n); ++i) {
      rank[order[std::size_t(i)]] = std::uint32_t(i);
      renumbered.positions[std::size_t(i)] = rest.positions[order[std::size_t(i)]];
    }
  }
  const Mesh& graphMesh = order.empty() ? rest : renumbered;
  // The graph takes [0.1, 0.2) of the progress: for a large point cloud it is most of the work.
  const EdgeGraph graph =
      buildEdgeGraph(graphMesh, options.knnNeighbours, [&](double f) { return !progress || progress(0.1 + 0.1 * f); });
  const auto handleCount = static_cast<std::ptrdiff_t>(handles.size());
  std::atomic<int> done{0};
  std::atomic<bool> cancelled{false};
  std::mutex progressMutex;
#pragma omp parallel
  {
    std::vector<float> path;
#pragma omp for schedule(dynamic, 1)
    for (std::ptrdiff_t i = 0; i < handleCount; ++i) {
      if (cancelled) continue;
      const Handle& h = handles[i];
      float* d = distances.data() + std::size_t(i) * n;  // holds the Euclidean distance on entry
      std::vector<Seed> seeds = topologicalSeeds(rest, h, d);
      if (!order.empty())
        for (Seed& s : seeds) s.vertex = rank[s.vertex];
      shortestPaths(graph, seeds, path);
      const float inverseSize = 1.0f / handleSize(h);
      // Components the handle does not reach keep the Euclidean distance (METHOD.md's fallback).
      for (std::size_t i = 0; i < n; ++i)
        if (std::isfinite(path[i])) d[order.empty() ? i : order[i]] = path[i] * inverseSize;
      const int finished = ++done;
      if (progress) {
        std::lock_guard lock(progressMutex);
        if (!progress(0.2 + 0.7 * finished / double(handleCount))) cancelled = true;
      }
    }
  }
  if (cancelled) throw Cancelled();
}

// The falloff exponents 2 alpha_h, and whether every handle shares one.
struct Exponents {
  std::vector<float> perHandle;
  bool uniform = true;
};

Exponents exponentsOf(std::span<const Handle> handles, float alpha) {
  Exponents e;
  for (const Handle& h : handles) {
    e.perHandle.push_back(2.0f * h.alpha.value_or(alpha));
    e.uniform = e.uniform && e.perHandle.back() == e.perHandle.front();
  }
  return e;
}

// For vertices [begin, begin + count): w_h = (d_min / d_h)^(2 alpha) then normalised. The
// same ratios as 1/d^(2 alpha), without overflow for a vertex on a handle or a large alpha.
// `reference` and `sum` are scratch of at least `count` floats. `floors` (or nullptr)
// floors each vertex's w_h before normalising (the surface falloff's, kSurfaceMinWeight).
void chunkToWeights(const Exponents& exponents, float* values, std::size_t n, std::size_t begin, std::size_t count,
                    float* reference, float* sum, const float* floors) {
  const std::size_t h = exponents.perHandle.size();
  std::fill_n(sum, count, 0.0f);
  if (exponents.uniform) {
    std::fill_n(reference, count, std::numeric_limits<float>::max());
    for (std::size_t i = 0; i < h; ++i) {
      float* d = values + i * n + begin;
      for (std::size_t k = 0; k < count; ++k) {
        d[k] = std::max(d[k], kMinDistance);
        reference[k] = std::min(reference[k], d[k]);
      }
    }
    const float e = exponents.perHandle[0];
    for (std::size_t i = 0; i < h; ++i) {
      float* d = values + i * n + begin;
      for (std::size_t k = 0; k < count; ++k) {
        const float ratio = reference[k] / d[k];
        const float r2 = ratio * ratio;
        const float r4 = r2 * r2;  // alpha 1, 2 (and the surface default 4) without pow
        const float w = std::max(e == 2.0f   ? r2
                                 : e == 4.0f ? r4
                                 : e == 8.0f ? r4 * r4
                                 : e == 0.0f ? 1.0f
                                             : std::pow(ratio, e),
                                 floors ? floors[k] : 0.0f);
        d[k] = w;
        sum[k] += w;
      }
    }
  } else {  // per-handle alphas: log domain, shifted by the largest log weight
    std::fill_n(reference, count, std::numeric_limits<float>::lowest());
    for (std::size_t i = 0; i < h; ++i) {
      float* d = values + i * n + begin;
      for (std::size_t k = 0; k < count; ++k) {
        d[k] = -exponents.perHandle[i] * std::log(std::max(d[k], kMinDistance));
        reference[k] = std::max(reference[k], d[k]);
      }
    }
    for (std::size_t i = 0; i < h; ++i) {
      float* d = values + i * n + begin;
      for (std::size_t k = 0; k < count; ++k) {
        d[k] = std::max(std::exp(d[k] - reference[k]), floors ? floors[k] : 0.0f);
        sum[k] += d[k];
      }
    }
  }
  for (std::size_t k = 0; k < count; ++k) sum[k] = 1.0f / sum[k];
  for (std::size_t i = 0; i < h; ++i) {
    float* w = values + i * n + begin;
    for (std::size_t k = 0; k < count; ++k) w[k] *= sum[k];
  }
}

// Runs `work(begin, end)` over vertex chunks in one parallel region: one fork and join
// for the whole pass, which matters on a loaded machine.
template <class Work>
void forChunks(std::size_t n, Work work) {
  const auto chunks = static_cast<std::ptrdiff_t>((n + kChunk - 1) / kChunk);
#pragma omp parallel for schedule(static)
  for (std::ptrdiff_t c = 0; c < chunks; ++c) {
    const std::size_t begin = std::size_t(c) * kChunk;
    work(begin, std::min(n, begin + kChunk));
  }
}

void checkInputs(const Mesh& rest, std::span<const Handle> handles, const WeightOptions& options) {
  if (handles.empty()) throw RigError("weights: the rig has no handles");
  if (rest.positions.empty()) throw SolveError("weights: the mesh has no vertices");
  if (!std::isfinite(options.alpha) || options.alpha < 0.0f)
    throw SolveError("weights: alpha must be a finite number >= 0, got " + std::to_string(options.alpha));
  if (!std::isfinite(options.band) || options.band <= 0.0f)
    throw SolveError("weights: band must be a finite number > 0, got " + std::to_string(options.band));
  if (!std::isfinite(options.cutoff) || options.cutoff < 0.0f || options.cutoff >= 0.5f)
    throw SolveError("weights: cutoff must be a number in [0, 0.5), got " + std::to_string(options.cutoff));
  if (!std::isfinite(options.reach) || options.reach < 0.0f)
    throw SolveError("weights: reach must be a finite number >= 0, got " + std::to_string(options.reach));
}

// The surface falloff measures in one length for the whole rig, its median handle size:
// a bone's distance in its own size let a large bone (a chest) outweigh a small one (a
// head) on the small one's own skin (docs/DEFORMATION.md).
float surfaceScale(std::span<const Handle> handles) {
  std::vector<float> sizes;
  for (const Handle& h : handles) sizes.push_back(handleSize(h));
  std::nth_element(sizes.begin(), sizes.begin() + std::ptrdiff_t(sizes.size() / 2), sizes.end());
  return std::max(sizes[sizes.size() / 2], std::numeric_limits<float>::min());
}

bool isPoint(const Handle& h) { return h.type == HandleType::Point || h.halfLength() <= 0.0f; }

// The surface falloff's distance s = (x + sqrt(x^2 + band^2)) / 2 of a vertex a length x
// (in the rig's median handle size) outside a handle's drawn capsule: smooth and
// increasing, about band^2 / (4 |x|) deep inside, band / 2 on the surface, x far out.
float surfaceDistance(float outside, float band) { return 0.5f * (outside + std::sqrt(outside * outside + band * band)); }

// s of one handle from a vertex's distance to its focal segment (or point) in mesh units.
float surfaceDistanceOf(const Handle& h, float distance, float scale, float band) {
  const float radius = h.radius;
  const float s = surfaceDistance((distance - radius) / (scale * h.influence), band);
  // A point handle's falls to 0 at the point itself, so a vertex there gets all the weight.
  return isPoint(h) ? s * distance / std::sqrt(distance * distance + radius * radius) : s;
}

// Euclidean: the distance outside each handle's drawn capsule (its focal segment widened
// by its radius), for vertices [begin, end).
void surfaceDistances(const Mesh& rest, const Handle& h, float scale, float band, std::size_t begin, std::size_t end,
                      float* out) {
  const Eigen::Vector3f a = h.head, ab = h.tail - h.head;
  const float length2 = ab.squaredNorm(), inverseLength2 = length2 > 0.0f ? 1.0f / length2 : 0.0f;
  const float inverseUnit = 1.0f / (scale * h.influence), radius = h.radius, band2 = band * band;
  // The same as surfaceDistanceOf, with the handle's constants and its type out of the loop.
  auto capsule = [&](std::size_t v) {
    const Eigen::Vector3f x = rest.positions[v] - a;
    const float t = std::clamp(x.dot(ab) * inverseLength2, 0.0f, 1.0f);
    const float distance = (x - t * ab).norm();
    const float outside = (distance - radius) * inverseUnit;
    return std::pair{distance, 0.5f * (outside + std::sqrt(outside * outside + band2))};
  };
  if (isPoint(h)) {
    for (std::size_t v = begin; v < end; ++v) {
      const auto [distance, s] = capsule(v);
      out[v] = s * distance / std::sqrt(distance * distance + radius * radius);
    }
  } else {
    for (std::size_t v = begin; v < end; ++v) out[v] = capsule(v).second;
  }
}

// Topological: shortest paths (in handle sizes, 1 at the drawn surface) made lengths.
void topologicalToSurface(std::span<const Handle> handles, float scale, float band, float* values, std::size_t n,
                          std::size_t begin, std::size_t end) {
  for (std::size_t i = 0; i < handles.size(); ++i) {
    const Handle& h = handles[i];
    const float size = handleSize(h), radius = h.radius;
    float* d = values + i * n;
    // A path's length past the drawn surface, added to the radius: the capsule's measure.
    for (std::size_t v = begin; v < end; ++v) d[v] = surfaceDistanceOf(h, radius + (d[v] - 1.0f) * size, scale, band);
  }
}

// The floor of each vertex of [begin, end): kSurfaceMinWeight where its nearest handle is
// at least half a band away (its drawn surface), fading to 0 toward a point handle's
// centre, where that handle must hold all the weight (METHOD.md property 2).
void surfaceFloors(const float* distances, std::size_t handles, std::size_t n, float band, std::size_t begin, std::size_t end,
                   float* floors) {
  for (std::size_t v = begin; v < end; ++v) floors[v - begin] = std::numeric_limits<float>::max();
  for (std::size_t i = 0; i < handles; ++i)
    for (std::size_t v = begin; v < end; ++v) floors[v - begin] = std::min(floors[v - begin], distances[i * n + v]);
  const float fade = 2.0f / band;
  for (std::size_t v = begin; v < end; ++v) {
    const float near = std::min(1.0f, floors[v - begin] * fade);
    floors[v - begin] = kSurfaceMinWeight * near * near;
  }
}

// WeightOptions::cutoff over vertices [begin, end): Blender's heat_limit_weight (below c
// nothing, from c to 2c faded from 0 up to 2c), then normalised again.
void applyCutoff(std::span<const Handle> handles, float cutoff, float* weights, std::size_t n, std::size_t begin,
                 std::size_t end) {
  const std::size_t k = handles.size();
  std::vector<float> limited(k);
  for (std::size_t v = begin; v < end; ++v) {
    float sum = 0.0f;
    bool ellipsoidLeft = false;
    for (std::size_t h = 0; h < k; ++h) {
      const float w = weights[h * n + v];
      limited[h] = w < cutoff ? 0.0f : w < 2.0f * cutoff ? (w - cutoff) / cutoff * 2.0f * cutoff : w;
      sum += limited[h];
      ellipsoidLeft = ellipsoidLeft || (limited[h] > 0.0f && !isPoint(handles[h]));
    }
    if (!ellipsoidLeft || !(sum > 0.0f)) continue;
    for (std::size_t h = 0; h < k; ++h) weights[h * n + v] = limited[h] / sum;
  }
}

}  // namespace

std::vector<float> handleDistances(const Mesh& rest, std::span<const Handle> handles, const WeightOptions& options,
                                   const ProgressCallback& progress) {
  checkInputs(rest, handles, options);
  const std::size_t n = rest.positions.size();
  std::vector<float> distances;
  detail::resizeOnHugePages(distances, n * handles.size());
  forChunks(n, [&](std::size_t begin, std::size_t end) {
    for (std::size_t i = 0; i < handles.size(); ++i) euclideanDistances(rest, handles[i], begin, end, distances.data() + i * n);
  });
  reportProgress(progress, 0.1);
  if (options.distance == DistanceType::Topological) topologicalDistances(rest, handles, options, distances, progress);
  return distances;
}

HandleWeights computeWeights(const Mesh& rest, std::span<const Handle> handles, const WeightOptions& options,
                             const ProgressCallback& progress) {
  checkInputs(rest, handles, options);
  HandleWeights result;
  const std::size_t n = result.vertexCount = rest.positions.size();
  result.handleCount = handles.size();
  result.lambdaSlot.assign(handles.size(), -1);
  int slots = 0;
  for (std::size_t i = 0; i < handles.size(); ++i)
    if (handles[i].type == HandleType::Ellipsoid && handles[i].halfLength() > 0.0f) result.lambdaSlot[i] = slots++;
  detail::resizeOnHugePages(result.lambdas, std::size_t(slots) * n);
  if (options.reach > 0.0f) detail::resizeOnHugePages(result.keeps, std::size_t(slots) * n);

  // Heat diffuses over the surface itself: its distance type does not apply.
  const bool heat = options.falloff == Falloff::Heat;
  const bool topological = options.distance == DistanceType::Topological && !heat;
  if (topological) result.weights = handleDistances(rest, handles, options, progress);
  else
    detail::resizeOnHugePages(result.weights, n * handles.size());
  const Exponents exponents = exponentsOf(handles, options.alpha);
  const bool surface = options.falloff == Falloff::Surface;
  const float scale = surface ? surfaceScale(handles) : 0.0f;
  // One pass over the vertices: distances (Euclidean), lambdas, then the weights.
  forChunks(n, [&](std::size_t begin, std::size_t end) {
    float reference[kChunk], sum[kChunk];
    for (std::size_t i = 0; i < handles.size(); ++i) {
      float* out = result.weights.data() + i * n;
      if (!topological && surface) surfaceDistances(rest, handles[i], scale, options.band, begin, end, out);
      else if (!topological && !heat)  // heat's weights replace these below
        euclideanDistances(rest, handles[i], begin, end, out);
      if (result.lambdaSlot[i] >= 0) {
        float* lambdas = result.lambdas.data() + std::size_t(result.lambdaSlot[i]) * n;
        ellipsoidLambdas(rest, handles[i], begin, end, lambdas);
        if (!result.keeps.empty())
          ellipsoidKeeps(rest, handles[i], options.reach * handles[i].radius, lambdas, begin, end,
                         result.keeps.data() + std::size_t(result.lambdaSlot[i]) * n);
      }
    }
    if (surface && topological) topologicalToSurface(handles, scale, options.band, result.weights.data(), n, begin, end);
    float floors[kChunk];
    if (surface) surfaceFloors(result.weights.data(), handles.size(), n, options.band, begin, end, floors);
    if (!heat)
      chunkToWeights(exponents, result.weights.data(), n, begin, end - begin, reference, sum, surface ? floors : nullptr);
  });
  if (heat) result.weights = detail::heatWeights(rest, handles, options.alpha, progressStage(progress, 0.1, 1.0));
  if (options.cutoff > 0.0f)
    forChunks(n, [&](std::size_t begin, std::size_t end) {
      applyCutoff(handles, options.cutoff, result.weights.data(), n, begin, end);
    });
  reportProgress(progress, 1.0);
  return result;
}

}  // namespace posemls
