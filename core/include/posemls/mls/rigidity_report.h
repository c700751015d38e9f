#pragma once
// How well a posed mesh follows its bones (docs/DEFORMATION.md): per posed part, how far
// its vertices follow the bone's transform and how much the part's own edges change;
// over the mesh, the edge-length change and the triangles that flipped.

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <span>
#include <string>
#include <vector>

#include "posemls/mesh/mesh.h"
#include "posemls/mls/handle.h"
#include "posemls/mls/weights.h"

namespace posemls {

/// One handle the pose moves, over the vertices whose largest weight is that handle.
struct PartRigidity {
  std::string handle;
  int index = -1;            ///< in the rig's handle order
  std::size_t vertices = 0;  ///< vertices the handle owns
  /// 1 - mean |v' - X v| / mean |X v - v|, X the bone's posed world transform: 1 follows
  /// the bone exactly, 0 stays at rest.
  double follow = 0.0;
  double boneAngleDegrees = 0.0;    ///< rotation angle of X
  double fittedAngleDegrees = 0.0;  ///< rotation angle of the best rigid fit of the part's vertices
  double angleErrorDegrees = 0.0;   ///< angle between that fitted rotation and X's
  double edgeChangeMean = 0.0;      ///< relative length change of edges with both ends in the part
  double edgeChangeP95 = 0.0;
  /// p95 over the part's middle: its own edges whose ends both lie in the middle half of
  /// the bone (lambda in [0.25, 0.75]), away from both joints; all own edges for a point.
  double midEdgeChangeP95 = 0.0;
};

struct RigidityReport {
  std::vector<PartRigidity> parts;  ///< the moved handles, rig order
  std::size_t edges = 0;
  double edgeChangeMean = 0.0, edgeChangeP95 = 0.0, edgeChangeP99 = 0.0, edgeChangeMax = 0.0;
  std::size_t triangles = 0;
  /// Triangles whose deformed normal turns more than 90 degrees from their rest normal
  /// carried by the rotation their weights blend (their vertices' weights times their
  /// handles' posed rotations, made a rotation), or that collapse to zero area.
  std::size_t flippedTriangles = 0;
  double meanFollow() const;
  double worstFollow() const;  ///< 1 if no part moves
};

/// The triangles (indices into rest.triangles) the report counts as flipped; the same
/// sizes as rigidityReport's arguments (not checked here).
std::vector<std::size_t> flippedTriangles(const Mesh& rest, const std::vector<Eigen::Vector3f>& deformed,
                                          const std::vector<Eigen::Affine3f>& globals, const HandleWeights& weights);

/// The report of `deformed` (the rest mesh's vertex order) against `rest` moved by the
/// handles' posed world transforms `globals` (rig/pose.h's globalTransforms, one per
/// handle); `weights` says which handle owns each vertex. Throws SolveError if the sizes disagree.
RigidityReport rigidityReport(const Mesh& rest, const std::vector<Eigen::Vector3f>& deformed, std::span<const Handle> handles,
                              const std::vector<Eigen::Affine3f>& globals, const HandleWeights& weights);

}  // namespace posemls
