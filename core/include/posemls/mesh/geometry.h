#pragma once
// The geometry every part shares: the nearest point of a segment (2D and 3D), the nearest
// rotation to a matrix, and probing a mesh's cross-section with rays (a limb's centre and
// radius about an axis, a ray's first passage through the mesh). One place, so the rig
// fit, the shape analysis, the rig tool and picking measure alike.

#include <Eigen/Core>
#include <algorithm>
#include <optional>

#include "posemls/mesh/mesh_queries.h"

namespace posemls {

/// Where the point of segment a-b nearest `p` lies: t in [0, 1] from a to b (0 for a
/// segment of zero length).
template <class Vector>
float segmentParameter(const Vector& p, const Vector& a, const Vector& b) {
  const Vector ab = b - a;
  const float length2 = ab.squaredNorm();
  return length2 > 0.0f ? std::clamp((p - a).dot(ab) / length2, 0.0f, 1.0f) : 0.0f;
}

/// The point of segment a-b nearest `p`.
template <class Vector>
Vector closestPointOnSegment(const Vector& p, const Vector& a, const Vector& b) {
  return a + segmentParameter(p, a, b) * (b - a);
}

/// Distance from `p` to segment a-b.
template <class Vector>
float distanceToSegment(const Vector& p, const Vector& a, const Vector& b) {
  return (p - closestPointOnSegment(p, a, b)).norm();
}

/// The rotation of the polar decomposition of `m` (nearest rotation; identity if `m` is zero).
Eigen::Matrix3f nearestRotation(const Eigen::Matrix3f& m);

/// Two unit vectors perpendicular to unit `axis` and to each other.
void perpendicularBasis(const Eigen::Vector3f& axis, Eigen::Vector3f& u, Eigen::Vector3f& v);

/// What opposite ray pairs cast from a point in the plane across an axis found.
struct CrossSection {
  Eigen::Vector3f shift = Eigen::Vector3f::Zero();  ///< least-squares move to the middle of the closed chords
  int closedPairs = 0;         ///< pairs that both left the surface within reach (and were used for the shift)
  int openPairs = 0;           ///< pairs with a ray that ran past reach
  float meanHalfChord = 0.0f;  ///< mean (a + b) / 2 over the pairs that closed
};

/// Casts `pairs` opposite ray pairs around unit `axis` from `p` (evenly over half a turn),
/// each to where it first leaves the surface within `reach`. The shift moves p to the
/// middle of the closed chords in the least-squares sense, using only chords at most
/// twice as long as the shortest: where a limb meets the torso the long chords run into
/// the torso and would drag the point there.
CrossSection probeCrossSection(const TriangleGrid& grid, const Eigen::Vector3f& p, const Eigen::Vector3f& axis, float reach,
                               int pairs = 4);

/// A limb's radius at `p` across `axis`: probeCrossSection's mean half chord, `fallback`
/// when p is outside or no pair closes within `reach`.
float sectionRadius(const TriangleGrid& grid, const Eigen::Vector3f& p, const Eigen::Vector3f& axis, float reach, float fallback);

/// A stretch of a ray inside the mesh.
struct MeshPassage {
  Eigen::Vector3f entry = Eigen::Vector3f::Zero();
  Eigen::Vector3f exit = Eigen::Vector3f::Zero();
  Eigen::Vector3f middle() const { return 0.5f * (entry + exit); }
  /// Half the chord: about the limb's radius there.
  float halfChord() const { return 0.5f * (exit - entry).norm(); }
};

/// The first stretch of the ray `origin + t dir` (unit dir) inside the mesh: from its first
/// crossing to its second, or from the origin to the first when the origin is inside, by
/// ray parity, whatever the faces' winding. nullopt if it misses the mesh or grazes an
/// open surface.
std::optional<MeshPassage> firstPassage(const TriangleGrid& grid, const Eigen::Vector3f& origin, const Eigen::Vector3f& dir);

}  // namespace posemls
