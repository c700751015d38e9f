#pragma once
// Private to core: points renumbered along a space-filling curve, so that neighbours in
// space are neighbours in memory (a point cloud's file order, a scan's or random, scatters
// them and every graph walk then misses the cache).

#include <Eigen/Core>
#include <cstdint>
#include <vector>

namespace posemls::mls_detail {

/// The points' ranks along a Morton (Z-order) curve through their bounding box: order[i]
/// is the index of the point at rank i (ties by index; non-finite coordinates count as the
/// box's low corner). Sorted on every core.
std::vector<std::uint32_t> spatialOrder(const std::vector<Eigen::Vector3f>& points);

}  // namespace posemls::mls_detail
