#pragma once
// Fitting a template rig (rigs/biped.json, rigs/quadruped.json, ...) to a mesh: align it
// by principal axes and bounding box, then snap every joint into the middle of the
// mesh's cross-section there.

#include <Eigen/Core>
#include <optional>
#include <string>
#include <vector>

#include "posemls/mesh/mesh.h"
#include "posemls/mesh/mesh_queries.h"
#include "posemls/mesh/mesh_up_axis.h"
#include "posemls/rig/rig.h"

namespace posemls {

/// How fitRig() finds the mesh's orientation.
enum class FitOrientation {
  /// Candidate frames map the template's side, up and forward axes onto the mesh's
  /// principal axes and onto its coordinate axes (every right-handed assignment, 48),
  /// plus the 4 headings about +Y along the mesh's horizontal principal axes. Each is
  /// scaled and placed by bounding box, slid across and along to its best place, and
  /// scored by the geometric mean of the share of the template's sample points inside the
  /// mesh and the share of the mesh's vertices near a template bone (a template shrunk
  /// into the torso is all inside but covers nothing). Among the candidates within
  /// FitOptions::orientationTolerance of the best, the one whose up is nearest +Y wins
  /// (a Y-up mesh keeps Y up exactly, even where its principal axes lean, as a hunched
  /// armadillo's do by 15 degrees), and with that up the best score, unless one facing +Z
  /// rather than -Z scores within 5% of it (and facing +Z, exactly +Z within 5%: a mesh
  /// authored in the template's frame keeps it). A mesh that is not Y-up has no preferred
  /// facing: a nearly front-back symmetric one may come out facing backwards (its .L
  /// and .R then swapped).
  Auto,
  /// The mesh is Y-up like the templates: only the 4 headings about +Y along the mesh's
  /// horizontal principal axes are tried.
  YUp,
};

struct FitOptions {
  FitOrientation orientation = FitOrientation::Auto;  ///< see FitOrientation
  /// The mesh's up axis, when known (detectUpAxis() or the user's choice): the mesh is
  /// turned so it points +Y, fitted with FitOrientation::YUp (only headings about up are
  /// tried), and the rig turned back into the mesh's frame. Unset: `orientation` decides.
  std::optional<UpAxis> up;
  /// How far (a fraction of the best score) a candidate orientation may trail the best
  /// one and still win by keeping the template's up axis.
  float orientationTolerance = 0.25f;
  /// Re-aim each bone along the mesh's limb, so a limb held differently from the
  /// template's (a T-pose against an A-pose) is followed: from its head, directions within
  /// 60 degrees of where the template (turned with the parent) points are tried, and the
  /// one whose ray stays inside for the bone's length, with a cross-section near the
  /// expected thickness and closest to the template's direction, wins; a head hanging off
  /// its parent (a shoulder) may also slide along the parent to where that works best. Off:
  /// each bone keeps the template's direction (turned with its parent) and is only centred.
  bool followLimbs = true;
  /// Centring passes over all joints after the bones are placed: each casts rays in the
  /// plane perpendicular to the joint's bones and moves it to the middle of the cross-section.
  int centringIterations = 3;
  int raysPerSection = 16;  ///< rays cast around each cross-section (even, >= 4)
  /// A ray longer than this many (scaled) template radii is "open": it ran into the torso
  /// or along a limb. A cross-section with an open ray is not a limb's and does not move
  /// its joint (what keeps a shoulder from being dragged down into the chest), and in
  /// the direction search it costs.
  float sectionReach = 4.0f;
  /// Each fitted radius is this fraction of the mesh's cross-section radius around the
  /// bone (the smallest mean half chord over its quarter, middle and three-quarter
  /// points). The template's radii are read the same way: a bone expects a cross-section
  /// of radius / radiusFraction.
  float radiusFraction = 0.6f;
};

/// How one chain of the fitted rig came out.
enum class ChainStatus { Placed, Warnings, Failed };
/// "placed", "placed with warnings", "failed".
const char* chainStatusName(ChainStatus status);

/// A chain: a run of handles from a root or a branching point to the next branching
/// point or a leaf (hips; spine, chest; upper_arm.L, forearm.L, hand.L; ...).
struct ChainReport {
  std::string name;          ///< its first handle's name
  std::vector<int> handles;  ///< indices into the rig, parents first
  ChainStatus status = ChainStatus::Placed;
  std::vector<std::string> problems;      ///< why it failed or warns, one sentence each
  std::vector<std::string> failedJoints;  ///< "hand.R tail": the joints to look at
  std::string retry;                      ///< what the fit did to place it ("mirrored from upper_arm.L"), or empty
};

/// The chains of `rig` (see ChainReport), parents' chains first.
std::vector<std::vector<int>> rigChains(const Rig& rig);

/// Checks every chain of a rig placed in the mesh `grid` was built over:
///  - every joint inside (ray parity, so the winding does not matter) -> failed;
///  - the end joint of a chain lying in another chain's limb (within that bone's expected
///    cross-section radius, radius / radiusFraction, of its axis), or the ends of two
///    chains within their radii of each other -> both failed ("shares a limb with ...");
///  - a leaf chain lying in no limb (the mesh round the middle of its longest bone wider
///    than 0.6 of the chain's length in most directions: a ball, a block) -> failed;
///  - a bone whose middle or quarter points leave the mesh -> warning;
///  - a leaf chain whose end joint stops short of its limb's extremity (the ray on along
///    the last bone runs more than its length or three expected radii inside) -> warning.
std::vector<ChainReport> checkRigChains(const Rig& rig, const TriangleGrid& grid, float radiusFraction = 0.6f);

/// Turns the whole rig about the origin by the proper rotation `rotation` (heads, tails,
/// the symmetry plane's normal; radii and the plane's offset are unchanged): what putting
/// a mesh's up axis onto +Y does to the rig fitted in the file's frame (rig_ops.cpp).
void rotateRig(Rig& rig, const Eigen::Matrix3f& rotation);

/// What fitRig() did.
struct FitResult {
  Rig rig;  ///< the fitted rig: the template's handles, names, hierarchy and settings in mesh units
  /// The alignment, template to mesh: x_mesh = scale * rotation * x_template + translation.
  Eigen::Matrix3f rotation = Eigen::Matrix3f::Identity();
  float scale = 1.0f;
  Eigen::Vector3f translation = Eigen::Vector3f::Zero();
  float alignmentInside = 0.0f;   ///< share of the template's sample points inside the mesh after the alignment
  float alignmentCovered = 0.0f;  ///< share of the mesh's vertices within 3 radii of an aligned bone
  int joints = 0;                 ///< distinct joints (a head glued to its parent's tail counts once)
  /// Joints the snapping moved by more than 1% of the mesh's height from where the
  /// alignment put them.
  int jointsMoved = 0;
  /// Joints left outside the mesh (by winding number), as "hand.L tail"; empty when every
  /// joint was placed inside.
  std::vector<std::string> outside;
  /// Every chain, checked (checkRigChains) after the retries: a failed chain was first
  /// replaced by the mirror image of its counterpart across the symmetry plane where that
  /// one was placed, and, if chains still failed, the whole fit was tried with the other
  /// orientation search (FitOrientation::Auto for a given up axis, the detected up axis for
  /// Auto); the result with fewer failed chains is kept.
  std::vector<ChainReport> chains;
  int failedChains() const;
  int warningChains() const;
  /// What was retried, in order ("orientation auto: 1 chain still failed"), for the CLI's log.
  std::vector<std::string> retries;
};

/// Fits `templateRig` (authored Y-up, facing +Z, its symmetry plane its side axis) to
/// `mesh`, a closed triangle mesh:
///  1. alignment: the rotation from the template's frame to the mesh's principal axes
///     (see FitOrientation), a uniform scale that matches the template's height (the
///     extent along up of the body it expects: its ellipsoids widened to radius /
///     radiusFraction) to the mesh's, and a translation that puts the template's bottom on
///     the mesh's and its thickness-weighted middle on the mesh's area centroid across and
///     along, then slides it to where it fits best;
///  2. snapping, parents first: a root's head is brought inside and centred in its
///     cross-section; a head not glued to its parent's tail moves rigidly with the parent
///     (and may slide along it, see followLimbs); each tail is then placed along the
///     bone's best direction (followLimbs), stopping short of the surface so the bone
///     stays inside, and centred in its cross-section;
///  3. `centringIterations` passes centring every joint in the plane perpendicular to
///     the bones that meet there (glued heads move with their parents' tails; heads
///     hanging off a parent stay); a joint moves at most one expected cross-section
///     radius in all, and not where its section opens into the torso (sectionReach);
///  4. every joint is checked by winding number, one still outside is moved inside along
///     rays from it if possible and otherwise reported in FitResult::outside;
///  5. radii: `radiusFraction` of the local cross-section radius.
/// Ray casts go through a TriangleGrid over the mesh (mesh_queries.h). The symmetry plane
/// is carried along; names, parents, mirrors, colours and settings are the template's.
/// Throws RigError if the template is invalid or has no handles, or the mesh has no
/// triangles, or an option is out of range.
FitResult fitRig(const Rig& templateRig, const Mesh& mesh, const FitOptions& options = {});

}  // namespace posemls
