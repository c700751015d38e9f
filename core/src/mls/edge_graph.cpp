#include "posemls/mls/edge_graph.h"

#include <omp.h>

#include <algorithm>
#include <atomic>
#include <cmath>
#include <limits>
#include <numeric>

#include "mesh/disjoint_sets.h"
#include "mesh/point_tree.h"
#include "posemls/mesh/weld.h"
#include "mls/radix_heap.h"

namespace posemls {

namespace {

using Edge = std::pair<std::uint32_t, std::uint32_t>;

std::vector<Edge> triangleEdges(const Mesh& mesh) {
  std::vector<Edge> edges;
  edges.reserve(mesh.triangles.size() * 6);
  for (const Triangle& t : mesh.triangles) {
    for (int k = 0; k < 3; ++k) {
      const std::uint32_t a = t[k], b = t[(k + 1) % 3];
      if (a == b) continue;
      edges.emplace_back(a, b);
      edges.emplace_back(b, a);
    }
  }
  return edges;
}

using Cloud = mesh_detail::PointCloud;
using KdTree = mesh_detail::PointTree;

// k nearest neighbours through a k-d tree (nanoflann), queried on every core: O(n log n),
// 10M points in seconds where a grid with a sorted cell list took minutes. Each vertex is
// joined both ways to its k nearest other vertices.
/// Directed edges grouped by source: slots[start[v] .. start[v + 1]) are v's neighbours,
/// unsorted and possibly repeated.
struct Buckets {
  std::vector<std::uint32_t> start, slots;
};

Buckets nearestNeighbourEdges(const std::vector<Eigen::Vector3f>& p, int knn, const ProgressCallback& progress) {
  const std::size_t n = p.size();
  if (n < 2 || knn <= 0) return {std::vector<std::uint32_t>(n + 1, 0), {}};
  const Cloud cloud{p};
  const KdTree tree(3, cloud, nanoflann::KDTreeSingleIndexAdaptorParams(16));
  reportProgress(progress, 0.3);
  const std::size_t k = std::min<std::size_t>(std::size_t(knn), n - 1);
  constexpr std::uint32_t kNone = std::numeric_limits<std::uint32_t>::max();
  std::vector<std::uint32_t> nearest(n * k, kNone);
  std::atomic<std::size_t> done{0};
  std::atomic<bool> cancelled{false};
  constexpr std::ptrdiff_t kBatch = 4096;
  const auto batches = static_cast<std::ptrdiff_t>((n + kBatch - 1) / kBatch);
#pragma omp parallel
  {
    std::vector<std::uint32_t> index(k + 1);
    std::vector<float> distance(k + 1);
#pragma omp for schedule(dynamic, 1)
    for (std::ptrdiff_t batch = 0; batch < batches; ++batch) {
      if (cancelled) continue;
      const std::size_t begin = std::size_t(batch) * kBatch, end = std::min(n, begin + kBatch);
      for (std::size_t i = begin; i < end; ++i) {
        // In the tree's leaf order: consecutive queries are neighbours in space and walk
        // the same nodes, where the file's order (a scan's, or random) misses the cache.
        const std::size_t v = tree.vAcc[i];
        // k + 1: the vertex itself is among them (or a coincident one in its place).
        const std::size_t found = tree.knnSearch(p[v].data(), k + 1, index.data(), distance.data());
        std::size_t taken = 0;
        for (std::size_t i = 0; i < found && taken < k; ++i)
          if (index[i] != v) nearest[v * k + taken++] = index[i];
      }
      const std::size_t finished = done += end - begin;
      if (progress && omp_get_thread_num() == 0 && !progress(0.3 + 0.6 * double(finished) / double(n))) cancelled = true;
    }
  }
  if (cancelled) throw Cancelled();
  // Both ways: v's own k, and v in the lists of those that chose it.
  std::vector<std::uint32_t> start(n + 1, 0);
  for (std::size_t v = 0; v < n; ++v)
    for (std::size_t i = 0; i < k; ++i)
      if (const std::uint32_t u = nearest[v * k + i]; u != kNone) ++start[v + 1], ++start[u + 1];
  std::partial_sum(start.begin(), start.end(), start.begin());
  std::vector<std::uint32_t> slots(start[n]), fill(start.begin(), start.end() - 1);
  for (std::size_t v = 0; v < n; ++v)
    for (std::size_t i = 0; i < k; ++i)
      if (const std::uint32_t u = nearest[v * k + i]; u != kNone) {
        slots[fill[v]++] = u;
        slots[fill[u]++] = std::uint32_t(v);
      }
  return {std::move(start), std::move(slots)};
}

Buckets bucketsOf(std::size_t n, const std::vector<Edge>& edges) {
  Buckets b;
  b.start.assign(n + 1, 0);
  for (const Edge& e : edges) ++b.start[e.first + 1];
  std::partial_sum(b.start.begin(), b.start.end(), b.start.begin());
  b.slots.resize(edges.size());
  std::vector<std::uint32_t> fill(b.start.begin(), b.start.end() - 1);
  for (const Edge& e : edges) b.slots[fill[e.first]++] = e.second;
  return b;
}

// The CSR from buckets: each vertex's list sorted and deduplicated in place (a vertex has
// a handful of neighbours), then packed, with the lengths; every step in parallel.
void fillAdjacency(const Mesh& mesh, Buckets b, EdgeGraph& g) {
  const std::size_t n = mesh.positions.size();
  std::vector<std::uint32_t> unique(n + 1, 0);
#pragma omp parallel for schedule(static, 8192)
  for (std::int64_t v = 0; v < std::int64_t(n); ++v) {
    const auto first = b.slots.begin() + b.start[std::size_t(v)], last = b.slots.begin() + b.start[std::size_t(v) + 1];
    std::sort(first, last);
    unique[std::size_t(v) + 1] = std::uint32_t(std::unique(first, last) - first);
  }
  std::partial_sum(unique.begin(), unique.end(), unique.begin());
  g.offsets = std::move(unique);
  g.neighbours.resize(g.offsets[n]);
  g.lengths.resize(g.offsets[n]);
#pragma omp parallel for schedule(static, 8192)
  for (std::int64_t v = 0; v < std::int64_t(n); ++v) {
    const std::size_t from = b.start[std::size_t(v)], to = g.offsets[std::size_t(v)];
    const std::size_t count = g.offsets[std::size_t(v) + 1] - to;
    for (std::size_t i = 0; i < count; ++i) {
      const std::uint32_t u = b.slots[from + i];
      g.neighbours[to + i] = u;
      g.lengths[to + i] = (mesh.positions[std::size_t(v)] - mesh.positions[u]).norm();
    }
  }
}

}  // namespace

std::vector<PieceBridge> pieceBridges(const Mesh& mesh, float maxDistance) {
  const std::size_t n = mesh.positions.size();
  if (mesh.triangles.empty() || n < 2 || !(maxDistance > 0.0f)) return {};
  mesh_detail::DisjointSets sets(n);
  for (const Triangle& t : mesh.triangles) sets.unite(t[0], t[1]), sets.unite(t[1], t[2]);
  std::vector<char> used(n, 0);
  for (const Triangle& t : mesh.triangles) used[t[0]] = used[t[1]] = used[t[2]] = 1;
  std::vector<std::uint32_t> piece(n), size(n, 0);
  for (std::uint32_t v = 0; v < n; ++v)
    if (used[v]) ++size[piece[v] = sets.find(v)];
  const std::uint32_t largest = std::uint32_t(std::max_element(size.begin(), size.end()) - size.begin());
  if (size[largest] == std::size_t(std::count(used.begin(), used.end(), 1))) return {};
  const Cloud cloud{mesh.positions};
  const KdTree tree(3, cloud, nanoflann::KDTreeSingleIndexAdaptorParams(16));
  const float reach2 = maxDistance * maxDistance;
  std::vector<std::uint32_t> partner(n, std::numeric_limits<std::uint32_t>::max());
  // The nearest vertex of another piece is usually among the first few dozen (a piece
  // lies on the surface it touches); more are asked for while the k-th is still in reach.
#pragma omp parallel
  {
    std::vector<std::uint32_t> index;
    std::vector<float> distance;
#pragma omp for schedule(dynamic, 1024)
    for (std::int64_t i = 0; i < std::int64_t(n); ++i) {
      const auto v = std::uint32_t(i);
      if (!used[v] || piece[v] == largest) continue;
      for (std::size_t k = 32;; k *= 4) {
        index.resize(std::min(k, n));
        distance.resize(index.size());
        const std::size_t found = tree.knnSearch(mesh.positions[v].data(), index.size(), index.data(), distance.data());
        std::size_t j = 0;
        while (j < found && distance[j] <= reach2 && (!used[index[j]] || piece[index[j]] == piece[v])) ++j;
        if (j < found && distance[j] <= reach2) {
          partner[v] = index[j];
          break;
        }
        if (found < index.size() || distance[found - 1] > reach2 || k >= n) break;  // nothing of another piece in reach
      }
    }
  }
  std::vector<PieceBridge> bridges;
  for (std::uint32_t v = 0; v < n; ++v)
    if (partner[v] != std::numeric_limits<std::uint32_t>::max()) bridges.push_back({v, partner[v]});
  return bridges;
}

EdgeGraph buildEdgeGraph(const Mesh& mesh, int knn, const ProgressCallback& progress) {
  const std::size_t n = mesh.positions.size();
  EdgeGraph g;
  if (mesh.triangles.empty()) {
    // Copies of one point (a depth scan's invalid pixels, all at the origin) would crowd
    // each other's neighbour lists and cost the k-d tree O(n) a query: the neighbours are
    // found among the distinct points, and each copy joined to its own at distance 0.
    const Weld weld = findCoincidentVertices(mesh);
    if (weld.welded == 0) {
      fillAdjacency(mesh, nearestNeighbourEdges(mesh.positions, knn, progress), g);
    } else {
      std::vector<std::uint32_t> distinct;
      for (std::uint32_t v = 0; v < n; ++v)
        if (weld.representative[v] == v) distinct.push_back(v);
      std::vector<Eigen::Vector3f> points(distinct.size());
      for (std::size_t i = 0; i < distinct.size(); ++i) points[i] = mesh.positions[distinct[i]];
      const Buckets near = nearestNeighbourEdges(points, knn, progress);
      std::vector<Edge> edges;
      edges.reserve(near.slots.size() + 2 * weld.welded);
      for (std::size_t i = 0; i < distinct.size(); ++i)
        for (std::uint32_t s = near.start[i]; s < near.start[i + 1]; ++s) edges.emplace_back(distinct[i], distinct[near.slots[s]]);
      for (std::uint32_t v = 0; v < n; ++v)
        if (const std::uint32_t r = weld.representative[v]; r != v) edges.emplace_back(v, r), edges.emplace_back(r, v);
      fillAdjacency(mesh, bucketsOf(n, edges), g);
    }
  } else {
    const Weld weld = findCoincidentVertices(mesh);
    Mesh storage;
    const Mesh& topology = weldedTopology(mesh, weld, storage);
    std::vector<Edge> edges = triangleEdges(topology);
    // A vertex welded away keeps its distances: joined to the one it shares a place with.
    for (std::uint32_t v = 0; v < n; ++v)
      if (const std::uint32_t r = weld.representative[v]; r != v) edges.emplace_back(v, r), edges.emplace_back(r, v);
    for (const PieceBridge& b : pieceBridges(topology, kPieceJoinFraction * boundingBox(mesh.positions).diagonal())) {
      edges.emplace_back(b.a, b.b);
      edges.emplace_back(b.b, b.a);
    }
    fillAdjacency(mesh, bucketsOf(n, edges), g);
  }
  reportProgress(progress, 0.95);

  // Components by breadth-first search.
  constexpr std::uint32_t unset = std::numeric_limits<std::uint32_t>::max();
  g.component.assign(n, unset);
  std::vector<std::uint32_t> stack;
  for (std::uint32_t start = 0; start < n; ++start) {
    if (g.component[start] != unset) continue;
    const auto id = static_cast<std::uint32_t>(g.componentCount++);
    g.component[start] = id;
    stack.assign(1, start);
    while (!stack.empty()) {
      const std::uint32_t v = stack.back();
      stack.pop_back();
      for (std::uint32_t e = g.offsets[v]; e < g.offsets[v + 1]; ++e) {
        const std::uint32_t u = g.neighbours[e];
        if (g.component[u] == unset) {
          g.component[u] = id;
          stack.push_back(u);
        }
      }
    }
  }
  return g;
}

void shortestPaths(const EdgeGraph& graph, const std::vector<Seed>& seeds, std::vector<float>& distance) {
  const std::size_t n = graph.vertexCount();
  distance.assign(n, std::numeric_limits<float>::infinity());
  mls_detail::RadixHeap heap;
  for (const Seed& s : seeds) {
    const float start = s.distance > 0.0f ? s.distance : 0.0f;  // and -0 to +0: the heap compares bits
    if (start < distance[s.vertex]) {
      distance[s.vertex] = start;
      heap.push(start, s.vertex);
    }
  }
  while (!heap.empty()) {
    const auto [d, v] = heap.pop();
    if (d > distance[v]) continue;  // a stale entry
    for (std::uint32_t e = graph.offsets[v]; e < graph.offsets[v + 1]; ++e) {
      const float nd = d + graph.lengths[e];
      const std::uint32_t u = graph.neighbours[e];
      if (nd < distance[u]) {
        distance[u] = nd;
        heap.push(nd, u);
      }
    }
  }
}

}  // namespace posemls
