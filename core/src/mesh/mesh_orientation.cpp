// Orientation: two-face edges from per-vertex buckets, pieces by union-find over them,
// signed volumes per piece from its area centroid, and the walk that makes a piece agree.

#include "posemls/mesh/mesh_orientation.h"

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <omp.h>
#include <memory>
#include <numeric>
#include <queue>

#include "posemls/base/errors.h"
#include "mesh/disjoint_sets.h"

namespace posemls {
namespace {

using mesh_detail::DisjointSets;

/// Faces f and g meet along an edge of exactly two faces; `agree` when they run opposite
/// ways along it (the consistent case).
struct Adjacency {
  std::uint32_t f, g;
  bool agree;
};

/// Every two-face edge, found by bucketing each directed edge under its lower vertex (CSR)
/// and pairing within the short buckets (a handful of entries each: a quadratic scan beats
/// sorting them). Buckets are paired in parallel; each thread keeps its own list.
std::vector<Adjacency> adjacencies(const Mesh& mesh) {
  const std::size_t n = mesh.positions.size();
  if (mesh.triangles.size() >= (std::size_t(1) << 31)) throw Error("mesh orientation: more than 2^31 triangles");
  // An entry: the higher vertex, and the face with its direction in the top bit (set when
  // the edge runs from the lower vertex to the higher).
  struct Entry {
    std::uint32_t other, faceAndForward;
  };
  constexpr std::uint32_t kForward = 1u << 31;
  for (std::size_t f = 0; f < mesh.triangles.size(); ++f)
    for (const std::uint32_t v : mesh.triangles[f])
      if (v >= n)
        throw Error("mesh orientation: triangle " + std::to_string(f) + " uses vertex " + std::to_string(v) +
                    ", the mesh has " + std::to_string(n));
  // Each thread owns a range of lower vertices and scans every face for the edges whose
  // bucket it owns: the scattered writes (the cost) are shared, and each bucket is still
  // filled in face order.
  std::vector<std::uint32_t> start(n + 1, 0);
  std::unique_ptr<Entry[]> entries;
#pragma omp parallel
  {
    const std::size_t threads = std::size_t(omp_get_num_threads()), me = std::size_t(omp_get_thread_num());
    const std::uint32_t lo = std::uint32_t(n * me / threads), hi = std::uint32_t(n * (me + 1) / threads);
    const auto forOwnedEdges = [&](auto&& edge) {
      for (std::uint32_t f = 0; f < mesh.triangles.size(); ++f) {
        const Triangle& t = mesh.triangles[f];
        for (int k = 0; k < 3; ++k) {
          const std::uint32_t a = t[k], b = t[(k + 1) % 3], low = std::min(a, b);
          if (a != b && low >= lo && low < hi) edge(f, a, b, low);
        }
      }
    };
    forOwnedEdges([&](std::uint32_t, std::uint32_t, std::uint32_t, std::uint32_t low) { ++start[low + 1]; });
#pragma omp barrier
#pragma omp single
    {
      for (std::size_t v = 0; v < n; ++v) start[v + 1] += start[v];
      entries.reset(new Entry[start[n]]);  // uninitialised: every slot is written below
    }
    std::vector<std::uint32_t> fill(start.begin() + lo, start.begin() + hi);
    forOwnedEdges([&](std::uint32_t f, std::uint32_t a, std::uint32_t b, std::uint32_t low) {
      entries[fill[low - lo]++] = {std::max(a, b), f | (a < b ? kForward : 0u)};
    });
  }
  // Per thread, joined in thread order: with a static schedule the order is the same every run.
  std::vector<std::vector<Adjacency>> perThread{std::size_t(omp_get_max_threads())};
#pragma omp parallel
  {
    std::vector<Adjacency>& mine = perThread[std::size_t(omp_get_thread_num())];
    mine.reserve(start[n] / 2 / perThread.size() + 16);
#pragma omp for schedule(static, 4096) nowait
    for (std::int64_t v = 0; v < std::int64_t(n); ++v) {
      const Entry* first = entries.get() + start[std::size_t(v)];
      const Entry* last = entries.get() + start[std::size_t(v) + 1];
      for (const Entry* i = first; i != last; ++i) {
        // Count the entries with the same other vertex; pair when exactly two.
        const Entry* partner = nullptr;
        int same = 1;
        bool earlier = false;
        for (const Entry* j = first; j != last; ++j) {
          if (j == i || j->other != i->other) continue;
          if (j < i) earlier = true;
          partner = j;
          ++same;
        }
        if (earlier || same != 2) continue;  // reported once, from the first of the two
        const std::uint32_t f = i->faceAndForward & ~kForward, g = partner->faceAndForward & ~kForward;
        if (f != g)
          mine.push_back({f, g, (i->faceAndForward & kForward) != (partner->faceAndForward & kForward)});
      }
    }
  }
  std::size_t total = 0;
  for (const auto& list : perThread) total += list.size();
  std::vector<Adjacency> result;
  result.reserve(total);
  for (const auto& list : perThread) result.insert(result.end(), list.begin(), list.end());
  return result;
}

/// Per piece: the volume from its area centroid, V_c = V_0 - c . S / 3 with S the sum of
/// the area vectors, accumulated about the mesh's box centre for precision far from the origin.
struct VolumeSums {
  double v0 = 0, area = 0;
  Eigen::Vector3d areaVector = Eigen::Vector3d::Zero(), centroid = Eigen::Vector3d::Zero();
  void add(const Eigen::Vector3d& a, const Eigen::Vector3d& b, const Eigen::Vector3d& c, bool flipped) {
    const Eigen::Vector3d cross = (b - a).cross(c - a);  // about the box centre: small numbers
    const double sign = flipped ? -1.0 : 1.0;
    v0 += sign * a.dot(b.cross(c)) / 6.0;
    areaVector += sign * 0.5 * cross;
    const double faceArea = 0.5 * cross.norm();
    area += faceArea;
    centroid += faceArea * (a + b + c) / 3.0;
  }
  void merge(const VolumeSums& o) {
    v0 += o.v0;
    area += o.area;
    areaVector += o.areaVector;
    centroid += o.centroid;
  }
  double volume() const {
    if (!(area > 0.0)) return 0.0;
    return v0 - (centroid / area).dot(areaVector) / 3.0;
  }
  bool determined() const { return std::abs(volume()) > 1e-3 * std::pow(area, 1.5); }
};

/// Pieces (roots of the union-find over two-face edges) numbered largest first, and each
/// face's piece.
std::vector<std::uint32_t> pieceOfFace(const Mesh& mesh, const std::vector<Adjacency>& adj, std::size_t& pieces) {
  const std::uint32_t faces = std::uint32_t(mesh.triangles.size());
  DisjointSets sets(faces);
  for (const Adjacency& a : adj) sets.unite(a.f, a.g);
  // Label the pieces in the order of their first face (whatever the union order), reusing
  // the label array as root -> label, then renumber largest first.
  constexpr std::uint32_t kNone = ~0u;
  std::vector<std::uint32_t> label(faces, kNone), piece(faces), count;
  for (std::uint32_t f = 0; f < faces; ++f) {
    std::uint32_t& l = label[sets.find(f)];
    if (l == kNone) l = std::uint32_t(count.size()), count.push_back(0);
    ++count[piece[f] = l];
  }
  pieces = count.size();
  std::vector<std::uint32_t> order(pieces), number(pieces);
  std::iota(order.begin(), order.end(), 0u);
  std::stable_sort(order.begin(), order.end(), [&](std::uint32_t x, std::uint32_t y) { return count[x] > count[y]; });
  for (std::uint32_t i = 0; i < pieces; ++i) number[order[i]] = i;
  bool identity = true;
  for (std::uint32_t i = 0; i < pieces && identity; ++i) identity = number[i] == i;
  if (!identity)
    for (auto& p : piece) p = number[p];
  return piece;
}

std::vector<VolumeSums> volumes(const Mesh& mesh, const std::vector<std::uint32_t>& piece, std::size_t pieces,
                                const std::vector<char>* flipped) {
  const Eigen::Vector3d centre = boundingBox(mesh.positions).center().cast<double>();
  // Per-thread sums when the pieces are few (a character: a handful), else one pass.
  const bool parallel = pieces <= 4096 && mesh.triangles.size() > 100000;
  std::vector<std::vector<VolumeSums>> perThread(parallel ? std::size_t(omp_get_max_threads()) : 1,
                                                 std::vector<VolumeSums>(pieces));
#pragma omp parallel if (parallel)
  {
    std::vector<VolumeSums>& sums = perThread[std::size_t(omp_get_thread_num())];
#pragma omp for schedule(static)
    for (std::int64_t f = 0; f < std::int64_t(mesh.triangles.size()); ++f) {
      const Triangle& t = mesh.triangles[std::size_t(f)];
      sums[piece[std::size_t(f)]].add(mesh.positions[t[0]].cast<double>() - centre,
                                      mesh.positions[t[1]].cast<double>() - centre,
                                      mesh.positions[t[2]].cast<double>() - centre, flipped && (*flipped)[std::size_t(f)]);
    }
  }
  std::vector<VolumeSums> sums = std::move(perThread[0]);
  for (std::size_t t = 1; t < perThread.size(); ++t)
    for (std::size_t i = 0; i < pieces; ++i) sums[i].merge(perThread[t][i]);
  return sums;
}

}  // namespace

const char* orientationName(SurfaceOrientation orientation) {
  switch (orientation) {
    case SurfaceOrientation::Outward: return "outward";
    case SurfaceOrientation::InsideOut: return "inside-out";
    case SurfaceOrientation::Mixed: return "mixed";
    case SurfaceOrientation::Undetermined: break;
  }
  return "undetermined";
}

OrientationReport analyzeOrientation(const Mesh& mesh) {
  OrientationReport report;
  const std::vector<Adjacency> adj = adjacencies(mesh);
  std::size_t pieces = 0;
  const std::vector<std::uint32_t> piece = pieceOfFace(mesh, adj, pieces);
  const std::vector<VolumeSums> sums = volumes(mesh, piece, pieces, nullptr);
  report.pieces.resize(pieces);
  for (std::size_t f = 0; f < mesh.triangles.size(); ++f) ++report.pieces[piece[f]].faces;
  for (const Adjacency& a : adj)
    if (!a.agree) ++report.pieces[piece[a.f]].disagreeingEdges, ++report.disagreeingEdges;
  for (std::size_t i = 0; i < pieces; ++i) {
    PieceOrientation& p = report.pieces[i];
    p.signedVolume = sums[i].volume();
    if (p.disagreeingEdges > 0) p.orientation = SurfaceOrientation::Mixed, ++report.mixedPieces;
    else if (!sums[i].determined()) p.orientation = SurfaceOrientation::Undetermined, ++report.flatPieces;
    else if (p.signedVolume > 0) p.orientation = SurfaceOrientation::Outward, ++report.outwardPieces;
    else p.orientation = SurfaceOrientation::InsideOut, ++report.insideOutPieces;
  }
  if (report.mixedPieces > 0 || (report.outwardPieces > 0 && report.insideOutPieces > 0))
    report.orientation = SurfaceOrientation::Mixed;
  else if (report.outwardPieces > 0) report.orientation = SurfaceOrientation::Outward;
  else if (report.insideOutPieces > 0) report.orientation = SurfaceOrientation::InsideOut;
  return report;
}

void flipWinding(Mesh& mesh) {
  for (Triangle& t : mesh.triangles) std::swap(t[1], t[2]);
}

std::size_t orientOutward(Mesh& mesh) {
  const std::vector<Adjacency> adj = adjacencies(mesh);
  std::size_t pieces = 0;
  const std::vector<std::uint32_t> piece = pieceOfFace(mesh, adj, pieces);
  // Walk each piece breadth first from its first face, flipping a neighbour that disagrees
  // with the face it is reached from.
  std::vector<std::uint32_t> start(mesh.triangles.size() + 1, 0);
  for (const Adjacency& a : adj) ++start[a.f + 1], ++start[a.g + 1];
  for (std::size_t f = 0; f < mesh.triangles.size(); ++f) start[f + 1] += start[f];
  std::vector<std::pair<std::uint32_t, bool>> links(start.back());
  std::vector<std::uint32_t> fill(start.begin(), start.end() - 1);
  for (const Adjacency& a : adj) links[fill[a.f]++] = {a.g, a.agree}, links[fill[a.g]++] = {a.f, a.agree};
  std::vector<char> flipped(mesh.triangles.size(), 0), seen(mesh.triangles.size(), 0);
  std::queue<std::uint32_t> queue;
  for (std::uint32_t s = 0; s < mesh.triangles.size(); ++s) {
    if (seen[s]) continue;
    seen[s] = 1;
    queue.push(s);
    while (!queue.empty()) {
      const std::uint32_t f = queue.front();
      queue.pop();
      for (std::uint32_t i = start[f]; i < start[f + 1]; ++i) {
        const auto [g, agree] = links[i];
        if (seen[g]) continue;
        seen[g] = 1;
        flipped[g] = static_cast<char>(flipped[f] != !agree);
        queue.push(g);
      }
    }
  }
  const std::vector<VolumeSums> sums = volumes(mesh, piece, pieces, &flipped);
  std::size_t count = 0;
  for (std::size_t f = 0; f < mesh.triangles.size(); ++f) {
    const bool inward = sums[piece[f]].determined() && sums[piece[f]].volume() < 0.0;
    if ((flipped[f] != 0) != inward) {
      std::swap(mesh.triangles[f][1], mesh.triangles[f][2]);
      ++count;
    }
  }
  return count;
}

std::string describeOrientation(const OrientationReport& r) {
  switch (r.orientation) {
    case SurfaceOrientation::Outward: return "outward";
    case SurfaceOrientation::InsideOut: return "inside-out (every face wound the wrong way)";
    case SurfaceOrientation::Undetermined: return "undetermined (no piece encloses a volume)";
    case SurfaceOrientation::Mixed: break;
  }
  std::string text = "mixed: " + std::to_string(r.outwardPieces) + " piece" + (r.outwardPieces == 1 ? "" : "s") +
                     " outward, " + std::to_string(r.insideOutPieces) + " inside-out";
  if (r.mixedPieces > 0)
    text += ", " + std::to_string(r.mixedPieces) + " wound inconsistently (" + std::to_string(r.disagreeingEdges) +
            " edges whose faces disagree)";
  return text;
}

}  // namespace posemls
