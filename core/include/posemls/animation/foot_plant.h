#pragma once
// Planted feet (issue 35's --plant-feet): a retargeted walk slides its feet where the
// rig's legs are not the capture's. Each foot's IK chain gets keys at every frame: while
// the foot is down and still (its ankle near the clip's lowest and slow) the target holds
// one place; elsewhere it follows the FK ankle, eased in and out; the pole keeps the FK
// knee's bend, and the target's turn the FK foot's, so that off the ground IK equals FK.

#include <string>
#include <vector>

#include "posemls/animation/animation.h"
#include "posemls/rig/rig.h"

namespace posemls {

struct PlantedFoot {
  std::string chain;
  std::size_t contacts = 0;       ///< times the foot is put down
  std::size_t plantedFrames = 0;  ///< frames it is held
};

struct FootPlanting {
  std::vector<std::string> chainsAdded;  ///< chains made for feet the rig had none on ("foot.L.ik")
  std::vector<PlantedFoot> feet;
};

/// A foot's ankle is in contact at a frame when it is within kContactHeight x the leg's
/// length of its lowest in the clip and moves slower than kContactSpeed leg lengths a second.
inline constexpr float kContactHeight = 0.06f;
inline constexpr float kContactSpeed = 0.6f;

/// Plants the feet of `clip` (its FK pose, the up axis +Y) with `rig`'s IK chains whose end
/// bone is a foot: in the lowest fifth of the rig at rest. Where the rig has no such chain,
/// one is made (makeIkChain) for each bone there with a parent and grandparent and no such
/// child (a biped's feet, a quadruped's paws), and listed. The chains' keys in
/// the clip are replaced and their blend keyed to 1. Throws ProjectError when the rig has
/// no foot to plant, or the clip's range is not finite.
FootPlanting plantFeet(Clip& clip, Rig& rig);

}  // namespace posemls
