#pragma once
// The bundled example character, generated in code so the app needs no external file.

#include <Eigen/Core>
#include <string>
#include <vector>

#include "posemls/mesh/mesh.h"

namespace posemls {

struct FigureOptions {
  /// Marching-cubes cells along the figure's height (1.8 / resolution is the cell size);
  /// the default gives ~30k vertices, and the count grows with its square. Accepted range
  /// [64, 400]: below ~54 the fingers are thinner than a cell and come apart (below ~80
  /// the fingertips are already coarse, a few triangles folding there), and 400 (~290k
  /// vertices) already samples a 190 MB grid.
  int resolution = 128;
  /// Rounds of tangential smoothing after marching cubes: each moves every vertex
  /// halfway towards the centroid of its neighbours within the tangent plane, then back
  /// onto the surface, which evens out marching cubes' slivers (smallest angle ~0.05
  /// degrees raw, ~20 after 6 rounds). 0 keeps marching cubes' output as it is.
  int relaxIterations = 6;
  /// Threads for sampling and smoothing; 0 uses one per hardware core.
  int threads = 0;
};

/// A closed, single-piece, smooth biped (head, torso, two arms, two legs, a tail),
/// Y-up, feet at y = 0, about 1.8 units tall, facing +Z, arms out to +-X in a relaxed
/// A-pose. The zero set of a smooth union (polynomial smooth-min) of tapered capsules
/// and ellipsoids, its soles cut flat at y = 0, polygonised by marching cubes and then
/// smoothed tangentially (see FigureOptions).
///
/// The mesh is watertight, edge- and vertex-manifold, one connected piece, oriented
/// counter-clockwise seen from outside, with no unused vertices and no zero-area
/// triangles; its vertices lie on the zero set of figureField() to within a small
/// fraction of the cell size. The result depends only on `options` (the thread count
/// changes nothing). Throws std::invalid_argument if resolution is outside [64, 400]
/// or relaxIterations < 0.
Mesh makeFigure(const FigureOptions& options = {});

/// One bone of the figure's skeleton: a tapered capsule of the figure's field, which
/// runs from `head` (radius `radius`) to `tail` (radius `tailRadius`). Both ends lie
/// inside the surface. Units are the figure's (metres, Y up, facing +Z).
struct FigureBone {
  std::string name;      ///< Blender-style: "spine", "upper_arm.L", "tail.001"; .L is on +X
  Eigen::Vector3f head;  ///< the joint at the parent end
  Eigen::Vector3f tail;  ///< the joint at the child end
  float radius;          ///< capsule radius at the head
  float tailRadius;      ///< capsule radius at the tail
  std::string parent;    ///< name of the parent bone; empty for the root ("spine")
};

/// The figure's skeleton, parents before children: spine (the root, at the hips),
/// chest, neck, head; shoulder, upper_arm, forearm, hand; thigh, shin, foot (each .L
/// and .R, mirrored in x); tail, tail.001, tail.002, tail.003. Rig templates are built
/// from it; it does not depend on the resolution.
std::vector<FigureBone> figureSkeleton();

/// The figure's implicit field at `p`: about the signed distance to its surface in
/// metres (negative inside, gradient length ~1 near the surface). makeFigure()
/// polygonises its zero set. Safe to call from several threads.
float figureField(const Eigen::Vector3f& p);

}  // namespace posemls
