#pragma once
// What a character mesh's shape says about its skeleton, from geodesic distance on its
// surface (the shape graph: welded, bridged, specks left out): its extremities (limb
// tips, head, tail) as local maxima of the average geodesic distance, each one's branch
// (the cross-sections' centres and radii from the tip back to where the limb meets the
// body: rings of equal geodesic distance from the tip), and the character's frame: up
// from the ground its feet stand on, the side axis from its mirror symmetry, forward
// toward its head (a quadruped's thicker end) or its toes (a biped's). Each with a
// confidence. Works in any pose, on pieces, open meshes, quads and either winding.

#include <Eigen/Core>
#include <string>
#include <vector>

#include "posemls/base/progress.h"
#include "posemls/mesh/mesh.h"
#include "posemls/shape/shape_graph.h"

namespace posemls {

/// What an extremity is, once the frame is known.
enum class ExtremityRole {
  Other,  ///< an ear, a horn, a finger: a tip no template chain expects
  Head,
  Tail,
  Foot,   ///< a leg's tip on the ground (a quadruped's four, a biped's two)
  Hand,   ///< an arm's tip off the ground, to one side (a biped's)
};
/// "other", "head", "tail", "foot", "hand".
const char* extremityRoleName(ExtremityRole role);

/// One cross-section of a branch: a ring of surface at equal geodesic distance from the tip.
struct BranchSample {
  Eigen::Vector3f centre = Eigen::Vector3f::Zero();  ///< the ring's centroid: the limb's axis
  float radius = 0.0f;                               ///< the ring's mean distance from its centre
  float distance = 0.0f;                             ///< geodesic distance of the ring from the tip
};

struct Extremity {
  Eigen::Vector3f position = Eigen::Vector3f::Zero();  ///< the tip on the surface
  std::uint32_t node = 0;                              ///< its shape-graph node
  float strength = 0.0f;  ///< its average geodesic distance, 0 at the body's centre to 1 at the farthest tip
  ExtremityRole role = ExtremityRole::Other;
  int side = 0;           ///< +1 left, -1 right, 0 on the symmetry plane (after the frame)
  bool front = false;     ///< a foot nearer the head than the body's middle (a quadruped's forelegs)
  /// The limb from the tip (first) back to where it meets the body (last): where the
  /// rings' radius jumps, they split, or the body's centre is reached.
  std::vector<BranchSample> branch;
  float length() const { return branch.empty() ? 0.0f : branch.back().distance; }
  /// The largest ring radius over the branch's first third from the tip (a head's skull;
  /// a tail stays thin there).
  float thickness() const;
};

/// The character's axes, orthonormal and right-handed: left = up x forward.
struct CharacterFrame {
  Eigen::Vector3f up = Eigen::Vector3f::UnitY();
  Eigen::Vector3f forward = Eigen::Vector3f::UnitZ();
  Eigen::Vector3f left = Eigen::Vector3f::UnitX();
  Eigen::Vector3f planePoint = Eigen::Vector3f::Zero();  ///< a point of the symmetry plane (normal: left)
  float upConfidence = 0.0f;       ///< 0: a guess (no ground, or two grounds as good), 1: sure
  float forwardConfidence = 0.0f;  ///< the same for forward's sign and direction
  int groundTips = 0;              ///< extremities standing on the ground under `up`
};

struct ShapeOptions {
  ShapeGraphOptions graph;
  int agdSources = 48;              ///< farthest-point sources of the average geodesic distance
  float tipRadius = 0.12f;          ///< a tip is the largest AGD within this share of the shape's geodesic diameter
  float minStrength = 0.4f;         ///< weaker local maxima (bumps, a belly) are not extremities
  /// A tip's average geodesic distance is at least this many times the centre's: a ball's
  /// or a blob's bumps (all about as far as the centre) are no limbs.
  float minProtrusion = 1.2f;
};

struct ShapeAnalysis {
  ShapeGraph graph;
  std::vector<float> agd;                     ///< per node: the average geodesic distance
  std::vector<char> inBody;                   ///< per node: in the main (largest, bridged) component
  Eigen::Vector3f centre = Eigen::Vector3f::Zero();  ///< the body's centre: least average geodesic distance
  std::vector<Extremity> extremities;         ///< strongest first
  CharacterFrame frame;
  float height = 0.0f;                        ///< extent along frame.up
  float diameter = 0.0f;                      ///< the largest geodesic distance found
  /// Why the shape has no usable structure ("no limbs found: ..."), empty otherwise.
  std::string problem;

  /// The extremity of `role` (on `side` for feet and hands, the front ones when `front`),
  /// or -1.
  int find(ExtremityRole role, int side = 0, bool front = false) const;
};

/// Analyses `mesh` (see the header comment). O(#V + #F) for the graph, then a fixed cost
/// in the graph's size: well under a second at a million vertices. Never throws for a
/// shape without limbs (a sphere, a sheet, one triangle): `problem` says so. Cancelled
/// when `progress` returns false.
ShapeAnalysis analyseShape(const Mesh& mesh, const ShapeOptions& options = {}, const ProgressCallback& progress = {});

}  // namespace posemls
