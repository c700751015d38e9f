#include "posemls/mesh/decimate.h"

#include <OpenMesh/Core/Mesh/TriMesh_ArrayKernelT.hh>
#include <OpenMesh/Tools/Decimater/DecimaterT.hh>
#include <OpenMesh/Tools/Decimater/McDecimaterT.hh>
#include <OpenMesh/Tools/Decimater/ModNormalFlippingT.hh>
#include <OpenMesh/Tools/Decimater/ModQuadricT.hh>
#include <OpenMesh/Tools/Decimater/Observer.hh>
#include <algorithm>
#include <limits>
#include <numeric>
#include <span>
#include <string>
#include <type_traits>

#include "mesh/spatial_order.h"

namespace posemls {

namespace {

using ProxyMesh = OpenMesh::TriMesh_ArrayKernelT<>;

// The collapses of every decimater of one decimateMesh() call, as one progress fraction.
struct CollapseCount {
  const ProgressCallback& progress;
  std::size_t planned = 1;  ///< in all (an estimate while pieces are simplified)
  std::size_t done = 0;     ///< by the decimaters that have finished
};

// Reports a decimater's steps as progress and stops it when the callback asks to.
class ProgressObserver : public OpenMesh::Decimater::Observer {
 public:
  ProgressObserver(const CollapseCount& count, std::size_t collapses)
      : Observer(std::max<std::size_t>(1, collapses / 100)), count_(count) {}
  void notify(std::size_t step) override {
    const double fraction = double(count_.done + step) / double(std::max<std::size_t>(1, count_.planned));
    if (count_.progress && !count_.progress(0.1 + 0.85 * std::min(fraction, 1.0))) cancelled_ = true;
  }
  bool abort() const override { return cancelled_; }
  bool cancelled() const { return cancelled_; }

 private:
  const CollapseCount& count_;
  bool cancelled_ = false;
};

constexpr double kMaxNormalTurnDegrees = 30.0;

// Runs one OpenMesh decimater with quadric errors for `collapses` collapses; returns how
// many it made. Throws Cancelled if the progress callback asked to stop.
template <class Decimater>
std::size_t runDecimater(ProxyMesh& mesh, std::size_t collapses, CollapseCount& count) {
  ProgressObserver observer(count, collapses);
  Decimater decimater(mesh);
  typename OpenMesh::Decimater::ModQuadricT<ProxyMesh>::Handle quadric;
  decimater.add(quadric);
  decimater.module(quadric).unset_max_err();
  // Quadrics alone fold thin parts over (12% of the triangles of the 692k armadillo's
  // 10k proxy faced away from the surface, its vertices' normals then reversed: dark
  // specks): no collapse may turn a face by more than this.
  typename OpenMesh::Decimater::ModNormalFlippingT<ProxyMesh>::Handle flipping;
  decimater.add(flipping);
  decimater.module(flipping).set_max_normal_deviation(kMaxNormalTurnDegrees);
  decimater.initialize();
  if constexpr (std::is_same_v<Decimater, OpenMesh::Decimater::McDecimaterT<ProxyMesh>>) decimater.set_samples(8);
  decimater.set_observer(&observer);
  const std::size_t done = decimater.decimate(collapses);
  decimater.set_observer(nullptr);
  if (observer.cancelled()) throw Cancelled();
  count.done += done;
  return done;
}

/// Simplifies the surface of `triangles` (over the rest vertices) until about
/// `keepUnlocked` vertices are left beside those it must keep: the vertices `seam` marks
/// (shared with other pieces; empty: none) and their neighbours. Returns the surviving
/// triangles, again over the rest vertices.
std::vector<Triangle> simplify(const Mesh& rest, std::span<const Triangle> triangles, const std::vector<char>& seam,
                               std::size_t keepUnlocked, CollapseCount& count) {
  ProxyMesh mesh;
  // Kept for the whole function (each decimater requests and releases its own): the
  // garbage collection, the locks and the face walk below need them.
  mesh.request_vertex_status();
  mesh.request_edge_status();
  mesh.request_face_status();
  mesh.request_face_normals();  // for ModNormalFlippingT, which would compute them and say so on stderr
  OpenMesh::VPropHandleT<std::uint32_t> source;
  mesh.add_property(source);
  constexpr std::uint32_t kAbsent = std::numeric_limits<std::uint32_t>::max();
  std::vector<std::uint32_t> local(rest.positions.size(), kAbsent);
  std::size_t vertexCount = 0;
  for (const Triangle& t : triangles)
    for (std::uint32_t v : t)
      if (local[v] == kAbsent) local[v] = std::uint32_t(vertexCount++);
  // Sized up front: growing the arrays while adding would hold up to twice their size.
  mesh.reserve(vertexCount, 3 * triangles.size() / 2 + 16, triangles.size());
  std::vector<OpenMesh::VertexHandle> handles(vertexCount);
  for (std::size_t v = 0; v < local.size(); ++v) {
    if (local[v] == kAbsent) continue;
    const Eigen::Vector3f& p = rest.positions[v];
    OpenMesh::VertexHandle& handle = handles[local[v]];
    handle = mesh.add_vertex(ProxyMesh::Point(p.x(), p.y(), p.z()));
    mesh.property(source, handle) = std::uint32_t(v);
  }
  // A face the half-edge structure cannot take (a non-manifold edge) is left out of the
  // proxy: it only draws while interacting. OpenMesh says so on its error stream.
  for (const Triangle& t : triangles) {
    if (t[0] == t[1] || t[1] == t[2] || t[2] == t[0]) continue;
    mesh.add_face(handles[local[t[0]]], handles[local[t[1]]], handles[local[t[2]]]);
  }
  mesh.update_face_normals();
  std::vector<std::uint32_t>().swap(local);
  std::vector<OpenMesh::VertexHandle>().swap(handles);
  // The seam's vertices stay, and so do their neighbours: were one removed, its
  // collapse could join two seam vertices by an edge that the piece across the seam
  // makes as well, an edge of four triangles in the union.
  std::size_t lockedCount = 0;
  if (!seam.empty()) {
    const auto lock = [&](OpenMesh::VertexHandle v) {
      if (mesh.status(v).locked()) return;
      mesh.status(v).set_locked(true);
      ++lockedCount;
    };
    for (auto v : mesh.vertices()) {
      if (!seam[mesh.property(source, v)]) continue;
      lock(v);
      for (auto neighbour : v.vertices()) lock(neighbour);
    }
  }
  const std::size_t targetVertices = lockedCount + keepUnlocked;

  const std::size_t current = mesh.n_vertices();
  if (targetVertices < current) {
    // Multiple choice first (the best of a few random collapses each step, Wu and
    // Kobbelt 2002): 3-4x faster than the priority queue, much the same quadric error.
    // It gives up where few random collapses are legal; the queue takes it the rest.
    const std::size_t collapses = current - targetVertices;
    const std::size_t done = runDecimater<OpenMesh::Decimater::McDecimaterT<ProxyMesh>>(mesh, collapses, count);
    if (done + targetVertices / 20 < collapses) {
      mesh.garbage_collection();  // the queue walks every edge: drop the collapsed ones first
      runDecimater<OpenMesh::Decimater::DecimaterT<ProxyMesh>>(mesh, collapses - done, count);
    }
    mesh.garbage_collection();
  }
  std::vector<Triangle> out;
  out.reserve(mesh.n_faces());
  for (auto f : mesh.faces()) {
    Triangle t{};
    int corner = 0;
    for (auto v : f.vertices()) t[std::size_t(corner++)] = mesh.property(source, v);
    out.push_back(t);
  }
  return out;
}

/// The proxy over the rest vertices its triangles use, numbered in rest order.
DecimatedMesh gather(const Mesh& rest, std::vector<Triangle> triangles) {
  constexpr std::uint32_t kAbsent = std::numeric_limits<std::uint32_t>::max();
  std::vector<std::uint32_t> local(rest.positions.size(), kAbsent);
  for (const Triangle& t : triangles)
    for (std::uint32_t v : t) local[v] = 0;
  DecimatedMesh out;
  for (std::size_t v = 0; v < local.size(); ++v) {
    if (local[v] == kAbsent) continue;
    local[v] = std::uint32_t(out.sourceVertex.size());
    out.sourceVertex.push_back(std::uint32_t(v));
    out.mesh.positions.push_back(rest.positions[v]);
  }
  for (Triangle& t : triangles)
    for (std::uint32_t& v : t) v = local[v];
  out.mesh.triangles = std::move(triangles);
  return out;
}

}  // namespace

DecimatedMesh decimateMesh(const Mesh& rest, std::size_t targetVertices, const ProgressCallback& progress,
                           std::size_t pieceVertices) {
  if (rest.triangles.empty()) throw Error("display proxy: the mesh has no triangles to simplify");
  if (targetVertices < 4) throw Error("display proxy: a target of " + std::to_string(targetVertices) + " vertices is too few");
  for (const Triangle& t : rest.triangles) {
    for (std::uint32_t v : t) {
      if (v >= rest.positions.size()) {
        throw Error("display proxy: a triangle names vertex " + std::to_string(v) + " of " +
                    std::to_string(rest.positions.size()));
      }
    }
  }
  std::vector<char> used(rest.positions.size(), 0);
  for (const Triangle& t : rest.triangles)
    for (std::uint32_t v : t) used[v] = 1;
  const std::size_t usedCount = std::size_t(std::count(used.begin(), used.end(), char(1)));
  std::vector<char>().swap(used);
  CollapseCount count{progress, usedCount > targetVertices ? usedCount - targetVertices : 1};
  reportProgress(progress, 0.1);

  const std::size_t pieces = std::max<std::size_t>(1, (usedCount + pieceVertices - 1) / std::max<std::size_t>(pieceVertices, 1));
  if (pieces == 1 || usedCount <= 2 * targetVertices) {
    DecimatedMesh out = gather(rest, simplify(rest, rest.triangles, {}, targetVertices, count));
    reportProgress(progress, 1.0);
    return out;
  }

  // A big mesh is simplified in pieces, so that OpenMesh's half-edge mesh and quadrics
  // (about 250 bytes a vertex) exist for one piece at a time: at 2.8M vertices one
  // piece is 700 MB less at the peak than the whole. The pieces are runs of triangles
  // along a space-filling curve; a vertex two pieces share stays until every piece is
  // done, so they still meet, and one last pass over the (small) union removes the seams.
  std::vector<std::uint32_t> order;
  {
    std::vector<Eigen::Vector3f> centroids(rest.triangles.size());
    for (std::size_t f = 0; f < centroids.size(); ++f) {
      const Triangle& t = rest.triangles[f];
      centroids[f] = (rest.positions[t[0]] + rest.positions[t[1]] + rest.positions[t[2]]) / 3.0f;
    }
    order = mesh_detail::spatialOrder(centroids);
  }
  const auto pieceOf = [&](std::size_t rank) { return std::uint32_t(rank * pieces / order.size()); };
  constexpr std::uint32_t kNone = std::numeric_limits<std::uint32_t>::max();
  std::vector<std::uint32_t> owner(rest.positions.size(), kNone);
  std::vector<char> seam(rest.positions.size(), 0);
  for (std::size_t rank = 0; rank < order.size(); ++rank) {
    const std::uint32_t piece = pieceOf(rank);
    for (std::uint32_t v : rest.triangles[order[rank]]) {
      if (owner[v] == kNone) owner[v] = piece;
      else if (owner[v] != piece)
        seam[v] = 1;
    }
  }
  // A vertex only one piece uses is that piece's interior.
  std::vector<std::size_t> interiorOf(pieces, 0);
  for (std::size_t v = 0; v < owner.size(); ++v)
    if (owner[v] != kNone && !seam[v]) ++interiorOf[owner[v]];
  std::vector<std::uint32_t>().swap(owner);
  const std::size_t interiorCount = std::accumulate(interiorOf.begin(), interiorOf.end(), std::size_t(0));
  // Each piece keeps its seam and twice its share of the target, so the last pass has
  // room to choose where the seams' vertices go. (The plan is an estimate: the pieces
  // also keep the seams' neighbours.)
  count.planned = usedCount - targetVertices;

  std::vector<Triangle> joined;
  std::vector<Triangle> piece;
  for (std::size_t begin = 0; begin < order.size();) {
    const std::uint32_t id = pieceOf(begin);
    std::size_t end = begin;
    piece.clear();
    for (; end < order.size() && pieceOf(end) == id; ++end) piece.push_back(rest.triangles[order[end]]);
    const std::size_t share = interiorCount ? 2 * targetVertices * interiorOf[id] / interiorCount : 0;
    const std::vector<Triangle> kept = simplify(rest, piece, seam, std::max<std::size_t>(share, 4), count);
    joined.insert(joined.end(), kept.begin(), kept.end());
    begin = end;
  }
  std::vector<Triangle>().swap(piece);
  std::vector<std::uint32_t>().swap(order);
  DecimatedMesh out = gather(rest, simplify(rest, joined, {}, targetVertices, count));
  reportProgress(progress, 1.0);
  return out;
}

}  // namespace posemls
