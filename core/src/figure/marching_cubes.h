#pragma once
// Marching cubes: the iso-surface of a scalar field sampled on a regular grid, as an
// indexed triangle mesh that is watertight and consistently oriented.

#include <Eigen/Core>
#include <cstddef>
#include <functional>
#include <vector>

#include "posemls/mesh/mesh.h"

namespace posemls {

/// A scalar field sampled at the nodes of a regular grid. Node (i, j, k) lies at
/// `origin + spacing * (i, j, k)` and its sample is `values[index(i, j, k)]` (x fastest).
struct ScalarGrid {
  Eigen::Vector3i size{0, 0, 0};    ///< nodes along x, y and z; a cell needs 2 per axis
  Eigen::Vector3f origin{0, 0, 0};  ///< position of node (0, 0, 0), in field units
  float spacing = 1.0f;             ///< distance between neighbouring nodes (> 0)
  std::vector<float> values;        ///< size.prod() samples, x fastest, then y, then z

  /// Position of (i, j, k) in `values`.
  std::size_t index(int i, int j, int k) const {
    return static_cast<std::size_t>(i) +
           static_cast<std::size_t>(size.x()) *
               (static_cast<std::size_t>(j) + static_cast<std::size_t>(size.y()) * static_cast<std::size_t>(k));
  }
  /// World position of node (i, j, k).
  Eigen::Vector3f position(int i, int j, int k) const { return origin + spacing * Eigen::Vector3f(float(i), float(j), float(k)); }
};

/// A scalar field f(p), called concurrently: it must not write shared state.
using PointField = std::function<float(const Eigen::Vector3f&)>;

/// A field that can be narrowed for speed: `local(centre, radius)` returns a PointField
/// equal to the whole field within `radius` of `centre` (it may leave out whatever
/// cannot matter there). Called concurrently too.
using LocalField = std::function<PointField(const Eigen::Vector3f& centre, float radius)>;

/// Samples a field at the nodes of a grid with `size` nodes per axis, `spacing` apart,
/// node (0, 0, 0) at `origin`. The nodes are visited in blocks of 4 x 4 x 4, each block
/// through `local(block centre, distance to its farthest node)`; the blocks are shared
/// among `threads` std::threads (0: one per hardware core).
///
/// With `lipschitz` = 0 every node is evaluated. With `lipschitz` = L > 0 the field must
/// satisfy |f(p) - f(q)| <= L |p - q| (a signed distance has L = 1), and only a narrow
/// band is evaluated: the field is evaluated at each block's centre c first, and where
/// |f(c)| > L * 2.5 * sqrt(3) * spacing (every node of the block and every node one edge
/// away from it then has f's sign there) the block's nodes are all given f(c). Samples
/// are then exact wherever an edge crosses iso and of the right sign elsewhere, which is
/// all marchingCubes() reads.
/// Throws std::invalid_argument if a size is < 1, spacing <= 0 or lipschitz < 0, and
/// rethrows the first exception the field throws.
ScalarGrid sampleGrid(const LocalField& local, const Eigen::Vector3f& origin, float spacing, const Eigen::Vector3i& size,
                      int threads = 0, float lipschitz = 0.0f);

/// sampleGrid() for a field that is not narrowed.
ScalarGrid sampleGrid(const PointField& field, const Eigen::Vector3f& origin, float spacing, const Eigen::Vector3i& size,
                      int threads = 0, float lipschitz = 0.0f);

/// The surface {f = iso} of the sampled field, polygonised cell by cell.
///
/// A node is inside when its sample is < iso (a signed distance: negative inside).
/// Triangles are counter-clockwise seen from outside, so face normals point towards
/// increasing f. There is one vertex per grid edge the surface crosses, shared by the
/// four cells around that edge, so the mesh is indexed and, wherever the surface stays
/// off the grid's outer layer of nodes, closed and edge-manifold: a face with two
/// inside corners on one diagonal is always split the same way (its inside corners are
/// kept apart), so the two cells sharing it agree. A vertex is placed on its edge by
/// linear interpolation, kept at least `minEdgeFraction` of the edge away from either
/// node: a sample exactly at iso therefore gives no coincident vertices and no
/// zero-area triangles. Vertices come out ordered by z-layer, triangles by cell.
/// Returns an empty mesh when no edge is crossed. Throws std::invalid_argument if
/// `grid.values` does not hold `grid.size.prod()` samples or minEdgeFraction is
/// outside [0, 0.5).
Mesh marchingCubes(const ScalarGrid& grid, float iso = 0.0f, float minEdgeFraction = 1e-3f);

}  // namespace posemls
