#include "posemls/mesh/vertex_normals.h"

#include <Eigen/Geometry>
#include <algorithm>
#include <array>
#include <bit>
#include <limits>
#include <string>

#include "mesh/spatial_order.h"
#include "posemls/base/errors.h"

namespace posemls {

namespace {

/// Vertices at exactly the same position (the same bits: a NaN is its own), as groups:
/// group[v]'s members are members[starts[group[v]] .. starts[group[v] + 1]).
struct CoincidentGroups {
  std::vector<std::uint32_t> group, starts, members;
};

CoincidentGroups coincidentGroups(std::span<const Eigen::Vector3f> positions) {
  using Bits = std::array<std::uint32_t, 3>;
  const auto bits = [&](std::uint32_t v) {
    return Bits{std::bit_cast<std::uint32_t>(positions[v].x()), std::bit_cast<std::uint32_t>(positions[v].y()),
                std::bit_cast<std::uint32_t>(positions[v].z())};
  };
  CoincidentGroups groups;
  groups.members.resize(positions.size());
  for (std::size_t v = 0; v < positions.size(); ++v) groups.members[v] = std::uint32_t(v);
  std::sort(groups.members.begin(), groups.members.end(), [&](std::uint32_t a, std::uint32_t b) {
    const Bits p = bits(a), q = bits(b);
    return p != q ? p < q : a < b;
  });
  groups.group.resize(positions.size());
  for (std::size_t k = 0; k < groups.members.size(); ++k) {
    if (k == 0 || bits(groups.members[k]) != bits(groups.members[k - 1])) groups.starts.push_back(std::uint32_t(k));
    groups.group[groups.members[k]] = std::uint32_t(groups.starts.size() - 1);
  }
  groups.starts.push_back(std::uint32_t(groups.members.size()));
  return groups;
}

}  // namespace

VertexNormals::VertexNormals(const std::vector<Triangle>& triangles, std::span<const Eigen::Vector3f> restPositions,
                             bool weldSeams)
    : order_(mesh_detail::spatialOrder(restPositions)),
      offsets_(restPositions.size() + 1, 0),
      triangles_(triangles.size()) {
  const std::size_t vertexCount = restPositions.size();
  // Each vertex's triangles in original (increasing) order, by original vertex.
  std::vector<std::uint32_t> firstFace(vertexCount + 1, 0);
  for (std::size_t f = 0; f < triangles.size(); ++f) {
    for (std::uint32_t v : triangles[f]) {
      if (v >= vertexCount) {
        throw Error("normals: triangle " + std::to_string(f) + " names vertex " + std::to_string(v) + " of " +
                    std::to_string(vertexCount));
      }
      ++firstFace[v + 1];
    }
  }
  for (std::size_t v = 0; v < vertexCount; ++v) firstFace[v + 1] += firstFace[v];
  std::vector<std::uint32_t> byVertex(3 * triangles.size());
  {
    std::vector<std::uint32_t> fill(firstFace.begin(), firstFace.end() - 1);
    for (std::size_t f = 0; f < triangles.size(); ++f)
      for (std::uint32_t v : triangles[f]) byVertex[fill[v]++] = std::uint32_t(f);
  }
  // Welded: a vertex gathers the triangles of every vertex at its position (one member
  // alone when there is no seam there).
  CoincidentGroups groups;
  if (weldSeams) groups = coincidentGroups(restPositions);
  faces_.reserve(3 * triangles.size());
  // Visit in spatial order; a triangle takes the next number when first met.
  constexpr std::uint32_t kUnnumbered = std::numeric_limits<std::uint32_t>::max();
  std::vector<std::uint32_t> renumbered(triangles.size(), kUnnumbered);
  std::uint32_t next = 0;
  const auto gather = [&](std::uint32_t v) {
    for (std::uint32_t i = firstFace[v]; i < firstFace[v + 1]; ++i) {
      std::uint32_t& id = renumbered[byVertex[i]];
      if (id == kUnnumbered) {
        triangles_[next] = triangles[byVertex[i]];
        id = next++;
      }
      faces_.push_back(id);
    }
  };
  for (std::size_t k = 0; k < vertexCount; ++k) {
    const std::uint32_t v = order_[k];
    if (!weldSeams) gather(v);
    else
      for (std::uint32_t m = groups.starts[groups.group[v]]; m < groups.starts[groups.group[v] + 1]; ++m)
        gather(groups.members[m]);
    offsets_[k + 1] = std::uint32_t(faces_.size());
  }
}

void VertexNormals::compute(std::span<const Eigen::Vector3f> positions, std::vector<Eigen::Vector3f>& normals) const {
  const std::size_t n = vertexCount();
  if (positions.size() != n) {
    throw Error("normals: " + std::to_string(positions.size()) + " positions for an index of " + std::to_string(n) + " vertices");
  }
  if (normals.size() != n) normals.resize(n);
  const std::ptrdiff_t faceCount = std::ptrdiff_t(triangles_.size());
  // The face normals' scratch belongs to the calling thread (shared by its OpenMP team):
  // one index serves the GUI thread and a worker at once (the weights' first frame), and
  // a fresh #F array per call would fault its pages in every frame.
  // (A reference: inside the parallel region the name of a thread_local would mean each
  // team thread's own.)
  thread_local std::vector<Eigen::Vector3f> callerScratch;
  std::vector<Eigen::Vector3f>& faceNormals = callerScratch;
  faceNormals.resize(triangles_.size());
  // The corners' positions (and the visited vertices' normals) sit wherever the mesh's
  // numbering put them: each is a cache miss, and the loop alone keeps too few in
  // flight. Asking for them kPrefetchAhead iterations early overlaps the misses (the
  // face pass at 700k vertices 10 -> 5 ms).
  constexpr std::ptrdiff_t kPrefetchAhead = 48;
#pragma omp parallel
  {
    // The cross product's length is twice the area: summing it weights by area.
#pragma omp for schedule(static)
    for (std::ptrdiff_t f = 0; f < faceCount; ++f) {
      if (f + kPrefetchAhead < faceCount) {
        const Triangle& ahead = triangles_[std::size_t(f + kPrefetchAhead)];
        for (std::uint32_t v : ahead) __builtin_prefetch(&positions[v]);
      }
      const Triangle& t = triangles_[std::size_t(f)];
      faceNormals[std::size_t(f)] = (positions[t[1]] - positions[t[0]]).cross(positions[t[2]] - positions[t[0]]);
    }
#pragma omp for schedule(static)
    for (std::ptrdiff_t k = 0; k < std::ptrdiff_t(n); ++k) {
      if (k + kPrefetchAhead < std::ptrdiff_t(n)) __builtin_prefetch(&normals[order_[std::size_t(k + kPrefetchAhead)]], 1);
      Eigen::Vector3f sum = Eigen::Vector3f::Zero();
      for (std::uint32_t i = offsets_[std::size_t(k)]; i < offsets_[std::size_t(k) + 1]; ++i) sum += faceNormals[faces_[i]];
      const float length = sum.norm();
      normals[order_[std::size_t(k)]] = length > 0.0f ? Eigen::Vector3f(sum / length) : Eigen::Vector3f::UnitZ();
    }
  }
}

}  // namespace posemls
