#include "posemls/mesh/vertex_normals.h"

#include <Eigen/Geometry>
#include <string>

#include "posemls/base/errors.h"

namespace posemls {

VertexNormals::VertexNormals(const std::vector<Triangle>& triangles, std::size_t vertexCount)
    : offsets_(vertexCount + 1, 0), faces_(3 * triangles.size()) {
  for (std::size_t f = 0; f < triangles.size(); ++f) {
    for (std::uint32_t v : triangles[f]) {
      if (v >= vertexCount) {
        throw Error("normals: triangle " + std::to_string(f) + " names vertex " + std::to_string(v) + " of " +
                    std::to_string(vertexCount));
      }
      ++offsets_[v + 1];
    }
  }
  for (std::size_t v = 0; v < vertexCount; ++v) offsets_[v + 1] += offsets_[v];
  std::vector<std::uint32_t> fill(offsets_.begin(), offsets_.end() - 1);
  for (std::size_t f = 0; f < triangles.size(); ++f)  // in triangle order: each list is increasing
    for (std::uint32_t v : triangles[f]) faces_[fill[v]++] = std::uint32_t(f);
  faceNormals_.resize(triangles.size());
}

void VertexNormals::compute(std::span<const Eigen::Vector3f> positions, const std::vector<Triangle>& triangles,
                            std::vector<Eigen::Vector3f>& normals) const {
  const std::size_t n = vertexCount();
  if (positions.size() != n || triangles.size() != faceNormals_.size()) {
    throw Error("normals: " + std::to_string(positions.size()) + " positions and " + std::to_string(triangles.size()) +
                " triangles for an index of " + std::to_string(n) + " vertices and " +
                std::to_string(faceNormals_.size()) + " triangles");
  }
  if (normals.size() != n) normals.resize(n);
  const std::ptrdiff_t faceCount = std::ptrdiff_t(triangles.size());
#pragma omp parallel
  {
    // The cross product's length is twice the area: summing it weights by area.
#pragma omp for schedule(static)
    for (std::ptrdiff_t f = 0; f < faceCount; ++f) {
      const Triangle& t = triangles[std::size_t(f)];
      faceNormals_[std::size_t(f)] = (positions[t[1]] - positions[t[0]]).cross(positions[t[2]] - positions[t[0]]);
    }
#pragma omp for schedule(static)
    for (std::ptrdiff_t v = 0; v < std::ptrdiff_t(n); ++v) {
      Eigen::Vector3f sum = Eigen::Vector3f::Zero();
      for (std::uint32_t i = offsets_[std::size_t(v)]; i < offsets_[std::size_t(v) + 1]; ++i) sum += faceNormals_[faces_[i]];
      const float length = sum.norm();
      normals[std::size_t(v)] = length > 0.0f ? Eigen::Vector3f(sum / length) : Eigen::Vector3f::UnitZ();
    }
  }
}

}  // namespace posemls
