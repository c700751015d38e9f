#pragma once
// The cotangent Laplacian of a triangle mesh, for bone heat (heat_weights.cpp) and the
// as-rigid-as-possible refinement (arap_refiner.cpp).

#include <Eigen/SparseCore>
#include <cstdint>
#include <vector>

#include "posemls/mesh/mesh.h"

namespace posemls::detail {

struct CotanEdge {
  std::uint32_t i, j;
  double weight;  ///< (cot alpha + cot beta) / 2 over the edge's triangles
};

struct CotanLaplacian {
  std::vector<CotanEdge> edges;  ///< each undirected edge once
  std::vector<double> areas;     ///< lumped: a third of each incident triangle's area
  /// The stiffness matrix: sum over edges of weight (x_i - x_j)^2 as a quadratic form
  /// (positive semi-definite for any mesh).
  Eigen::SparseMatrix<double> stiffness() const;
};

/// Degenerate triangles add nothing; cotangents are clamped to +-1000 so a sliver's near
/// infinite one cannot swamp a solve.
CotanLaplacian cotanLaplacian(const Mesh& mesh);

}  // namespace posemls::detail
