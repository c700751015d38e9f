// Orientation: two-face edges from per-vertex buckets, pieces by union-find over them,
// signed volumes per piece from its area centroid, and the walk that makes a piece agree.

#include "posemls/mesh/mesh_orientation.h"

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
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
/// and sorting the short buckets.
std::vector<Adjacency> adjacencies(const Mesh& mesh) {
  const std::size_t n = mesh.positions.size();
  for (std::size_t f = 0; f < mesh.triangles.size(); ++f)
    for (const std::uint32_t v : mesh.triangles[f])
      if (v >= n)
        throw Error("mesh orientation: triangle " + std::to_string(f) + " uses vertex " + std::to_string(v) +
                    ", the mesh has " + std::to_string(n));
  std::vector<std::uint32_t> start(n + 1, 0);
  for (const Triangle& t : mesh.triangles)
    for (int k = 0; k < 3; ++k) {
      const std::uint32_t a = t[k], b = t[(k + 1) % 3];
      if (a != b) ++start[std::min(a, b) + 1];
    }
  for (std::size_t v = 0; v < n; ++v) start[v + 1] += start[v];
  struct Entry {
    std::uint32_t other, face;
    bool forward;  // runs from the lower vertex to the higher
  };
  std::vector<Entry> entries(start[n]);
  std::vector<std::uint32_t> fill(start.begin(), start.end() - 1);
  for (std::uint32_t f = 0; f < mesh.triangles.size(); ++f) {
    const Triangle& t = mesh.triangles[f];
    for (int k = 0; k < 3; ++k) {
      const std::uint32_t a = t[k], b = t[(k + 1) % 3];
      if (a == b) continue;
      entries[fill[std::min(a, b)]++] = {std::max(a, b), f, a < b};
    }
  }
  std::vector<Adjacency> result;
  result.reserve(entries.size() / 2);
  for (std::size_t v = 0; v < n; ++v) {
    const auto first = entries.begin() + start[v], last = entries.begin() + start[v + 1];
    std::sort(first, last, [](const Entry& x, const Entry& y) { return x.other < y.other; });
    for (auto i = first; i != last;) {
      auto j = i + 1;
      while (j != last && j->other == i->other) ++j;
      if (j - i == 2 && i->face != (i + 1)->face) result.push_back({i->face, (i + 1)->face, i->forward != (i + 1)->forward});
      i = j;
    }
  }
  return result;
}

/// Per piece: the volume from its area centroid, V_c = V_0 - c . S / 3 with S the sum of
/// the area vectors, accumulated about the mesh's box centre for precision far from the origin.
struct VolumeSums {
  double v0 = 0, area = 0;
  Eigen::Vector3d areaVector = Eigen::Vector3d::Zero(), centroid = Eigen::Vector3d::Zero();
  void add(const Eigen::Vector3d& a, const Eigen::Vector3d& b, const Eigen::Vector3d& c, bool flipped) {
    const Eigen::Vector3d cross = (b - a).cross(c - a);
    const double sign = flipped ? -1.0 : 1.0;
    v0 += sign * a.dot(b.cross(c)) / 6.0;
    areaVector += sign * 0.5 * cross;
    const double faceArea = 0.5 * cross.norm();
    area += faceArea;
    centroid += faceArea * (a + b + c) / 3.0;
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
  DisjointSets sets(mesh.triangles.size());
  for (const Adjacency& a : adj) sets.unite(a.f, a.g);
  std::vector<std::uint32_t> root(mesh.triangles.size()), count(mesh.triangles.size(), 0);
  for (std::uint32_t f = 0; f < mesh.triangles.size(); ++f) ++count[root[f] = sets.find(f)];
  std::vector<std::uint32_t> roots;
  for (std::uint32_t f = 0; f < mesh.triangles.size(); ++f)
    if (root[f] == f) roots.push_back(f);
  std::stable_sort(roots.begin(), roots.end(), [&](std::uint32_t a, std::uint32_t b) { return count[a] > count[b]; });
  std::vector<std::uint32_t> number(mesh.triangles.size(), 0);
  for (std::uint32_t i = 0; i < roots.size(); ++i) number[roots[i]] = i;
  for (auto& r : root) r = number[r];
  pieces = roots.size();
  return root;
}

std::vector<VolumeSums> volumes(const Mesh& mesh, const std::vector<std::uint32_t>& piece, std::size_t pieces,
                                const std::vector<char>* flipped) {
  const Eigen::Vector3d centre = boundingBox(mesh.positions).center().cast<double>();
  std::vector<VolumeSums> sums(pieces);
  for (std::size_t f = 0; f < mesh.triangles.size(); ++f) {
    const Triangle& t = mesh.triangles[f];
    sums[piece[f]].add(mesh.positions[t[0]].cast<double>() - centre, mesh.positions[t[1]].cast<double>() - centre,
                       mesh.positions[t[2]].cast<double>() - centre, flipped && (*flipped)[f]);
  }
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
