#pragma once
// A mesh's topology computed straight from its triangles, independent of core's report:
// the figure and marching-cubes tests check core's meshes against it.

#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <algorithm>
#include <array>
#include <map>
#include <numeric>
#include <vector>

#include "posemls/mesh/mesh.h"

namespace posemls::test {

/// What a closed, oriented 2-manifold needs, counted from the triangles alone.
struct Topology {
  int components = 0;           ///< connected pieces (over vertices some face uses)
  int boundaryEdges = 0;        ///< edges with one face
  int nonManifoldEdges = 0;     ///< edges with more than two faces
  int misorientedEdges = 0;     ///< two-face edges whose faces run the same way along it
  int nonManifoldVertices = 0;  ///< vertices whose faces do not form one fan
  int unusedVertices = 0;
  int degenerateFaces = 0;     ///< repeated index or zero area
  int duplicatePositions = 0;  ///< vertices at exactly the position of another
  double signedVolume = 0;
};

inline Topology analyse(const Mesh& mesh) {
  Topology t;
  const std::size_t n = mesh.positions.size();
  std::map<std::pair<std::uint32_t, std::uint32_t>, int> directed;
  std::vector<int> parent(n);
  std::iota(parent.begin(), parent.end(), 0);
  const auto find = [&](int v) {
    while (parent[v] != v) v = parent[v] = parent[parent[v]];
    return v;
  };
  std::vector<int> faceCount(n, 0);
  // Around each vertex v, face (v, b, c) links b to c; one fan means one cycle.
  std::vector<std::vector<std::pair<std::uint32_t, std::uint32_t>>> fans(n);
  for (const Triangle& f : mesh.triangles) {
    const Eigen::Vector3d a = mesh.positions[f[0]].cast<double>(), b = mesh.positions[f[1]].cast<double>(),
                          c = mesh.positions[f[2]].cast<double>();
    if (f[0] == f[1] || f[1] == f[2] || f[2] == f[0] || (b - a).cross(c - a).norm() <= 0.0) ++t.degenerateFaces;
    t.signedVolume += a.dot(b.cross(c)) / 6.0;
    for (int k = 0; k < 3; ++k) {
      ++directed[{f[k], f[(k + 1) % 3]}];
      parent[find(int(f[k]))] = find(int(f[(k + 1) % 3]));
      ++faceCount[f[k]];
      fans[f[k]].push_back({f[(k + 1) % 3], f[(k + 2) % 3]});
    }
  }
  for (const auto& [edge, count] : directed) {
    const auto reverse = directed.find({edge.second, edge.first});
    const int opposite = reverse == directed.end() ? 0 : reverse->second;
    if (edge.first > edge.second && opposite > 0) continue;  // counted from the other side
    const int faces = count + opposite;
    if (faces == 1) ++t.boundaryEdges;
    if (faces > 2) ++t.nonManifoldEdges;
    if (faces == 2 && count != 1) ++t.misorientedEdges;
  }
  for (std::size_t v = 0; v < n; ++v) {
    if (faceCount[v] == 0) {
      ++t.unusedVertices;
      continue;
    }
    if (find(int(v)) == int(v)) ++t.components;
    std::map<std::uint32_t, std::uint32_t> next(fans[v].begin(), fans[v].end());
    std::uint32_t at = fans[v].front().first;
    std::size_t steps = 0;
    while (next.count(at) && steps <= fans[v].size()) {
      at = next[at];
      ++steps;
      if (at == fans[v].front().first) break;
    }
    if (next.size() != fans[v].size() || steps != fans[v].size() || at != fans[v].front().first) ++t.nonManifoldVertices;
  }
  std::vector<std::array<float, 3>> sorted;
  for (const auto& p : mesh.positions) sorted.push_back({p.x(), p.y(), p.z()});
  std::sort(sorted.begin(), sorted.end());
  for (std::size_t i = 1; i < sorted.size(); ++i) t.duplicatePositions += sorted[i] == sorted[i - 1];
  return t;
}

/// Expects a closed, consistently oriented manifold with no unused vertices or degenerate
/// faces, in `components` pieces (any number when negative).
inline void expectClosedManifold(const Topology& t, int components = -1) {
  if (components >= 0) {
    EXPECT_EQ(t.components, components);
  }
  EXPECT_EQ(t.boundaryEdges, 0);
  EXPECT_EQ(t.nonManifoldEdges, 0);
  EXPECT_EQ(t.misorientedEdges, 0);
  EXPECT_EQ(t.nonManifoldVertices, 0);
  EXPECT_EQ(t.unusedVertices, 0);
  EXPECT_EQ(t.degenerateFaces, 0);
}

}  // namespace posemls::test
