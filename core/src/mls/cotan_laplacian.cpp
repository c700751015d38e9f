#include "cotan_laplacian.h"

#include <Eigen/Geometry>
#include <algorithm>
#include <map>

namespace posemls::detail {

CotanLaplacian cotanLaplacian(const Mesh& mesh) {
  CotanLaplacian out;
  out.areas.assign(mesh.positions.size(), 0.0);
  std::vector<CotanEdge> halves;
  halves.reserve(mesh.triangles.size() * 3);
  for (const Triangle& t : mesh.triangles) {
    const Eigen::Vector3d p[3] = {mesh.positions[t[0]].cast<double>(), mesh.positions[t[1]].cast<double>(),
                                  mesh.positions[t[2]].cast<double>()};
    const double doubleArea = (p[1] - p[0]).cross(p[2] - p[0]).norm();
    if (!(doubleArea > 0.0)) continue;
    for (int k = 0; k < 3; ++k) {
      out.areas[t[k]] += doubleArea / 6.0;
      // The angle at corner k faces the edge (k+1, k+2).
      const Eigen::Vector3d u = p[(k + 1) % 3] - p[k], v = p[(k + 2) % 3] - p[k];
      const double cot = std::clamp(u.dot(v) / doubleArea, -1e3, 1e3);
      const std::uint32_t i = t[(k + 1) % 3], j = t[(k + 2) % 3];
      halves.push_back({std::min(i, j), std::max(i, j), 0.5 * cot});
    }
  }
  std::sort(halves.begin(), halves.end(), [](const CotanEdge& a, const CotanEdge& b) {
    return a.i != b.i ? a.i < b.i : a.j < b.j;
  });
  for (const CotanEdge& e : halves) {
    if (e.i == e.j) continue;
    if (!out.edges.empty() && out.edges.back().i == e.i && out.edges.back().j == e.j) out.edges.back().weight += e.weight;
    else
      out.edges.push_back(e);
  }
  return out;
}

Eigen::SparseMatrix<double> CotanLaplacian::stiffness() const {
  std::vector<Eigen::Triplet<double>> entries;
  entries.reserve(edges.size() * 4);
  for (const CotanEdge& e : edges) {
    entries.emplace_back(e.i, e.j, -e.weight);
    entries.emplace_back(e.j, e.i, -e.weight);
    entries.emplace_back(e.i, e.i, e.weight);
    entries.emplace_back(e.j, e.j, e.weight);
  }
  const auto n = Eigen::Index(areas.size());
  Eigen::SparseMatrix<double> m(n, n);
  m.setFromTriplets(entries.begin(), entries.end());
  return m;
}

}  // namespace posemls::detail
