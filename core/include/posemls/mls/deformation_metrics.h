#pragma once
// Measures of how rigid a deformation is, for reports, tests and the benchmark.

#include <Eigen/Geometry>
#include <cstdint>
#include <utility>
#include <vector>

#include "posemls/mesh/mesh.h"

namespace posemls {

/// Each undirected edge of `triangles` once, as (smaller, larger) vertex index, sorted.
std::vector<std::pair<std::uint32_t, std::uint32_t>> uniqueEdges(const std::vector<Triangle>& triangles);

struct EdgeStretch {
  double mean = 0.0;  ///< mean over edges of |l' - l| / l
  double max = 0.0;   ///< the largest such relative change
};

/// Relative edge-length change between `rest` and `deformed` (same vertex order) over
/// the edges of `triangles`; edges of zero rest length are skipped.
EdgeStretch edgeStretch(const std::vector<Eigen::Vector3f>& rest, const std::vector<Eigen::Vector3f>& deformed,
                        const std::vector<Triangle>& triangles);

/// Each vertex's local rotation: the nearest rotation to sum e' e^T over its incident
/// edges (e rest, e' deformed). Identity for a vertex no edge touches.
std::vector<Eigen::Quaternionf> localRotations(const std::vector<Eigen::Vector3f>& rest,
                                               const std::vector<Eigen::Vector3f>& deformed,
                                               const std::vector<Triangle>& triangles);

/// Triangles a deformation ruins, measured without weights (so any tool's result can be
/// scored the same way, Blender's included).
struct TriangleDamage {
  /// Folded: the deformed normal more than 90 degrees from the rest normal turned by the
  /// best-fit rotation of the triangle's three vertices' one-rings.
  std::size_t folded = 0;
  std::size_t collapsed = 0;  ///< deformed area under 20% of the rest area
};

/// TriangleDamage of `deformed` against `rest` (same vertex order); triangles of zero rest
/// area are skipped.
TriangleDamage triangleDamage(const std::vector<Eigen::Vector3f>& rest, const std::vector<Eigen::Vector3f>& deformed,
                              const std::vector<Triangle>& triangles);

/// Mean angle in degrees between two per-vertex rotation fields of the same size.
double meanRotationDifferenceDegrees(const std::vector<Eigen::Quaternionf>& a, const std::vector<Eigen::Quaternionf>& b);

}  // namespace posemls
