// Orientation: two-face edges from per-vertex buckets, pieces by a union-find the threads
// share, signed volumes per piece from its area centroid, and the walk that makes a piece agree.

#include "posemls/mesh/mesh_orientation.h"
#include "posemls/base/enum_names.h"
#include "posemls/mesh/weld.h"

#include <omp.h>
#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <memory>
#include <unordered_set>
#include <numeric>
#include <queue>

#include "mesh/concurrent_disjoint_sets.h"
#include "posemls/base/errors.h"

namespace posemls {
namespace {

/// A thread's own accumulator, alone on its cache line (side by side, the threads' writes
/// would fight over the line).
template <class T>
struct alignas(64) OwnLine {
  T value;
};

/// Faces f and g meet along an edge of exactly two faces; `agree` when they run opposite
/// ways along it (the consistent case).
struct Adjacency {
  std::uint32_t f, g;
  bool agree;
};

/// Every directed edge, bucketed under its lower vertex (CSR): an entry holds the higher
/// vertex, and the face with its direction in the top bit (set when the edge runs from the
/// lower vertex to the higher).
struct EdgeBuckets {
  static constexpr std::uint32_t kForward = 1u << 31;
  struct Entry {
    std::uint32_t other, faceAndForward;
  };
  std::vector<std::uint32_t> start;
  std::unique_ptr<Entry[]> entries;
};

/// Throws naming the first triangle that indexes past the positions.
void checkIndices(const Mesh& mesh) {
  const std::size_t n = mesh.positions.size();
  for (std::size_t f = 0; f < mesh.triangles.size(); ++f)
    for (const std::uint32_t v : mesh.triangles[f])
      if (v >= n)
        throw Error("mesh orientation: triangle " + std::to_string(f) + " uses vertex " + std::to_string(v) + ", the mesh has " +
                    std::to_string(n));
}

/// A counting sort of the directed edges by lower vertex: each thread counts and then files
/// the edges of its own range of faces, its entries in a bucket after those of the threads
/// before it, so a bucket lists its edges in face order.
EdgeBuckets bucketEdges(const Mesh& mesh) {
  const std::size_t n = mesh.positions.size(), faces = mesh.triangles.size();
  if (faces >= (std::size_t(1) << 31)) throw Error("mesh orientation: more than 2^31 triangles");
  EdgeBuckets buckets;
  std::vector<std::uint32_t>& start = buckets.start;
  start.resize(n + 1);
  const std::size_t maxThreads = std::size_t(omp_get_max_threads());
  std::vector<std::vector<std::uint32_t>> cursor(maxThreads);  // per thread and vertex: a count, then where to file
  std::vector<std::uint32_t> rangeTotal(maxThreads + 1, 0);
  bool badIndex = false;
#pragma omp parallel if (faces > 100000) reduction(|| : badIndex)
  {
    const std::size_t threads = std::size_t(omp_get_num_threads()), me = std::size_t(omp_get_thread_num());
    const std::uint32_t first = std::uint32_t(faces * me / threads), last = std::uint32_t(faces * (me + 1) / threads);
    std::vector<std::uint32_t>& mine = cursor[me];
    mine.assign(n, 0);
    for (std::uint32_t f = first; f < last; ++f) {
      const Triangle& t = mesh.triangles[f];
      badIndex = badIndex || t[0] >= n || t[1] >= n || t[2] >= n;
      if (badIndex) break;
      for (int k = 0; k < 3; ++k)
        if (t[k] != t[(k + 1) % 3]) ++mine[std::min(t[k], t[(k + 1) % 3])];
    }
#pragma omp barrier
    // Prefix sums over (vertex, thread), each thread taking a range of vertices: its total
    // first, then, once the ranges' offsets are known, its cursors.
    const std::size_t lo = n * me / threads, hi = n * (me + 1) / threads;
    std::uint32_t total = 0;
    for (std::size_t v = lo; v < hi; ++v)
      for (std::size_t t = 0; t < threads; ++t) total += cursor[t][v];
    rangeTotal[me + 1] = total;
#pragma omp barrier
#pragma omp single
    {
      for (std::size_t t = 0; t < threads; ++t) rangeTotal[t + 1] += rangeTotal[t];
      start[n] = rangeTotal[threads];
      buckets.entries.reset(new EdgeBuckets::Entry[start[n]]);  // uninitialised: every slot is written below
    }
    std::uint32_t at = rangeTotal[me];
    for (std::size_t v = lo; v < hi; ++v) {
      start[v] = at;
      for (std::size_t t = 0; t < threads; ++t) {
        const std::uint32_t count = cursor[t][v];
        cursor[t][v] = at;
        at += count;
      }
    }
#pragma omp barrier
    if (!badIndex) {
      EdgeBuckets::Entry* entries = buckets.entries.get();
      for (std::uint32_t f = first; f < last; ++f) {
        const Triangle& t = mesh.triangles[f];
        for (int k = 0; k < 3; ++k) {
          const std::uint32_t a = t[k], b = t[(k + 1) % 3];
          if (a != b) entries[mine[std::min(a, b)]++] = {std::max(a, b), f | (a < b ? EdgeBuckets::kForward : 0u)};
        }
      }
    }
  }
  if (badIndex) checkIndices(mesh);
  return buckets;
}

/// Calls visit(f, g, agree) for the two-face edges of one big bucket (a hub vertex, a fan's
/// centre, where a quadratic scan would take minutes), by sorting its entries by their other
/// vertex; in the order and with the faces the quadratic scan gives.
template <class Visit>
void pairSorted(const EdgeBuckets::Entry* first, std::size_t count, std::vector<std::uint32_t>& order, Visit&& visit) {
  constexpr std::uint32_t kForward = EdgeBuckets::kForward;
  order.resize(count);
  std::iota(order.begin(), order.end(), 0u);
  std::sort(order.begin(), order.end(), [&](std::uint32_t x, std::uint32_t y) {
    return first[x].other != first[y].other ? first[x].other < first[y].other : x < y;
  });
  std::vector<std::pair<std::uint32_t, std::uint32_t>> pairs;  // (earlier, later) entries
  for (std::size_t i = 0; i < count;) {
    std::size_t end = i + 1;
    while (end < count && first[order[end]].other == first[order[i]].other) ++end;
    if (end - i == 2) pairs.emplace_back(order[i], order[i + 1]);
    i = end;
  }
  std::sort(pairs.begin(), pairs.end());
  for (const auto& [i, j] : pairs) {
    const std::uint32_t f = first[i].faceAndForward & ~kForward, g = first[j].faceAndForward & ~kForward;
    if (f != g) visit(f, g, ((first[i].faceAndForward ^ first[j].faceAndForward) & kForward) != 0);
  }
}

/// Calls visit(thread, adjacency) for every two-face edge, each thread taking a contiguous
/// range of buckets (its calls come in the same order every run), and ahead(face) for the
/// faces two buckets on, for the visitor to prefetch what it will touch. Pairing within a
/// bucket (a handful of entries) is a quadratic scan: it beats sorting them.
template <class Visit, class Ahead>
void forEachAdjacency(const EdgeBuckets& buckets, Visit&& visit, Ahead&& ahead) {
  constexpr std::uint32_t kForward = EdgeBuckets::kForward;
  constexpr std::ptrdiff_t kQuadratic = 64;
  const std::int64_t n = std::int64_t(buckets.start.size()) - 1;
#pragma omp parallel
  {
    const std::size_t me = std::size_t(omp_get_thread_num());
    std::vector<std::uint32_t> order;  // a big bucket's entries, sorted
#pragma omp for schedule(static) nowait
    for (std::int64_t v = 0; v < n; ++v) {
      if (v + 2 < n)
        for (std::uint32_t e = buckets.start[std::size_t(v) + 2]; e < buckets.start[std::size_t(v) + 3]; ++e)
          ahead(buckets.entries[e].faceAndForward & ~kForward);
      const EdgeBuckets::Entry* first = buckets.entries.get() + buckets.start[std::size_t(v)];
      const EdgeBuckets::Entry* last = buckets.entries.get() + buckets.start[std::size_t(v) + 1];
      if (last - first > kQuadratic) {
        pairSorted(first, std::size_t(last - first), order, [&](std::uint32_t f, std::uint32_t g, bool agree) {
          visit(me, Adjacency{f, g, agree});
        });
        continue;
      }
      for (const EdgeBuckets::Entry* i = first; i != last; ++i) {
        // Count the entries with the same other vertex; pair when exactly two.
        const EdgeBuckets::Entry* partner = nullptr;
        int same = 1;
        bool earlier = false;
        for (const EdgeBuckets::Entry* j = first; j != last; ++j) {
          if (j == i || j->other != i->other) continue;
          if (j < i) earlier = true;
          partner = j;
          ++same;
        }
        if (earlier || same != 2) continue;  // reported once, from the first of the two
        const std::uint32_t f = i->faceAndForward & ~kForward, g = partner->faceAndForward & ~kForward;
        if (f != g) visit(me, Adjacency{f, g, (i->faceAndForward & kForward) != (partner->faceAndForward & kForward)});
      }
    }
  }
}

/// Pieces: faces joined through two-face edges.
struct Pieces {
  std::vector<std::uint32_t> ofFace;  ///< numbered largest first (ties: by first face)
  std::vector<std::size_t> faces;     ///< per piece
  std::size_t count() const { return faces.size(); }
};

/// Labels the sets (a set's root is its first face) in the order of their first face,
/// then renumbers them largest first.
Pieces labelPieces(const mesh_detail::ConcurrentDisjointSets& sets, std::size_t faceCount) {
  Pieces pieces;
  pieces.ofFace.resize(faceCount);
  std::uint32_t* piece = pieces.ofFace.data();
#pragma omp parallel for schedule(static) if (faceCount > 100000)
  for (std::int64_t f = 0; f < std::int64_t(faceCount); ++f) piece[f] = sets.find(std::uint32_t(f));
  // piece[] holds roots; a root precedes its members, so one pass turns roots into labels.
  std::vector<std::size_t>& count = pieces.faces;
  for (std::uint32_t f = 0; f < faceCount; ++f) {
    const std::uint32_t root = piece[f];
    const std::uint32_t label = root == f ? std::uint32_t(count.size()) : piece[root];
    if (root == f) count.push_back(0);
    ++count[piece[f] = label];
  }
  const std::size_t n = count.size();
  std::vector<std::uint32_t> order(n), number(n);
  std::iota(order.begin(), order.end(), 0u);
  std::stable_sort(order.begin(), order.end(), [&](std::uint32_t x, std::uint32_t y) { return count[x] > count[y]; });
  for (std::uint32_t i = 0; i < n; ++i) number[order[i]] = i;
  bool identity = true;
  for (std::uint32_t i = 0; i < n && identity; ++i) identity = number[i] == i;
  if (!identity) {
    for (std::size_t f = 0; f < faceCount; ++f) piece[f] = number[piece[f]];
    std::vector<std::size_t> sorted(n);
    for (std::uint32_t i = 0; i < n; ++i) sorted[number[i]] = count[i];
    count = std::move(sorted);
  }
  return pieces;
}

/// Per piece: the volume from its area centroid, V_c = V_0 - c . S / 3 with S the sum of
/// the area vectors, accumulated about the mesh's box centre for precision far from the origin.
struct VolumeSums {
  double v0 = 0, area = 0;
  Eigen::Vector3d areaVector = Eigen::Vector3d::Zero(), centroid = Eigen::Vector3d::Zero();
  void add(const Eigen::Vector3d& a, const Eigen::Vector3d& b, const Eigen::Vector3d& c, bool flipped) {
    const Eigen::Vector3d cross = (b - a).cross(c - a);  // about the box centre: small numbers
    const double sign = flipped ? -1.0 : 1.0;
    v0 += sign * a.dot(cross) / 6.0;  // a . (b x c), from the edges: better conditioned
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

std::vector<VolumeSums> volumes(const Mesh& mesh, const Pieces& pieces, const std::vector<char>* flipped) {
  const Eigen::Vector3d centre = boundingBox(mesh.positions).center().cast<double>();
  const std::size_t n = pieces.count();
  // Per-thread sums when the pieces are few (a character: a handful), else one pass.
  const bool parallel = n <= 4096 && mesh.triangles.size() > 100000;
  std::vector<std::vector<VolumeSums>> perThread(parallel ? std::size_t(omp_get_max_threads()) : 1, std::vector<VolumeSums>(n));
#pragma omp parallel if (parallel)
  {
    std::vector<VolumeSums>& sums = perThread[std::size_t(omp_get_thread_num())];
    // Faces of a piece mostly come in runs: sum a run in registers, store it when it ends.
    VolumeSums run;
    std::uint32_t runPiece = ~0u;
#pragma omp for schedule(static)
    for (std::int64_t f = 0; f < std::int64_t(mesh.triangles.size()); ++f) {
      const std::uint32_t piece = pieces.ofFace[std::size_t(f)];
      if (piece != runPiece) {
        if (runPiece != ~0u) sums[runPiece].merge(run);
        run = VolumeSums{}, runPiece = piece;
      }
      const Triangle& t = mesh.triangles[std::size_t(f)];
      run.add(mesh.positions[t[0]].cast<double>() - centre, mesh.positions[t[1]].cast<double>() - centre,
              mesh.positions[t[2]].cast<double>() - centre, flipped && (*flipped)[std::size_t(f)]);
    }
    if (runPiece != ~0u) sums[runPiece].merge(run);
  }
  std::vector<VolumeSums> sums = std::move(perThread[0]);
  for (std::size_t t = 1; t < perThread.size(); ++t)
    for (std::size_t i = 0; i < n; ++i) sums[i].merge(perThread[t][i]);
  return sums;
}

}  // namespace

namespace {
constexpr EnumName<SurfaceOrientation> kOrientationNames[] = {{SurfaceOrientation::Undetermined, "undetermined"},
                                                              {SurfaceOrientation::Outward, "outward"},
                                                              {SurfaceOrientation::InsideOut, "inside-out"},
                                                              {SurfaceOrientation::Mixed, "mixed"}};
}  // namespace

const char* orientationName(SurfaceOrientation orientation) { return enumName(kOrientationNames, orientation); }

OrientationReport analyzeOrientation(const Mesh& mesh) {
  Mesh storage;
  return analyzeWeldedOrientation(weldedTopology(mesh, findCoincidentVertices(mesh), storage));
}

OrientationReport analyzeWeldedOrientation(const Mesh& mesh) {
  OrientationReport report;
  const EdgeBuckets buckets = bucketEdges(mesh);
  // Unite across each two-face edge as it is found (no list of them); keep only the few
  // faces whose edge disagrees.
  mesh_detail::ConcurrentDisjointSets sets(mesh.triangles.size());
  std::vector<OwnLine<std::vector<std::uint32_t>>> disagreeing(static_cast<std::size_t>(omp_get_max_threads()));
  forEachAdjacency(
      buckets,
      [&](std::size_t thread, const Adjacency& a) {
        sets.unite(a.f, a.g);
        if (!a.agree) disagreeing[thread].value.push_back(a.f);
      },
      [&](std::uint32_t f) { sets.prefetch(f); });
  const Pieces pieces = labelPieces(sets, mesh.triangles.size());
  const std::vector<VolumeSums> sums = volumes(mesh, pieces, nullptr);
  report.pieces.resize(pieces.count());
  for (std::size_t i = 0; i < pieces.count(); ++i) report.pieces[i].faces = pieces.faces[i];
  for (const auto& faces : disagreeing)
    for (const std::uint32_t f : faces.value) ++report.pieces[pieces.ofFace[f]].disagreeingEdges, ++report.disagreeingEdges;
  for (std::size_t i = 0; i < pieces.count(); ++i) {
    PieceOrientation& p = report.pieces[i];
    p.signedVolume = sums[i].volume();
    if (p.disagreeingEdges > 0) p.orientation = SurfaceOrientation::Mixed, ++report.mixedPieces;
    else if (!sums[i].determined())
      p.orientation = SurfaceOrientation::Undetermined, ++report.flatPieces;
    else if (p.signedVolume > 0)
      p.orientation = SurfaceOrientation::Outward, ++report.outwardPieces;
    else
      p.orientation = SurfaceOrientation::InsideOut, ++report.insideOutPieces;
  }
  if (report.mixedPieces > 0 || (report.outwardPieces > 0 && report.insideOutPieces > 0))
    report.orientation = SurfaceOrientation::Mixed;
  else if (report.outwardPieces > 0)
    report.orientation = SurfaceOrientation::Outward;
  else if (report.insideOutPieces > 0)
    report.orientation = SurfaceOrientation::InsideOut;
  return report;
}

void flipWinding(Mesh& mesh) {
  for (Triangle& t : mesh.triangles) std::swap(t[1], t[2]);
}

namespace {

// A face welding collapsed has no area and no welded edge: it is wound as its neighbours
// over the file's own edges are (a shared edge runs the other way in each, after their
// turns), or left as it is without one.
void windCollapsedFaces(const Mesh& mesh, std::vector<char>& turn, char undecided) {
  const auto key = [](std::uint32_t a, std::uint32_t b) { return (std::uint64_t{a} << 32) | b; };
  std::vector<char> near(mesh.positions.size(), 0);
  for (std::size_t f = 0; f < turn.size(); ++f)
    if (turn[f] == undecided)
      for (std::uint32_t v : mesh.triangles[f]) near[v] = 1;
  std::unordered_set<std::uint64_t> directed;  // the decided faces' edges near them, as they will run
  for (std::size_t f = 0; f < turn.size(); ++f) {
    const Triangle& t = mesh.triangles[f];
    if (turn[f] == undecided || !(near[t[0]] || near[t[1]] || near[t[2]])) continue;
    const Triangle w = turn[f] ? Triangle{t[0], t[2], t[1]} : t;
    for (std::size_t k = 0; k < 3; ++k) directed.insert(key(w[k], w[(k + 1) % 3]));
  }
  for (std::size_t f = 0; f < turn.size(); ++f) {
    if (turn[f] != undecided) continue;
    const Triangle& t = mesh.triangles[f];
    turn[f] = 0;
    for (std::size_t k = 0; k < 3; ++k) {
      const std::uint32_t a = t[k], b = t[(k + 1) % 3];
      if (a == b) continue;
      if (directed.count(key(a, b))) {  // runs as its neighbour's: the wrong way
        turn[f] = 1;
        break;
      }
      if (directed.count(key(b, a))) break;
    }
  }
}

}  // namespace

std::size_t orientOutward(Mesh& fileMesh) {
  Mesh storage;
  std::vector<std::uint32_t> fileFaces;
  const Weld weld = findCoincidentVertices(fileMesh);
  const Mesh& mesh = weldedTopology(fileMesh, weld, storage, &fileFaces);
  const EdgeBuckets buckets = bucketEdges(mesh);
  mesh_detail::ConcurrentDisjointSets sets(mesh.triangles.size());
  std::vector<OwnLine<std::vector<Adjacency>>> adjacencies(static_cast<std::size_t>(omp_get_max_threads()));
  forEachAdjacency(
      buckets,
      [&](std::size_t thread, const Adjacency& a) {
        sets.unite(a.f, a.g);
        adjacencies[thread].value.push_back(a);
      },
      [](std::uint32_t) {});
  const Pieces pieces = labelPieces(sets, mesh.triangles.size());
  // Walk each piece breadth first from its first face, flipping a neighbour that disagrees
  // with the face it is reached from.
  std::vector<std::uint32_t> start(mesh.triangles.size() + 1, 0);
  for (const auto& list : adjacencies)
    for (const Adjacency& a : list.value) ++start[a.f + 1], ++start[a.g + 1];
  for (std::size_t f = 0; f < mesh.triangles.size(); ++f) start[f + 1] += start[f];
  std::vector<std::pair<std::uint32_t, bool>> links(start.back());
  std::vector<std::uint32_t> fill(start.begin(), start.end() - 1);
  for (const auto& list : adjacencies)
    for (const Adjacency& a : list.value) links[fill[a.f]++] = {a.g, a.agree}, links[fill[a.g]++] = {a.f, a.agree};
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
  const std::vector<VolumeSums> sums = volumes(mesh, pieces, &flipped);
  std::vector<char> inward(pieces.count());
  for (std::size_t i = 0; i < pieces.count(); ++i) inward[i] = sums[i].determined() && sums[i].volume() < 0.0;
  // Per file face: turn it or not (2: not decided, a face welding collapsed).
  constexpr char kUndecided = 2;
  std::vector<char> turn(fileMesh.triangles.size(), fileFaces.empty() ? 0 : kUndecided);
  for (std::size_t f = 0; f < mesh.triangles.size(); ++f)
    turn[fileFaces.empty() ? f : fileFaces[f]] = char((flipped[f] != 0) != (inward[pieces.ofFace[f]] != 0));
  if (!fileFaces.empty()) windCollapsedFaces(fileMesh, turn, kUndecided);
  std::size_t count = 0;
  for (std::size_t f = 0; f < turn.size(); ++f) {
    if (turn[f]) {
      std::swap(fileMesh.triangles[f][1], fileMesh.triangles[f][2]);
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
  std::string text = "mixed: " + std::to_string(r.outwardPieces) + " piece" + (r.outwardPieces == 1 ? "" : "s") + " outward, " +
                     std::to_string(r.insideOutPieces) + " inside-out";
  if (r.mixedPieces > 0)
    text += ", " + std::to_string(r.mixedPieces) + " wound inconsistently (" + std::to_string(r.disagreeingEdges) +
            " edges whose faces disagree)";
  return text;
}

}  // namespace posemls
