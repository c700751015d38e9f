#pragma once
// Private to core: the parts of fitRig (rig_fit.cpp) that live in their own files: the
// alignment of the template to the mesh (rig_fit_alignment.cpp) and the ray probing of the
// mesh's cross-sections (rig_fit_probe.cpp).

#include <Eigen/Core>
#include <cmath>
#include <limits>
#include <string>
#include <vector>

#include "posemls/mesh/geometry.h"
#include "posemls/mesh/mesh.h"
#include "posemls/mesh/mesh_queries.h"
#include "posemls/rig/rig.h"
#include "posemls/rig/rig_fit.h"

namespace posemls::fit_detail {

using Vec3 = Eigen::Vector3f;
using Mat3 = Eigen::Matrix3f;
inline constexpr float kInf = std::numeric_limits<float>::infinity();

// ---- alignment (rig_fit_alignment.cpp) ----------------------------------------------------

/// A candidate alignment of the template to the mesh, and how well it fits.
struct Alignment {
  Mat3 rotation = Mat3::Identity();  ///< template to mesh
  float scale = 1.0f;
  Vec3 translation = Vec3::Zero();
  float inside = 0.0f;   ///< share of the template's sample points inside the mesh
  float covered = 0.0f;  ///< share of the mesh's sample vertices near a template bone
  float up = 0.0f;       ///< the template's up in the mesh, dotted with +Y
  float forward = 0.0f;  ///< the template's forward in the mesh, dotted with +Z
  bool heading = false;  ///< one of the 4 headings about +Y
  /// Geometric mean: a template shrunk into the torso is all inside but covers nothing.
  float score() const { return std::sqrt(inside * covered); }
};

/// The template's frame: side (the symmetry normal), up (+Y made perpendicular to it)
/// and forward (side x up, +Z for the default plane), as the columns of a rotation.
Mat3 templateFrame(const Rig& rig);

/// Bounding box, in frame coordinates, of the body the template expects: each handle's
/// ellipsoid (or sphere) confocal with it whose minor semi-axis is its expected
/// cross-section radius, radius / radiusFraction.
void templateExtent(const Rig& rig, const Mat3& frame, float radiusFraction, Vec3& lo, Vec3& hi);

/// The alignment of `rig` to `mesh` (step 1 of fitRig, see FitOrientation): the candidate
/// frames (the 4 headings about +Y along the mesh's horizontal principal axes and, for
/// FitOrientation::Auto, the right-handed assignments to its principal and coordinate
/// axes), each scaled and placed by bounding box, scored and slid along its forward axis
/// to its best place; then the winner by up, score and facing. Throws RigError (starting
/// with `where`) if the mesh has no area, the template no height, or the mesh is flat
/// along every candidate up axis.
Alignment chooseAlignment(const Rig& rig, const Mesh& mesh, const TriangleGrid& grid, const FitOptions& options,
                          const std::string& where);

// ---- cross-section probing (rig_fit_probe.cpp) ---------------------------------------------

/// What rays cast around a point in the plane perpendicular to an axis found.
struct Section {
  Vec3 shift = Vec3::Zero();   ///< least-squares move to the middle of the closed chords
  int closedPairs = 0;         ///< opposite ray pairs that both left the surface within reach (and were used)
  int openPairs = 0;           ///< pairs with a ray that ran past reach
  float meanHalfChord = 0.0f;  ///< mean (a + b) / 2 over the closed pairs
};

/// Ray casts against the mesh for the fit: cross-sections, finding a limb's direction,
/// bringing a point inside.
class Snapper {
 public:
  Snapper(const TriangleGrid& grid, const FitOptions& options) : grid_(grid), options_(options) {}

  bool inside(const Vec3& p) const { return grid_.contains(p); }

  /// Distance from an inside point along `dir` to where the ray leaves, or infinity past `reach`.
  float exitDistance(const Vec3& p, const Vec3& dir, float reach) const {
    const auto hit = grid_.firstHit(p, dir, reach);
    return hit ? hit->t : kInf;
  }

  /// Casts raysPerSection rays around `axis` at `p` (opposite pairs). The shift moves p
  /// to the middle of the closed chords in the least-squares sense, using only chords at
  /// most twice as long as the shortest: where a limb meets the torso the long chords
  /// run into the torso and would drag the joint there.
  Section section(const Vec3& p, const Vec3& axis, float reach) const;

  /// Moves an inside point to the middle of its cross-section perpendicular to `axis`,
  /// by at most `maxShift` in all. A section with a ray running past `reach` is not a
  /// limb's (it opens into the torso, or along another limb) and leaves the point alone.
  Vec3 centre(Vec3 p, const Vec3& axis, float reach, int iterations, float maxShift) const;

  /// Moves an outside point to the middle of the nearest stretch of the mesh that rays
  /// from it cross (rays around `axis` and along it), else just inside the nearest
  /// surface point. Returns whether `p` ends inside.
  bool bringInside(Vec3& p, const Vec3& axis, float far, float radius) const;

  /// Mean half chord (a + b) / 2 over the `pairs` opposite ray pairs around `axis` at `p`
  /// that both leave the surface within `reach` (`reach` if none do), and in `open` the
  /// share of the 2 * pairs rays that do not.
  float halfChord(const Vec3& p, const Vec3& axis, float reach, int pairs, float& open) const;

  /// The direction from an inside `head` along which a bone of `length` and expected
  /// cross-section radius `expected` fits best. Directions within 60 degrees of `guess`
  /// are sampled about 5 degrees apart; among those whose ray stays inside for `length +
  /// margin` ("free"), the one with the least cost wins: its angle from the guess (1 at
  /// 60 degrees) plus |log(half chord at the bone's middle / expected)| plus twice the
  /// share of rays there that run past `reach`, so a limb of about the right thickness
  /// beats a way into (or along the side of) the torso. If none is free, the one
  /// whose ray runs farthest. `run` gets the free distance along it (<= length + margin).
  Vec3 findDirection(const Vec3& head, const Vec3& guess, float length, float margin, float expected, float reach, float& run,
                     float* costOut = nullptr) const;

 private:
  const TriangleGrid& grid_;
  const FitOptions& options_;
};

// ---- the chain report's retry (rig_chains.cpp) ----------------------------------------------

/// Replaces each failed chain of `rig` by the mirror image, across the rig's symmetry
/// plane, of its counterpart chain where that one did not fail, and keeps it when the
/// mirrored chain passes its checks; `chains` is re-checked after each change. Returns
/// how many chains it fixed.
int mirrorFailedChains(Rig& rig, std::vector<ChainReport>& chains, const TriangleGrid& grid, float radiusFraction);

}  // namespace posemls::fit_detail
