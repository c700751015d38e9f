#pragma once
// Fitting a template rig (rigs/biped.json, rigs/quadruped.json, ...) to a mesh by its
// structure: the mesh's extremities, branches and frame come from the shape analysis
// (shape/shape_analysis.h); each of the template's limb chains (legs, arms, head, tail)
// is given the extremity of its role and side, and its joints are laid along that
// branch at the template's proportions, centred in the cross-sections; the body's
// chains go between the limbs' junctions. Markers (fit_markers.h) the user placed are
// honoured. Every chain is then checked (checkRigChains), and a chain that breaks a
// check is reported failed with the reason, never "placed".

#include <Eigen/Core>
#include <optional>
#include <string>
#include <vector>

#include "posemls/mesh/mesh.h"
#include "posemls/mesh/mesh_queries.h"
#include "posemls/mesh/mesh_up_axis.h"
#include "posemls/rig/fit_markers.h"
#include "posemls/rig/rig.h"
#include "posemls/shape/shape_analysis.h"

namespace posemls {

struct FitOptions {
  /// The mesh's up axis when the user knows it better than the structure (View > Up Axis,
  /// --up): the structure's frame is turned to it. Unset: the structure's own.
  std::optional<UpAxis> up;
  /// Each fitted radius is this fraction of the limb's cross-section radius there.
  float radiusFraction = 0.6f;
  /// Points the user placed (chin, wrists, ...; nose, paws, tail): honoured by the fit.
  FitMarkers markers;
  ShapeOptions shape;
};

/// How one chain of the fitted rig came out.
enum class ChainStatus { Placed, Warnings, Failed };
/// "placed", "placed with warnings", "failed".
const char* chainStatusName(ChainStatus status);

/// What a chain of a rig is for, from its handles' names (and, for a name that says
/// nothing, its place in the template: lowest, highest, frontmost, behind).
enum class ChainRole { Body, Head, Tail, Arm, Leg, Other };
/// "body", "head", "tail", "arm", "leg", "other".
const char* chainRoleName(ChainRole role);

/// A chain: a run of handles from a root or a branching point to the next branching
/// point or a leaf (hips; spine, chest; upper_arm.L, forearm.L, hand.L; ...).
struct ChainReport {
  std::string name;          ///< its first handle's name
  std::vector<int> handles;  ///< indices into the rig, parents first
  ChainRole role = ChainRole::Body;
  int side = 0;              ///< +1 left (.L), -1 right (.R), 0 centre
  /// The mesh extremity a limb chain was laid along ("foot, left, front"), empty for a
  /// body chain or an unmatched one.
  std::string extremity;
  ChainStatus status = ChainStatus::Placed;
  std::vector<std::string> problems;      ///< why it failed or warns, one sentence each
  std::vector<std::string> failedJoints;  ///< "hand.R tail": the joints to look at
};

/// The chains of `rig` (see ChainReport), parents' chains first, with their roles and sides.
std::vector<ChainReport> rigChains(const Rig& rig);

/// Checks every chain of `rig` placed in the mesh `shape` was analysed from and `grid`
/// built over, against the shape's structure:
///  - every bone inside its limb along its length (five points per bone; ray parity, so
///    the winding does not matter) -> failed;
///  - a limb chain (head, tail, arm, leg) ends at an extremity of its own (within its
///    branch's first third) -> else failed "ends at no extremity";
///  - the head chain ends at the head, the tail chain at the tail, a leg at a foot, an arm
///    at a hand or a forefoot -> else failed "ends at the tail, not the head";
///  - no two chains end at the same extremity -> both failed;
///  - a left chain lies left of the symmetry plane, a right one right -> else failed;
///  - a chain and its mirror counterpart differ in length by at most 35% -> else warning.
std::vector<ChainReport> checkRigChains(const Rig& rig, const ShapeAnalysis& shape, const TriangleGrid& grid);

/// Turns the whole rig about the origin by the proper rotation `rotation` (heads, tails,
/// the symmetry plane's normal; radii and the plane's offset are unchanged): what putting
/// a mesh's up axis onto +Y does to the rig fitted in the file's frame (rig_ops.cpp).
void rotateRig(Rig& rig, const Eigen::Matrix3f& rotation);

/// What fitRig() did.
struct FitResult {
  Rig rig;  ///< the fitted rig: the template's handles, names, hierarchy and settings in mesh units
  CharacterFrame frame;            ///< the mesh's frame the fit used
  std::vector<ChainReport> chains; ///< every chain, checked (checkRigChains)
  /// Extremities of the mesh no chain took ("foot, right, at (x, y, z)": a scorpion's
  /// other legs) and chains of the template that found no extremity, one sentence each.
  std::vector<std::string> unmatched;
  /// Why the shape could not be read as a character ("no limbs found: ..."), or empty.
  std::string shapeProblem;
  int failedChains() const;
  int warningChains() const;
  /// Whether markers would help: a chain failed, or the frame was a guess.
  bool wantsMarkers() const;
};

/// The rig's symmetry plane of a character frame: through its plane point, normal toward
/// its left (what the fit gives a rig, and Mirror Chain a rig that never set one).
SymmetryPlane symmetryPlaneOf(const CharacterFrame& frame);

/// Fits `templateRig` (authored Y-up, facing +Z, its left side +X) to `mesh` (any pieces,
/// open or closed, either winding) by structure (see the header comment). Throws RigError
/// if the template is invalid or has no handles, MeshIoError-free: a mesh without
/// triangles or limbs gives every limb chain "failed: no limbs found" and the body chains
/// inside the mesh's middle (no joint outside it).
FitResult fitRig(const Rig& templateRig, const Mesh& mesh, const FitOptions& options = {});

}  // namespace posemls
