#include "heat_weights.h"

#include <Eigen/SparseCholesky>
#include <algorithm>
#include <cmath>
#include <limits>

#include "base/huge_pages.h"
#include "cotan_laplacian.h"
#include "posemls/base/errors.h"
#include "posemls/mesh/mesh_queries.h"
#include "posemls/mesh/weld.h"
#include "posemls/mls/edge_graph.h"

namespace posemls::detail {

namespace {

using Sparse = Eigen::SparseMatrix<double>;

// A vertex that sees no handle (behind a fold, in a separate piece inside another) still
// takes its nearest one, this much weaker, so that every piece's system stays definite.
constexpr double kUnseenHeat = 0.01;
// Each weight is floored at this fraction of its vertex's largest, as the surface falloff's
// are (weights.cpp kSurfaceMinWeight): a vertex that one point handle holds alone would
// leave the rigid fit with a single point pair.
constexpr float kMinRelativeWeight = 1e-4f;
// A bridge between touching pieces (pieceBridges) diffuses heat as an edge of two
// equilateral triangles does: the piece then takes its weights from the surface it lies
// on, not from the handles it alone sees.
constexpr double kBridgeWeight = 0.57735026918962576;  // (cot 60 + cot 60) / 2

Eigen::Vector3f nearestOnHandle(const Handle& h, const Eigen::Vector3f& x) {
  const Eigen::Vector3f ab = h.tail - h.head;
  const float length2 = ab.squaredNorm();
  if (h.type == HandleType::Point || length2 <= 0.0f) return h.head;
  return h.head + std::clamp((x - h.head).dot(ab) / length2, 0.0f, 1.0f) * ab;
}

struct Source {
  std::vector<int> handle;   ///< each vertex's nearest visible handle (or nearest at all)
  std::vector<double> heat;  ///< H: 1 / d^2 to it, weaker where unseen
};

// Per vertex, the nearest handle whose segment it sees (the straight line from the vertex
// to the handle's nearest point crosses no other part of the surface).
Source heatSources(const Mesh& rest, std::span<const Handle> handles, const ProgressCallback& progress) {
  const std::size_t n = rest.positions.size();
  const TriangleGrid grid(rest);
  const float nudge = 1e-5f * std::max(grid.bounds().diagonal(), std::numeric_limits<float>::min());
  Source s{std::vector<int>(n, 0), std::vector<double>(n, 0.0)};
  // In blocks, with progress (and a chance to cancel) between them: the rays are most of
  // the time on a big mesh.
  constexpr std::size_t kBlock = 16384;
  for (std::size_t begin = 0; begin < n; begin += kBlock) {
    const auto end = static_cast<std::ptrdiff_t>(std::min(n, begin + kBlock));
#pragma omp parallel for schedule(dynamic, 256)
    for (std::ptrdiff_t v = std::ptrdiff_t(begin); v < end; ++v) {
      const Eigen::Vector3f& x = rest.positions[std::size_t(v)];
      std::vector<std::pair<float, int>> order;
      for (std::size_t h = 0; h < handles.size(); ++h) order.emplace_back((nearestOnHandle(handles[h], x) - x).norm(), int(h));
      std::sort(order.begin(), order.end());
      int chosen = -1;
      for (const auto& [distance, h] : order) {
        if (distance <= 2.0f * nudge) {
          chosen = h;
          break;
        }
        const Eigen::Vector3f dir = (nearestOnHandle(handles[std::size_t(h)], x) - x) / distance;
        const auto hit = grid.firstHit(x + nudge * dir, dir, distance - 2.0f * nudge);
        if (!hit) {
          chosen = h;
          break;
        }
      }
      const bool seen = chosen >= 0;
      if (!seen) chosen = order.front().second;
      const double d = std::max(double((nearestOnHandle(handles[std::size_t(chosen)], x) - x).norm()), double(nudge));
      s.handle[std::size_t(v)] = chosen;
      s.heat[std::size_t(v)] = (seen ? 1.0 : kUnseenHeat) / (d * d);
    }
    reportProgress(progress, double(end) / double(n));
  }
  return s;
}

// The bridges' terms, as one matrix (adding entries one by one to a compressed matrix
// would move its arrays for each).
Sparse bridgeStiffness(const Mesh& rest) {
  std::vector<Eigen::Triplet<double>> terms;
  for (const PieceBridge& b : pieceBridges(rest, kPieceJoinFraction * boundingBox(rest.positions).diagonal())) {
    const int a = int(b.a), c = int(b.b);  // the matrix's own index type
    terms.insert(terms.end(), {{a, a, kBridgeWeight}, {c, c, kBridgeWeight}, {a, c, -kBridgeWeight}, {c, a, -kBridgeWeight}});
  }
  const auto n = Eigen::Index(rest.positions.size());
  Sparse m(n, n);
  m.setFromTriplets(terms.begin(), terms.end());
  return m;
}

}  // namespace

std::vector<float> heatWeights(const Mesh& fileMesh, std::span<const Handle> handles, float power, const ProgressCallback& progress) {
  // Diffused over the welded topology (a file split along seams is one surface); each
  // welded-away vertex takes its representative's weights at the end.
  const Weld weld = findCoincidentVertices(fileMesh);
  Mesh storage;
  const Mesh& rest = weldedTopology(fileMesh, weld, storage);
  const std::size_t n = rest.positions.size(), k = handles.size();
  const Source source = heatSources(rest, handles, progressStage(progress, 0.0, 0.3));
  const CotanLaplacian laplacian = cotanLaplacian(rest);
  Sparse system = laplacian.stiffness();
  system += bridgeStiffness(rest);
  const std::vector<double>& areas = laplacian.areas;
  double meanArea = 0.0;
  std::size_t used = 0;
  for (double a : areas)
    if (a > 0.0) meanArea += a, ++used;
  meanArea = used ? meanArea / double(used) : 1.0;
  // A vertex no face uses has no area and no neighbours: give it the mean area, so its
  // row reads w = p (its nearest handle alone).
  std::vector<double> mass(n);
  for (std::size_t v = 0; v < n; ++v) mass[v] = (areas[v] > 0.0 ? areas[v] : meanArea) * source.heat[v];
  for (std::size_t v = 0; v < n; ++v) system.coeffRef(Eigen::Index(v), Eigen::Index(v)) += mass[v];
  system.makeCompressed();
  Eigen::SimplicialLDLT<Sparse> solver(system);
  if (solver.info() != Eigen::Success) throw SolveError("heat weights: the diffusion system could not be factorised");
  reportProgress(progress, 0.6);

  std::vector<float> weights;
  resizeOnHugePages(weights, n * k);
  Eigen::VectorXd rhs = Eigen::VectorXd::Zero(Eigen::Index(n));
  for (std::size_t h = 0; h < k; ++h) {
    for (std::size_t v = 0; v < n; ++v) rhs[Eigen::Index(v)] = source.handle[v] == int(h) ? mass[v] : 0.0;
    const Eigen::VectorXd w = solver.solve(rhs);
    float* out = weights.data() + h * n;
    for (std::size_t v = 0; v < n; ++v)
      out[v] = std::isfinite(w[Eigen::Index(v)]) ? float(std::max(w[Eigen::Index(v)], 0.0)) : 0.0f;
    reportProgress(progress, 0.6 + 0.4 * double(h + 1) / double(k));
  }
  // Sharpen, floor, normalise; a vertex left with nothing takes its source alone.
  for (std::size_t v = 0; v < n; ++v) {
    float largest = 0.0f;
    for (std::size_t h = 0; h < k; ++h) {
      float& w = weights[h * n + v];
      if (power != 1.0f) w = std::pow(w, power);
      largest = std::max(largest, w);
    }
    float sum = 0.0f;
    for (std::size_t h = 0; h < k; ++h) {
      float& w = weights[h * n + v];
      w = std::max(w, kMinRelativeWeight * largest);
      sum += w;
    }
    if (!(sum > 0.0f)) {
      weights[std::size_t(source.handle[v]) * n + v] = sum = 1.0f;
    }
    for (std::size_t h = 0; h < k; ++h) weights[h * n + v] /= sum;
  }
  for (std::size_t v = 0; v < n; ++v)  // a representative is the smallest index: done first
    if (const std::uint32_t r = weld.representative[v]; r != v)
      for (std::size_t h = 0; h < k; ++h) weights[h * n + v] = weights[h * n + r];
  return weights;
}

}  // namespace posemls::detail
