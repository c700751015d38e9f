#include "posemls/mesh/weld.h"

#include <algorithm>
#include <limits>
#include <numeric>

#include "mesh/concurrent_disjoint_sets.h"
#include "mesh/point_tree.h"

namespace posemls {

namespace {

using Cloud = mesh_detail::PointCloud;
using KdTree = mesh_detail::PointTree;

/// nanoflann's result set for the points closer than a radius, stopping the search once it
/// holds `cap` of them: a crowd at one place costs `cap`, not the crowd.
struct CappedRadiusResult {
  float radius2;
  std::size_t cap;
  std::vector<std::uint32_t>& found;
  bool full() const { return true; }
  float worstDist() const { return radius2; }
  bool addPoint(float distance, std::uint32_t index) {
    if (distance < radius2) found.push_back(index);
    return found.size() < cap;
  }
};

}  // namespace

Weld findCoincidentVertices(const Mesh& mesh, float fraction) {
  const std::size_t n = mesh.positions.size();
  Weld weld;
  weld.representative.resize(n);
  std::iota(weld.representative.begin(), weld.representative.end(), std::uint32_t{0});
  if (n < 2) return weld;
  for (const Eigen::Vector3f& p : mesh.positions)
    if (!p.allFinite()) return weld;  // the loaders refuse such a mesh; a report of one still must not hang
  const float tolerance = fraction * boundingBox(mesh.positions).diagonal();
  // nanoflann keeps a point closer than the radius (strictly): a zero tolerance (every
  // point at one place) still finds exact copies.
  const float radius2 = std::max(tolerance * tolerance, std::numeric_limits<float>::min());
  const Cloud cloud{mesh.positions};
  const KdTree tree(3, cloud, nanoflann::KDTreeSingleIndexAdaptorParams(16));
  // Every vertex joined to the first few within reach (on all cores; a set's root is its
  // smallest vertex): a crowd at one place (a scan's invalid pixels, 200k at the origin)
  // joins through them at the cost of a few each, not of the crowd.
  mesh_detail::ConcurrentDisjointSets sets(n);
  bool any = false;
#pragma omp parallel reduction(|| : any)
  {
    std::vector<std::uint32_t> found;
#pragma omp for schedule(dynamic, 4096)
    for (std::int64_t i = 0; i < std::int64_t(n); ++i) {
      const auto v = std::uint32_t(i);
      found.clear();
      CappedRadiusResult result{radius2, kWeldNeighbours + 1, found};
      tree.findNeighbors(result, mesh.positions[v].data(), nanoflann::SearchParams());
      for (const std::uint32_t u : found)
        if (u != v) sets.unite(u, v), any = true;
    }
  }
  if (!any) return weld;
  for (std::uint32_t v = 0; v < n; ++v) {
    weld.representative[v] = sets.find(v);
    if (weld.representative[v] != v) ++weld.welded;
  }
  return weld;
}

const Mesh& weldedTopology(const Mesh& mesh, const Weld& weld, Mesh& storage, std::vector<std::uint32_t>* fileFaces) {
  const std::size_t n = mesh.positions.size();
  if (fileFaces) fileFaces->clear();
  if (weld.welded == 0 || weld.representative.size() != n) return mesh;
  for (const Triangle& t : mesh.triangles)
    if (t[0] >= n || t[1] >= n || t[2] >= n) return mesh;
  storage.positions = mesh.positions;
  storage.triangles.clear();
  storage.triangles.reserve(mesh.triangles.size());
  for (std::size_t f = 0; f < mesh.triangles.size(); ++f) {
    const Triangle& t = mesh.triangles[f];
    const Triangle w{weld.representative[t[0]], weld.representative[t[1]], weld.representative[t[2]]};
    if (w[0] == w[1] || w[1] == w[2] || w[2] == w[0]) continue;
    storage.triangles.push_back(w);
    if (fileFaces) fileFaces->push_back(std::uint32_t(f));
  }
  return storage;
}

}  // namespace posemls
