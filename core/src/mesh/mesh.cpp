#include "posemls/mesh/mesh.h"

#include <Eigen/Geometry>

namespace posemls {

BoundingBox boundingBox(const std::vector<Eigen::Vector3f>& positions) {
  BoundingBox box;
  for (const auto& p : positions) {
    box.min = box.min.cwiseMin(p);
    box.max = box.max.cwiseMax(p);
  }
  return box;
}

void computeVertexNormals(const std::vector<Eigen::Vector3f>& positions, const std::vector<Triangle>& triangles,
                          std::vector<Eigen::Vector3f>& normals) {
  if (normals.size() != positions.size()) normals.resize(positions.size());
  computeVertexNormals(std::span<const Eigen::Vector3f>(positions), triangles, std::span<Eigen::Vector3f>(normals));
}

void computeVertexNormals(std::span<const Eigen::Vector3f> positions, const std::vector<Triangle>& triangles,
                          std::span<Eigen::Vector3f> normals) {
  std::fill(normals.begin(), normals.end(), Eigen::Vector3f::Zero());
  // The cross product's length is twice the area: summing it weights by area.
  for (const auto& t : triangles) {
    const Eigen::Vector3f n = (positions[t[1]] - positions[t[0]]).cross(positions[t[2]] - positions[t[0]]);
    normals[t[0]] += n;
    normals[t[1]] += n;
    normals[t[2]] += n;
  }
  for (auto& n : normals) {
    const float length = n.norm();
    n = length > 0.0f ? Eigen::Vector3f(n / length) : Eigen::Vector3f::UnitZ();
  }
}

}  // namespace posemls
