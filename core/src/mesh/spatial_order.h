#pragma once
// Private to core: points renumbered along a space-filling curve, so that neighbours in
// space are neighbours in memory (a point cloud's file order, a scan's or random, scatters
// them and every graph walk or one-ring gather then misses the cache). Used by the weights'
// edge graph of a point cloud and by the vertex normals' visiting order.

#include <Eigen/Core>
#include <cstdint>
#include <span>
#include <vector>

namespace posemls::mesh_detail {

/// The points' ranks along a Morton (Z-order) curve through their bounding box: order[i]
/// is the index of the point at rank i (ties by index; non-finite coordinates count as the
/// box's low corner). Sorted on every core.
std::vector<std::uint32_t> spatialOrder(std::span<const Eigen::Vector3f> points);

}  // namespace posemls::mesh_detail
