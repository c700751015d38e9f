#pragma once
// A rig: named handles with a hierarchy, a symmetry plane and the deformer settings it
// was made for.

#include <Eigen/Core>
#include <optional>
#include <string>
#include <vector>

#include "posemls/mls/handle.h"
#include "posemls/rig/ik_chain.h"

namespace posemls {

enum class DistanceType;  // posemls/weights.h

/// The plane a rig is symmetric about: the points x with normal . x = offset. Left
/// (".L") handles lie on the side the normal points to.
struct SymmetryPlane {
  Eigen::Vector3f normal = Eigen::Vector3f::UnitX();  ///< unit length; default: the plane x = 0
  float offset = 0.0f;                                ///< signed distance of the plane from the origin

  /// The mirror image of `p` across the plane.
  Eigen::Vector3f reflect(const Eigen::Vector3f& p) const { return p - 2.0f * (normal.dot(p) - offset) * normal; }
  /// Signed distance of `p` from the plane (positive on the left side).
  float signedDistance(const Eigen::Vector3f& p) const { return normal.dot(p) - offset; }
  bool operator==(const SymmetryPlane&) const = default;
};

/// The rig's own defaults for the deformer ("settings" in the file). Unset fields leave
/// the caller's options alone (see weightOptionsFor() in rig_ops.h).
struct RigSettings {
  std::optional<float> alpha;            ///< falloff exponent, >= 0
  std::optional<DistanceType> distance;  ///< Euclidean or topological
  bool empty() const { return !alpha && !distance; }
};

/// A handle of a rig: its deformation handle (shape, falloff, name) and what only a rig
/// has, its place in the hierarchy, its mirror and its colour. An aggregate:
/// RigHandle{{.name = "arm", .head = ..., .tail = ...}, parentIndex}.
struct RigHandle : Handle {
  int parent = -1;  ///< index into Rig::handles, -1 for a root
  /// The handle's counterpart on the other side of the rig's symmetry plane, by name.
  /// Empty: found from the name's side suffix ("hand.L" <-> "hand.R", see mirroredName()).
  std::string mirror;
  /// Display colour, each channel in [0, 1]; unset: the colour of its side (sideColor()).
  std::optional<Eigen::Vector3f> color;
};

struct Rig {
  std::string name;
  std::vector<RigHandle> handles;
  SymmetryPlane symmetry;         ///< default x = 0
  RigSettings settings;           ///< default: none
  std::vector<IkChain> ikChains;  ///< two-bone IK chains (rig/ik.h); default: none

  /// Index of the handle called `name`, or -1.
  int find(const std::string& name) const;
  /// The handles as the deformer sees them (shape, falloff and name; no hierarchy), rig order.
  std::vector<Handle> deformationHandles() const { return {handles.begin(), handles.end()}; }
};

/// Checks names (non-empty, unique), geometry (finite, radius > 0, a point's tail equal
/// to its head), weight settings, parents (in range, no cycle), mirrors (naming an
/// existing other handle, pairs that agree), colours (in [0, 1]), the symmetry plane
/// (finite, unit normal) and the rig settings (alpha >= 0). Throws RigError whose message
/// starts with `context` (e.g. "rig 'arm.json'") and names the handle: "rig 'arm.json':
/// handle 3 'forearm': parent chain forms a cycle".
void validateRig(const Rig& rig, const std::string& context);

/// Handle indices ordered so that every parent comes before its children.
/// Precondition: validateRig passed.
std::vector<int> parentFirstOrder(const Rig& rig);

enum class HandleSide { Left, Right, Centre };

/// The side a name's suffix gives (Blender's conventions): ".L" "_L" "-L" " L" and the
/// lower-case forms are Left, the same with R are Right, a trailing ".001"-style number
/// is skipped ("hand.L.001" is Left); anything else is Centre.
HandleSide sideOfName(const std::string& name);

/// The name with its side suffix flipped ("hand.L" -> "hand.R", "arm_l.002" ->
/// "arm_r.002"), or an empty string for a name without one.
std::string mirroredName(const std::string& name);

/// Index of handle `index`'s counterpart across the symmetry plane, or -1: its explicit
/// `mirror`; else a handle whose explicit `mirror` names it; else the handle called
/// mirroredName() (unless that one names another mirror explicitly).
int mirrorOf(const Rig& rig, int index);

/// The side of handle `index`: by its name's suffix; a handle without one but with a
/// mirror lies on the side of the symmetry plane its head is on; otherwise Centre.
HandleSide handleSide(const Rig& rig, int index);

/// The default display colour of a side (linear RGB in [0, 1]): left blue, right red,
/// centre yellow, as Blender draws bone groups.
Eigen::Vector3f sideColor(HandleSide side);

/// The display colour of handle `index`: its own colour, else sideColor(handleSide()).
Eigen::Vector3f handleColor(const Rig& rig, int index);

}  // namespace posemls
