#include "figure/marching_cubes.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <exception>
#include <mutex>
#include <stdexcept>
#include <string>
#include <thread>

namespace posemls {

namespace {

// Cube corners and edges in the numbering of Lorensen & Cline and Paul Bourke's tables:
// corners 0-3 go round the z = 0 face, 4-7 round z = 1; edges 0-3 and 4-7 go round
// those faces, 8-11 join them.
constexpr int kCorner[8][3] = {{0, 0, 0}, {1, 0, 0}, {1, 1, 0}, {0, 1, 0}, {0, 0, 1}, {1, 0, 1}, {1, 1, 1}, {0, 1, 1}};
constexpr int kEdgeCorners[12][2] = {{0, 1}, {1, 2}, {2, 3}, {3, 0}, {4, 5}, {5, 6},
                                     {6, 7}, {7, 4}, {0, 4}, {1, 5}, {2, 6}, {3, 7}};
// The corners of each face, counter-clockwise seen from outside the cube.
constexpr int kFaceCorners[6][4] = {{0, 3, 2, 1}, {4, 5, 6, 7}, {0, 1, 5, 4}, {3, 7, 6, 2}, {0, 4, 7, 3}, {1, 2, 6, 5}};

/// How one cell pattern is cut: the closed loops of crossed edges the surface makes
/// on the cell's faces, and how each loop is split into triangles.
struct CellCase {
  std::uint8_t loopCount = 0;
  std::array<std::uint8_t, 4> loopStart{};   ///< first entry of each loop in `edges`
  std::array<std::uint8_t, 4> loopLength{};  ///< crossed edges in each loop
  std::array<std::uint8_t, 4> fanRoot{};     ///< position in the loop to fan from
  std::array<std::int8_t, 12> edges{};       ///< the loops' cell edges, in order
};

/// The case table for the 256 inside/outside patterns of a cell's corners. It is derived
/// here rather than typed in, from one rule applied face by face, which is what makes
/// neighbouring cells agree: on every face, walking its corners counter-clockwise (seen
/// from outside the cell), the surface crosses from each edge where the walk enters the
/// inside to the next edge where it leaves it. On a face with two inside corners on a
/// diagonal this keeps those corners apart; since the rule reads only the face's own four
/// corners, the two cells sharing a face draw the same segments there (in opposite
/// directions, as a closed oriented surface needs). Each crossed edge lies on two faces,
/// entered on one and left on the other, so the segments join into closed loops, which
/// run counter-clockwise seen from outside. Unambiguous patterns give the surfaces of the
/// classic 15 cases.
///
/// A loop becomes a fan of triangles. A fan's inner edges (chords) must not join two
/// vertices that lie on one face, or the cell across that face, which sees the same two
/// vertices, could use the same chord and the edge would have four triangles (this
/// happens only on ambiguous faces, where a loop holds vertices of both segments). So
/// each fan starts at a loop vertex whose chords all cross the cell's interior; every
/// loop of the 256 patterns has one (at most 7 edges a loop, 5 triangles a cell).
struct CaseTable {
  std::array<CellCase, 256> cases;

  CaseTable() {
    int edgeOf[8][8];
    for (auto& row : edgeOf) std::fill(std::begin(row), std::end(row), -1);
    for (int e = 0; e < 12; ++e) {
      edgeOf[kEdgeCorners[e][0]][kEdgeCorners[e][1]] = e;
      edgeOf[kEdgeCorners[e][1]][kEdgeCorners[e][0]] = e;
    }
    bool shareFace[12][12] = {};
    for (const auto& face : kFaceCorners)
      for (int m = 0; m < 4; ++m)
        for (int n = 0; n < 4; ++n) shareFace[edgeOf[face[m]][face[(m + 1) % 4]]][edgeOf[face[n]][face[(n + 1) % 4]]] = true;

    for (int pattern = 0; pattern < 256; ++pattern) {
      const auto inside = [pattern](int corner) { return (pattern >> corner) & 1; };
      std::array<int, 12> next;
      next.fill(-1);
      for (const auto& face : kFaceCorners) {
        for (int m = 0; m < 4; ++m) {
          if (inside(face[m]) || !inside(face[(m + 1) % 4])) continue;  // not an entry
          for (int s = 1; s < 4; ++s) {
            const int a = face[(m + s) % 4], b = face[(m + s + 1) % 4];
            if (inside(a) && !inside(b)) {  // the next exit, counter-clockwise
              next[edgeOf[face[m]][face[(m + 1) % 4]]] = edgeOf[a][b];
              break;
            }
          }
        }
      }
      CellCase& cell = cases[pattern];
      std::array<bool, 12> used{};
      int filled = 0;
      for (int start = 0; start < 12; ++start) {
        if (next[start] < 0 || used[start]) continue;
        const int first = filled;
        for (int e = start; !used[e]; e = next[e]) {
          used[e] = true;
          cell.edges[filled++] = static_cast<std::int8_t>(e);
        }
        const int length = filled - first;
        int root = -1;
        for (int r = 0; r < length && root < 0; ++r) {
          bool clean = true;
          for (int s = 2; s + 1 < length; ++s)  // chords from r skip its two neighbours
            clean = clean && !shareFace[cell.edges[first + r]][cell.edges[first + (r + s) % length]];
          if (clean) root = r;
        }
        if (root < 0) throw std::logic_error("marching cubes: no clean fan for pattern " + std::to_string(pattern));
        cell.loopStart[cell.loopCount] = static_cast<std::uint8_t>(first);
        cell.loopLength[cell.loopCount] = static_cast<std::uint8_t>(length);
        cell.fanRoot[cell.loopCount] = static_cast<std::uint8_t>(root);
        ++cell.loopCount;
      }
    }
  }
};

const CaseTable& caseTable() {
  static const CaseTable table;
  return table;
}

constexpr std::uint32_t kNoVertex = 0xffffffffu;

}  // namespace

ScalarGrid sampleGrid(const LocalField& local, const Eigen::Vector3f& origin, float spacing, const Eigen::Vector3i& size,
                      int threads, float lipschitz) {
  if (size.minCoeff() < 1) throw std::invalid_argument("sampleGrid: every grid size must be at least 1");
  if (!(spacing > 0.0f)) throw std::invalid_argument("sampleGrid: spacing must be positive");
  if (!(lipschitz >= 0.0f)) throw std::invalid_argument("sampleGrid: lipschitz must not be negative");
  ScalarGrid grid;
  grid.size = size;
  grid.origin = origin;
  grid.spacing = spacing;
  grid.values.resize(static_cast<std::size_t>(size.x()) * size.y() * size.z());

  constexpr int kBlock = 4;
  const float half = 0.5f * float(kBlock - 1);
  const float blockRadius = half * std::sqrt(3.0f) * spacing;  // centre to the farthest node
  // Centre to the farthest node one edge outside the block, times the slope bound.
  const float reach = lipschitz * (half + 1.0f) * std::sqrt(3.0f) * spacing;
  const int layers = (size.z() + kBlock - 1) / kBlock;
  const auto sampleLayer = [&](int layer) {
    const int k0 = layer * kBlock, k1 = std::min(k0 + kBlock, size.z());
    for (int j0 = 0; j0 < size.y(); j0 += kBlock)
      for (int i0 = 0; i0 < size.x(); i0 += kBlock) {
        const int i1 = std::min(i0 + kBlock, size.x()), j1 = std::min(j0 + kBlock, size.y());
        const Eigen::Vector3f centre = origin + spacing * Eigen::Vector3f(float(i0) + half, float(j0) + half, float(k0) + half);
        const PointField field = local(centre, blockRadius);
        if (lipschitz > 0.0f) {
          const float value = field(centre);
          if (std::abs(value) > reach) {
            for (int k = k0; k < k1; ++k)
              for (int j = j0; j < j1; ++j)
                for (int i = i0; i < i1; ++i) grid.values[grid.index(i, j, k)] = value;
            continue;
          }
        }
        for (int k = k0; k < k1; ++k)
          for (int j = j0; j < j1; ++j)
            for (int i = i0; i < i1; ++i) grid.values[grid.index(i, j, k)] = field(grid.position(i, j, k));
      }
  };

  if (threads <= 0) threads = static_cast<int>(std::max(1u, std::thread::hardware_concurrency()));
  threads = std::min(threads, layers);
  std::exception_ptr failure;
  std::mutex failureMutex;
  const auto work = [&](int first) {
    try {
      for (int layer = first; layer < layers; layer += threads) sampleLayer(layer);  // interleaved: balanced
    } catch (...) {
      std::lock_guard lock(failureMutex);
      if (!failure) failure = std::current_exception();
    }
  };
  std::vector<std::jthread> pool;
  for (int t = 1; t < threads; ++t) pool.emplace_back(work, t);
  work(0);
  pool.clear();  // joins
  if (failure) std::rethrow_exception(failure);
  return grid;
}

ScalarGrid sampleGrid(const PointField& field, const Eigen::Vector3f& origin, float spacing, const Eigen::Vector3i& size,
                      int threads, float lipschitz) {
  return sampleGrid([&field](const Eigen::Vector3f&, float) { return field; }, origin, spacing, size, threads, lipschitz);
}

Mesh marchingCubes(const ScalarGrid& grid, float iso, float minEdgeFraction) {
  const int nx = grid.size.x(), ny = grid.size.y(), nz = grid.size.z();
  if (grid.size.minCoeff() < 0 ||
      grid.values.size() != static_cast<std::size_t>(nx) * static_cast<std::size_t>(ny) * static_cast<std::size_t>(nz))
    throw std::invalid_argument("marchingCubes: the grid holds " + std::to_string(grid.values.size()) + " samples, expected " +
                                std::to_string(nx) + " x " + std::to_string(ny) + " x " + std::to_string(nz));
  if (!(minEdgeFraction >= 0.0f && minEdgeFraction < 0.5f))
    throw std::invalid_argument("marchingCubes: minEdgeFraction must be in [0, 0.5)");
  for (std::size_t n = 0; n < grid.values.size(); ++n)
    if (std::isnan(grid.values[n])) throw std::invalid_argument("marchingCubes: sample " + std::to_string(n) + " is NaN");

  Mesh mesh;
  if (nx < 2 || ny < 2 || nz < 2) return mesh;

  const auto value = [&](int i, int j, int k) { return grid.values[grid.index(i, j, k)]; };
  const auto addVertex = [&](int i0, int j0, int k0, int i1, int j1, int k1) {
    const float v0 = value(i0, j0, k0), v1 = value(i1, j1, k1);
    float t = (iso - v0) / (v1 - v0);  // v0 and v1 lie on either side of iso, so v1 != v0
    if (!std::isfinite(t)) t = 0.5f;   // an infinite sample: place the vertex mid-edge
    t = std::clamp(t, minEdgeFraction, 1.0f - minEdgeFraction);
    const Eigen::Vector3f p0 = grid.position(i0, j0, k0), p1 = grid.position(i1, j1, k1);
    mesh.positions.push_back(p0 + t * (p1 - p0));
    return static_cast<std::uint32_t>(mesh.positions.size() - 1);
  };
  const auto inside = [&](int i, int j, int k) { return value(i, j, k) < iso; };

  // Vertex ids of crossed edges, kept for two z-planes at a time: x- and y-edges in
  // planes k and k + 1, z-edges between them; entry (i, j) is at i + nx * j.
  const std::size_t plane = static_cast<std::size_t>(nx) * static_cast<std::size_t>(ny);
  std::array<std::vector<std::uint32_t>, 2> xEdges{std::vector<std::uint32_t>(plane), std::vector<std::uint32_t>(plane)};
  std::array<std::vector<std::uint32_t>, 2> yEdges{std::vector<std::uint32_t>(plane), std::vector<std::uint32_t>(plane)};
  std::vector<std::uint32_t> zEdges(plane);
  const auto fillPlane = [&](int k, std::vector<std::uint32_t>& xs, std::vector<std::uint32_t>& ys) {
    std::fill(xs.begin(), xs.end(), kNoVertex);
    std::fill(ys.begin(), ys.end(), kNoVertex);
    for (int j = 0; j < ny; ++j)
      for (int i = 0; i < nx; ++i) {
        const bool in = inside(i, j, k);
        if (i + 1 < nx && in != inside(i + 1, j, k)) xs[i + nx * j] = addVertex(i, j, k, i + 1, j, k);
        if (j + 1 < ny && in != inside(i, j + 1, k)) ys[i + nx * j] = addVertex(i, j, k, i, j + 1, k);
      }
  };

  // Where each cell edge's id is found: the axis it runs along and its first corner.
  struct EdgeSlot {
    int axis, dx, dy, dz;
  };
  std::array<EdgeSlot, 12> slots;
  for (int e = 0; e < 12; ++e) {
    const int* a = kCorner[kEdgeCorners[e][0]];
    const int* b = kCorner[kEdgeCorners[e][1]];
    const int axis = a[0] != b[0] ? 0 : a[1] != b[1] ? 1 : 2;
    slots[e] = {axis, std::min(a[0], b[0]), std::min(a[1], b[1]), std::min(a[2], b[2])};
  }

  const CaseTable& table = caseTable();
  fillPlane(0, xEdges[0], yEdges[0]);
  for (int k = 0; k + 1 < nz; ++k) {
    fillPlane(k + 1, xEdges[1], yEdges[1]);
    std::fill(zEdges.begin(), zEdges.end(), kNoVertex);
    for (int j = 0; j < ny; ++j)
      for (int i = 0; i < nx; ++i)
        if (inside(i, j, k) != inside(i, j, k + 1)) zEdges[i + nx * j] = addVertex(i, j, k, i, j, k + 1);

    for (int j = 0; j + 1 < ny; ++j)
      for (int i = 0; i + 1 < nx; ++i) {
        int pattern = 0;
        for (int c = 0; c < 8; ++c)
          if (inside(i + kCorner[c][0], j + kCorner[c][1], k + kCorner[c][2])) pattern |= 1 << c;
        const CellCase& cell = table.cases[pattern];
        for (int l = 0; l < cell.loopCount; ++l) {
          std::array<std::uint32_t, 12> loop;
          const int length = cell.loopLength[l];
          for (int n = 0; n < length; ++n) {
            const EdgeSlot& s = slots[cell.edges[cell.loopStart[l] + n]];
            const std::size_t at = static_cast<std::size_t>(i + s.dx) + static_cast<std::size_t>(nx) * (j + s.dy);
            loop[n] = s.axis == 0 ? xEdges[s.dz][at] : s.axis == 1 ? yEdges[s.dz][at] : zEdges[at];
          }
          const int r = cell.fanRoot[l];
          for (int s = 1; s + 1 < length; ++s)
            mesh.triangles.push_back({loop[r], loop[(r + s) % length], loop[(r + s + 1) % length]});
        }
      }
    std::swap(xEdges[0], xEdges[1]);
    std::swap(yEdges[0], yEdges[1]);
  }
  return mesh;
}

}  // namespace posemls
