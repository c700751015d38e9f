#include "mesh/spatial_order.h"

#include <omp.h>

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <parallel/algorithm>
#include <utility>

namespace posemls::mesh_detail {
namespace {

/// The 21 low bits of x spread to every third bit.
std::uint64_t spread(std::uint64_t x) {
  x &= 0x1fffff;
  x = (x | x << 32) & 0x1f00000000ffffULL;
  x = (x | x << 16) & 0x1f0000ff0000ffULL;
  x = (x | x << 8) & 0x100f00f00f00f00fULL;
  x = (x | x << 4) & 0x10c30c30c30c30c3ULL;
  x = (x | x << 2) & 0x1249249249249249ULL;
  return x;
}

}  // namespace

std::vector<std::uint32_t> spatialOrder(std::span<const Eigen::Vector3f> points) {
  const std::int64_t n = std::int64_t(points.size());
  Eigen::AlignedBox3f box;
  for (const Eigen::Vector3f& p : points)
    if (p.allFinite()) box.extend(p);
  std::vector<std::pair<std::uint64_t, std::uint32_t>> keyed(points.size());
  if (box.isEmpty()) box.extend(Eigen::Vector3f::Zero());
  const Eigen::Vector3f low = box.min();
  const float cells = float((1 << 21) - 1), extent = std::max(box.sizes().maxCoeff(), 1e-30f);
#pragma omp parallel for schedule(static) if (n > 100000)
  for (std::int64_t i = 0; i < n; ++i) {
    std::uint64_t code = 0;
    for (int axis = 0; axis < 3; ++axis) {
      const float t = (points[std::size_t(i)][axis] - low[axis]) / extent * cells;
      const std::uint64_t cell = t > 0.0f ? std::uint64_t(std::min(t, cells)) : 0;  // NaN: 0
      code |= spread(cell) << axis;
    }
    keyed[std::size_t(i)] = {code, std::uint32_t(i)};
  }
  if (n > 100000) __gnu_parallel::sort(keyed.begin(), keyed.end());
  else
    std::sort(keyed.begin(), keyed.end());
  std::vector<std::uint32_t> order(points.size());
  for (std::size_t i = 0; i < order.size(); ++i) order[i] = keyed[i].second;
  return order;
}

}  // namespace posemls::mesh_detail
