#pragma once
// Private to core: the steps of analyseShape (shape_analysis.cpp), one file each:
// extremities and their branches (shape_extremities.cpp), the frame and the roles
// (shape_frame.cpp).

#include <vector>

#include "posemls/shape/shape_analysis.h"

namespace posemls::shape_detail {

/// Per node: 1 in the largest component by vertex count (after bridging).
std::vector<char> mainComponent(const ShapeGraph& graph);

/// The average geodesic distance of every body node from `sources` farthest-point
/// sources; the largest distance met goes to `diameter`. Cancelled through `progress`.
std::vector<float> averageGeodesicDistance(const ShapeGraph& graph, const std::vector<char>& inBody, int sources,
                                           float& diameter, const ProgressCallback& progress);

/// The local maxima of `agd` (see ShapeOptions), strongest first, with their branches;
/// `centreNode` is the body's centre (the least AGD).
std::vector<Extremity> findExtremities(const ShapeAnalysis& shape, std::uint32_t centreNode, const ShapeOptions& options);

/// The rings from `tip` toward the body, to where the limb meets it.
std::vector<BranchSample> traceBranch(const ShapeAnalysis& shape, std::uint32_t tip, std::uint32_t centreNode);

/// Up, the symmetry plane and forward (CharacterFrame) and the extremities' roles, sides
/// and fronts; `height` gets the extent along up. `mesh` gives the soles' facets.
void orientShape(ShapeAnalysis& shape, const Mesh& mesh);

}  // namespace posemls::shape_detail
