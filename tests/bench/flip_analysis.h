#pragma once
// Where a pose's flipped triangles (posemls::flippedTriangles: turned more than 90 degrees
// from the rotation their weights blend) are and what they did (docs/DEFORMATION.md,
// "Where the flips are"): a local crease (against its neighbours) or a patch turned over
// as a whole, stretched or squeezed; and how many the first definition (against the
// owner bone's rotation, which also counted a part lagging its bone) counted.

#include <map>
#include <string>
#include <vector>

#include "posemls/mesh/mesh.h"
#include "posemls/mls/weights.h"
#include "posemls/rig/pose.h"
#include "posemls/rig/rig.h"

namespace posemls::bench {

struct FlipAnalysis {
  std::size_t flipped = 0;                     ///< as in RigidityReport::flippedTriangles
  std::size_t againstOwner = 0;                ///< turned more than 90 degrees from the owner bone's rotation (all triangles)
  std::size_t againstNeighbours = 0;           ///< of those, posed normal against its neighbours' (a crease)
  std::size_t acrossOwners = 0;                ///< of those, with vertices of different owner bones
  std::size_t turned[4] = {};                  ///< by the triangle's own rotation: <45, 45-90, 90-135, >=135 degrees
  double medianAreaRatio = 1.0;                ///< posed / rest area, median over the flipped
  std::map<std::string, std::size_t> byOwner;  ///< owner bone of the first vertex
};

FlipAnalysis analyseFlips(const Mesh& rest, const std::vector<Eigen::Vector3f>& deformed, const Rig& rig, const Pose& pose,
                          const HandleWeights& weights);

}  // namespace posemls::bench
