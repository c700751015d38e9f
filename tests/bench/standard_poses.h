#pragma once
// The quality benchmark's standard poses (issue 16), built from a rig's handle names:
// elbow 60, knee 45, head twist 30 about the neck, both shoulders raised 80, spine bent
// 30 forward, a leg lifted 50 at the hip. Rigs are Y-up and face +Z (the figure, the
// armadillo and the human all do).

#include <string>
#include <vector>

#include "posemls/rig/pose.h"
#include "posemls/rig/rig.h"

namespace posemls::bench {

struct NamedPose {
  std::string name;
  Pose pose;
};

/// The poses whose handles `rig` has (a pose naming a missing handle is left out).
std::vector<NamedPose> standardPoses(const Rig& rig);

}  // namespace posemls::bench
