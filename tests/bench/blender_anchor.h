#pragma once
// Blender's armature with automatic weights (bone heat), run headless on the same mesh,
// rig and poses as PoseMLS: the quality benchmark's anchor (issue 33). Needs `blender` on
// the PATH (Debian's package; scripts/check-blender.sh installs it) and
// tools/blender-autoweights.py.

#include <Eigen/Core>
#include <optional>
#include <string>
#include <vector>

#include "posemls/mesh/mesh.h"
#include "posemls/rig/rig.h"
#include "standard_poses.h"

namespace posemls::bench {

struct BlenderPose {
  std::string name;
  std::vector<Eigen::Vector3f> lbs, dqs;  ///< the evaluated mesh, the rest mesh's vertex order
};

struct BlenderResult {
  std::string version;
  double weighSeconds = 0;    ///< Parent > With Automatic Weights
  float scale = 1;            ///< the mesh and rig were scaled by this for bone heat
  std::size_t flippedFaces = 0;  ///< faces turned outward for Blender
  std::size_t unweightedVertices = 0, emptyGroups = 0;
  std::vector<BlenderPose> poses;  ///< in the order asked
};

/// Whether `blender` runs here.
bool blenderAvailable();

/// Runs Blender on `mesh` (wound outward first, scaled up where it is small) with one bone
/// per rig handle (its head to its tail; a point handle a short bone up from it) posed to
/// each pose's global transforms. `work` is a scratch folder. Empty, with a line on stderr,
/// if Blender fails.
std::optional<BlenderResult> blenderAutoWeights(const Mesh& mesh, const Rig& rig, const std::vector<NamedPose>& poses,
                                                const std::string& label, const std::string& work);

}  // namespace posemls::bench
