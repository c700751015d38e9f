#pragma once
// Private to core: a k-d tree (nanoflann) over a mesh's positions, as the edge graph's
// nearest neighbours, the pieces' bridges and the weld query it.

#include <Eigen/Core>
#include <cstdint>
#include <nanoflann.hpp>
#include <vector>

namespace posemls::mesh_detail {

/// The positions as nanoflann reads them.
struct PointCloud {
  const std::vector<Eigen::Vector3f>& points;
  std::size_t kdtree_get_point_count() const { return points.size(); }
  float kdtree_get_pt(std::size_t index, std::size_t dim) const { return points[index][int(dim)]; }
  template <class Box>
  bool kdtree_get_bbox(Box&) const {
    return false;
  }
};

using PointTree = nanoflann::KDTreeSingleIndexAdaptor<nanoflann::L2_Simple_Adaptor<float, PointCloud>, PointCloud, 3, std::uint32_t>;

}  // namespace posemls::mesh_detail
