#include "posemls/shape/shape_graph.h"

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <functional>
#include <limits>
#include <numeric>
#include <queue>
#include <unordered_map>
#include <utility>

namespace posemls {

namespace {

using CellKey = std::uint64_t;

/// 21 bits per axis: the grid is at most a few thousand cells across.
CellKey cellKey(const Eigen::Vector3i& c) {
  return (CellKey(std::uint32_t(c.x()) & 0x1fffff) << 42) | (CellKey(std::uint32_t(c.y()) & 0x1fffff) << 21) |
         CellKey(std::uint32_t(c.z()) & 0x1fffff);
}

float surfaceArea(const Mesh& mesh) {
  double area = 0.0;
  for (const Triangle& t : mesh.triangles) {
    const Eigen::Vector3f& a = mesh.positions[t[0]];
    area += 0.5 * double((mesh.positions[t[1]] - a).cross(mesh.positions[t[2]] - a).norm());
  }
  return float(area);
}

struct UnionFind {
  std::vector<std::uint32_t> parent;
  explicit UnionFind(std::size_t n) : parent(n) { std::iota(parent.begin(), parent.end(), 0u); }
  std::uint32_t find(std::uint32_t x) {
    while (parent[x] != x) x = parent[x] = parent[parent[x]];
    return x;
  }
  void join(std::uint32_t a, std::uint32_t b) { parent[find(a)] = find(b); }
};

/// The cell size that gives about `nodes` occupied cells over the surface (or the cloud).
float cellSizeFor(const Mesh& mesh, const BoundingBox& box, std::size_t nodes) {
  const float diagonal = box.diagonal();
  float size = 0.0f;
  if (!mesh.triangles.empty()) size = std::sqrt(surfaceArea(mesh) / float(std::max<std::size_t>(nodes, 1)));
  if (!(size > 0.0f) || !std::isfinite(size)) size = diagonal / std::sqrt(float(std::max<std::size_t>(nodes, 1)));
  // At most about 2^20 cells along an axis (the key's range), at least a cell for a point.
  size = std::max(size, diagonal / 1.0e6f);
  return size > 0.0f && std::isfinite(size) ? size : 1.0f;
}

}  // namespace

ShapeGraph buildShapeGraph(const Mesh& mesh, const ShapeGraphOptions& options) {
  ShapeGraph graph;
  const std::size_t vertexCount = mesh.vertexCount();
  graph.nodeOfVertex.assign(vertexCount, ShapeGraph::kNoNode);
  if (vertexCount == 0) {
    graph.offsets.assign(1, 0);
    return graph;
  }
  const BoundingBox box = boundingBox(mesh.positions);
  const float h = cellSizeFor(mesh, box, options.nodes);
  graph.cellSize = h;

  // Which vertices count: those a triangle uses (all of them for a point cloud).
  std::vector<char> used(vertexCount, mesh.triangles.empty() ? 1 : 0);
  for (const Triangle& t : mesh.triangles)
    for (std::uint32_t v : t) used[v] = 1;

  // Vertices to cells, cells to provisional nodes.
  std::unordered_map<CellKey, std::uint32_t> nodeOfCell;
  std::vector<Eigen::Vector3i> cellOfNode;
  std::vector<Eigen::Vector3d> sums;
  std::vector<std::uint32_t> counts;
  std::vector<std::uint32_t> provisional(vertexCount, ShapeGraph::kNoNode);
  for (std::size_t v = 0; v < vertexCount; ++v) {
    if (!used[v] || !mesh.positions[v].allFinite()) continue;
    const Eigen::Vector3i cell = ((mesh.positions[v] - box.min) / h).array().floor().cast<int>();
    const auto [it, fresh] = nodeOfCell.try_emplace(cellKey(cell), std::uint32_t(cellOfNode.size()));
    if (fresh) {
      cellOfNode.push_back(cell);
      sums.emplace_back(Eigen::Vector3d::Zero());
      counts.push_back(0);
    }
    provisional[v] = it->second;
    sums[it->second] += mesh.positions[v].cast<double>();
    ++counts[it->second];
  }
  const std::size_t cells = cellOfNode.size();

  // Edges between cells, from the triangles' edges.
  std::vector<std::pair<std::uint32_t, std::uint32_t>> edges;
  edges.reserve(mesh.triangles.size() * 3);
  for (const Triangle& t : mesh.triangles)
    for (int k = 0; k < 3; ++k) {
      const std::uint32_t a = provisional[t[k]], b = provisional[t[(k + 1) % 3]];
      if (a != b && a != ShapeGraph::kNoNode && b != ShapeGraph::kNoNode) edges.emplace_back(std::min(a, b), std::max(a, b));
    }
  std::sort(edges.begin(), edges.end());
  edges.erase(std::unique(edges.begin(), edges.end()), edges.end());

  // Pieces, and which of them are specks.
  UnionFind pieces(cells);
  for (const auto& [a, b] : edges) pieces.join(a, b);
  std::unordered_map<std::uint32_t, std::uint64_t> pieceWeight;
  std::uint64_t total = 0;
  for (std::uint32_t n = 0; n < cells; ++n) {
    pieceWeight[pieces.find(n)] += counts[n];
    total += counts[n];
  }
  graph.pieces = mesh.triangles.empty() ? 0 : pieceWeight.size();
  std::vector<char> keep(cells, 1);
  if (!mesh.triangles.empty()) {
    for (const auto& [root, weight] : pieceWeight)
      if (double(weight) < double(options.speckShare) * double(total) && pieceWeight.size() > 1) ++graph.specks;
    for (std::uint32_t n = 0; n < cells; ++n)
      if (pieceWeight.size() > 1 && double(pieceWeight[pieces.find(n)]) < double(options.speckShare) * double(total))
        keep[n] = 0;
  }

  // Bridges: grid neighbours in different pieces (pieces that nearly touch), and every
  // grid neighbour of a point cloud.
  for (std::uint32_t n = 0; n < cells; ++n) {
    if (!keep[n]) continue;
    for (int dx = -1; dx <= 1; ++dx)
      for (int dy = -1; dy <= 1; ++dy)
        for (int dz = -1; dz <= 1; ++dz) {
          if (dx == 0 && dy == 0 && dz == 0) continue;
          const auto it = nodeOfCell.find(cellKey(cellOfNode[n] + Eigen::Vector3i(dx, dy, dz)));
          if (it == nodeOfCell.end() || it->second <= n || !keep[it->second]) continue;
          const bool cloud = mesh.triangles.empty();
          if (!cloud && pieces.find(n) == pieces.find(it->second)) continue;
          edges.emplace_back(n, it->second);
          if (!cloud) ++graph.bridges;
        }
  }
  std::sort(edges.begin(), edges.end());
  edges.erase(std::unique(edges.begin(), edges.end()), edges.end());

  // Compact the kept nodes and build the CSR adjacency.
  std::vector<std::uint32_t> index(cells, ShapeGraph::kNoNode);
  for (std::uint32_t n = 0; n < cells; ++n) {
    if (!keep[n]) continue;
    index[n] = std::uint32_t(graph.positions.size());
    graph.positions.push_back((sums[n] / double(counts[n])).cast<float>());
    graph.weight.push_back(counts[n]);
  }
  for (std::size_t v = 0; v < vertexCount; ++v)
    if (provisional[v] != ShapeGraph::kNoNode) graph.nodeOfVertex[v] = index[provisional[v]];
  const std::size_t nodes = graph.positions.size();
  std::vector<std::uint32_t> degree(nodes, 0);
  for (const auto& [a, b] : edges)
    if (keep[a] && keep[b]) ++degree[index[a]], ++degree[index[b]];
  graph.offsets.assign(nodes + 1, 0);
  for (std::size_t n = 0; n < nodes; ++n) graph.offsets[n + 1] = graph.offsets[n] + degree[n];
  graph.neighbours.resize(graph.offsets.back());
  graph.lengths.resize(graph.offsets.back());
  std::vector<std::uint32_t> fill(graph.offsets.begin(), graph.offsets.end() - 1);
  for (const auto& [a, b] : edges) {
    if (!keep[a] || !keep[b]) continue;
    const std::uint32_t i = index[a], j = index[b];
    const float length = (graph.positions[i] - graph.positions[j]).norm();
    graph.neighbours[fill[i]] = j, graph.lengths[fill[i]++] = length;
    graph.neighbours[fill[j]] = i, graph.lengths[fill[j]++] = length;
  }
  return graph;
}

std::vector<float> graphDistances(const ShapeGraph& graph, std::span<const std::uint32_t> sources,
                                  std::vector<std::uint32_t>* parent, float limit) {
  const std::size_t n = graph.nodeCount();
  std::vector<float> distance(n, std::numeric_limits<float>::infinity());
  if (parent) parent->assign(n, ShapeGraph::kNoNode);
  using Entry = std::pair<float, std::uint32_t>;
  std::priority_queue<Entry, std::vector<Entry>, std::greater<>> queue;
  for (std::uint32_t s : sources) {
    if (s >= n) continue;
    distance[s] = 0.0f;
    queue.emplace(0.0f, s);
  }
  while (!queue.empty()) {
    const auto [d, u] = queue.top();
    queue.pop();
    if (d > distance[u]) continue;
    const auto neighbours = graph.neighboursOf(u);
    const auto lengths = graph.lengthsOf(u);
    for (std::size_t k = 0; k < neighbours.size(); ++k) {
      const std::uint32_t v = neighbours[k];
      const float candidate = d + lengths[k];
      if (candidate < distance[v] && candidate <= limit) {
        distance[v] = candidate;
        if (parent) (*parent)[v] = u;
        queue.emplace(candidate, v);
      }
    }
  }
  return distance;
}

}  // namespace posemls
