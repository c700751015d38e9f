#include "posemls/mls/edge_graph.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numeric>
#include <queue>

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

// k nearest neighbours through a uniform grid with about two points per cell.
std::vector<Edge> nearestNeighbourEdges(const Mesh& mesh, int knn) {
  const auto& p = mesh.positions;
  const std::size_t n = p.size();
  std::vector<Edge> edges;
  if (n < 2 || knn <= 0) return edges;
  const BoundingBox box = boundingBox(p);
  const Eigen::Vector3f extent = (box.max - box.min).cwiseMax(1e-12f);
  const float volume = extent.prod();
  float cell = std::cbrt(std::max(volume, 1e-30f) * 2.0f / float(n));
  cell = std::max(cell, extent.maxCoeff() / 1024.0f);
  const Eigen::Vector3i dims = ((extent / cell).array().floor().cast<int>() + 1).matrix();
  auto cellOf = [&](const Eigen::Vector3f& x) -> Eigen::Vector3i {  // a value, not a dangling expression
    Eigen::Vector3i c = ((x - box.min) / cell).array().floor().cast<int>().matrix();
    return c.cwiseMax(0).cwiseMin(dims - Eigen::Vector3i::Ones());
  };
  auto key = [&](int x, int y, int z) { return (std::size_t(z) * dims.y() + y) * dims.x() + x; };
  std::vector<std::uint32_t> order(n);
  std::iota(order.begin(), order.end(), 0u);
  std::vector<std::size_t> keys(n);
  for (std::size_t v = 0; v < n; ++v) {
    const Eigen::Vector3i c = cellOf(p[v]);
    keys[v] = key(c.x(), c.y(), c.z());
  }
  std::sort(order.begin(), order.end(), [&](auto a, auto b) { return keys[a] < keys[b]; });
  std::vector<std::size_t> sortedKeys(n);
  for (std::size_t i = 0; i < n; ++i) sortedKeys[i] = keys[order[i]];

  const int k = std::min<int>(knn, int(n) - 1);
  std::vector<std::pair<float, std::uint32_t>> found;
  for (std::uint32_t v = 0; v < n; ++v) {
    const Eigen::Vector3i c = cellOf(p[v]);
    // Grow the searched cube until it holds k points and the k-th is within its inner radius.
    for (int ring = 1;; ++ring) {
      found.clear();
      for (int z = std::max(0, c.z() - ring); z <= std::min(dims.z() - 1, c.z() + ring); ++z)
        for (int y = std::max(0, c.y() - ring); y <= std::min(dims.y() - 1, c.y() + ring); ++y)
          for (int x = std::max(0, c.x() - ring); x <= std::min(dims.x() - 1, c.x() + ring); ++x) {
            const std::size_t kk = key(x, y, z);
            auto range = std::equal_range(sortedKeys.begin(), sortedKeys.end(), kk);
            for (auto it = range.first; it != range.second; ++it) {
              const std::uint32_t u = order[it - sortedKeys.begin()];
              if (u != v) found.emplace_back((p[u] - p[v]).squaredNorm(), u);
            }
          }
      const bool coversAll = ring >= dims.maxCoeff();
      if (int(found.size()) >= k) {
        std::nth_element(found.begin(), found.begin() + (k - 1), found.end());
        const float reach = float(ring) * cell;
        if (found[k - 1].first <= reach * reach || coversAll) break;
      } else if (coversAll) {
        break;
      }
    }
    const int take = std::min<int>(k, int(found.size()));
    for (int i = 0; i < take; ++i) {
      edges.emplace_back(v, found[i].second);
      edges.emplace_back(found[i].second, v);
    }
  }
  return edges;
}

// CSR from directed edges, each vertex's list sorted and deduplicated: a counting sort
// by source, then small per-vertex sorts (a mesh vertex has about six neighbours).
void fillAdjacency(const Mesh& mesh, const std::vector<Edge>& edges, EdgeGraph& g) {
  const std::size_t n = mesh.positions.size();
  std::vector<std::uint32_t> start(n + 1, 0);
  for (const Edge& e : edges) ++start[e.first + 1];
  std::partial_sum(start.begin(), start.end(), start.begin());
  std::vector<std::uint32_t> slots(edges.size()), fill(start.begin(), start.end() - 1);
  for (const Edge& e : edges) slots[fill[e.first]++] = e.second;
  g.offsets.assign(n + 1, 0);
  g.neighbours.clear();
  g.neighbours.reserve(edges.size() / 2 + n);
  for (std::size_t v = 0; v < n; ++v) {
    auto first = slots.begin() + start[v], last = slots.begin() + start[v + 1];
    std::sort(first, last);
    last = std::unique(first, last);
    g.neighbours.insert(g.neighbours.end(), first, last);
    g.offsets[v + 1] = static_cast<std::uint32_t>(g.neighbours.size());
  }
  g.lengths.resize(g.neighbours.size());
  for (std::size_t v = 0; v < n; ++v)
    for (std::uint32_t e = g.offsets[v]; e < g.offsets[v + 1]; ++e)
      g.lengths[e] = (mesh.positions[v] - mesh.positions[g.neighbours[e]]).norm();
}

}  // namespace

EdgeGraph buildEdgeGraph(const Mesh& mesh, int knn) {
  const std::size_t n = mesh.positions.size();
  EdgeGraph g;
  fillAdjacency(mesh, mesh.triangles.empty() ? nearestNeighbourEdges(mesh, knn) : triangleEdges(mesh), g);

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
  using Entry = std::pair<float, std::uint32_t>;
  std::vector<Entry> heapStorage;
  heapStorage.reserve(n);
  std::priority_queue<Entry, std::vector<Entry>, std::greater<>> heap(std::greater<>{}, std::move(heapStorage));
  for (const Seed& s : seeds) {
    if (s.distance < distance[s.vertex]) {
      distance[s.vertex] = s.distance;
      heap.emplace(s.distance, s.vertex);
    }
  }
  while (!heap.empty()) {
    const auto [d, v] = heap.top();
    heap.pop();
    if (d > distance[v]) continue;  // a stale entry
    for (std::uint32_t e = graph.offsets[v]; e < graph.offsets[v + 1]; ++e) {
      const float nd = d + graph.lengths[e];
      const std::uint32_t u = graph.neighbours[e];
      if (nd < distance[u]) {
        distance[u] = nd;
        heap.emplace(nd, u);
      }
    }
  }
}

}  // namespace posemls
