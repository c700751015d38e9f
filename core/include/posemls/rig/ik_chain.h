#pragma once
// A two-bone IK chain as the rig stores it (rigs/SCHEMA.md "ik"): three handles by name,
// a target and a pole. The solver is in ik.h.

#include <Eigen/Core>
#include <string>

namespace posemls {

/// upper -> lower -> end, each the parent of the next (thigh, shin, foot). The solver
/// rotates upper and lower so that end's pivot (the ankle) reaches the target, bending
/// the middle joint toward the pole, and turns end as the target turns.
struct IkChain {
  std::string name;   ///< unique among chains and handles; also the name of the target's track
  std::string upper;  ///< handle names
  std::string lower;
  std::string end;
  Eigen::Vector3f target = Eigen::Vector3f::Zero();  ///< rest position (default: end's pivot)
  std::string targetParent;                          ///< empty: the target lives in world space; else it moves with this handle
  std::string poleHandle;                            ///< non-empty: the pole is this handle's posed pivot
  Eigen::Vector3f pole = Eigen::Vector3f::Zero();    ///< else the pole point's rest position
  std::string poleParent;                            ///< the pole point's space, as targetParent
  float blend = 1.0f;                                ///< IK/FK blend without blend keys: 1 full IK, 0 plain FK

  bool operator==(const IkChain&) const = default;
};

/// The clip track that keys a chain's pole point (translation) and its blend (the x of
/// the translation channel): "<chain>.pole" and "<chain>.blend". The target's track is
/// named after the chain itself.
inline std::string ikPoleTrack(const IkChain& chain) { return chain.name + ".pole"; }
inline std::string ikBlendTrack(const IkChain& chain) { return chain.name + ".blend"; }

}  // namespace posemls
