#pragma once
// Private to core: what the template fit (rig_fit.cpp) and its check (rig_chains.cpp) share.

#include <string>
#include <vector>

#include "posemls/rig/rig.h"
#include "posemls/rig/rig_fit.h"
#include "posemls/shape/shape_analysis.h"

namespace posemls::fit_detail {

/// Whether the mesh stands on four feet or more (its arms are forelegs).
inline bool isQuadruped(const ShapeAnalysis& shape) {
  int feet = 0;
  for (const Extremity& e : shape.extremities) feet += e.role == ExtremityRole::Foot;
  return feet >= 3;
}

/// Whether a chain of `role` belongs at extremity `e` (an arm at a hand, or at a
/// forefoot on a quadruped; a leg at a foot, a hind one on a quadruped).
bool roleFits(ChainRole role, const Extremity& e, bool quadruped);

/// "foot, left, front".
std::string describe(const Extremity& e);

/// The length of the chain's bones, head to tail each.
inline float chainLength(const Rig& rig, const std::vector<int>& chain) {
  float length = 0.0f;
  for (int h : chain) length += (rig.handles[std::size_t(h)].tail - rig.handles[std::size_t(h)].head).norm();
  return length;
}

}  // namespace posemls::fit_detail
