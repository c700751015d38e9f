#pragma once
// The benchmark's cases: the paper's Table 3 sizes on synthetic surfaces, the dragon's
// size, and real meshes with real rigs.

#include <string>
#include <vector>

#include "posemls/mesh/mesh.h"
#include "posemls/rig/pose.h"
#include "posemls/rig/rig.h"

namespace posemls::bench {

struct Case {
  std::string label;
  Mesh mesh;
  Rig rig;
  Pose pose;
  bool topological = true;  ///< also time topological weights (skipped on the largest clouds)
};

/// `count` points spread evenly on a closed surface (an ellipsoid), no faces, with
/// `handles` point handles near the surface and a pose that bends them.
Case syntheticCase(std::size_t count, int handles);

/// A shared mesh with its rig template; returns false if the files are not there.
bool meshCase(const std::string& meshName, const std::string& rigName, Case& out);

/// The full list (`quick`: small sizes only, for the smoke test).
std::vector<Case> allCases(bool quick);

}  // namespace posemls::bench
