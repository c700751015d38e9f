#pragma once
// A validation report of a mesh: counts a user checks before rigging it.

#include <string>
#include <vector>

#include "posemls/mesh/mesh.h"
#include "posemls/mesh/mesh_orientation.h"

namespace posemls {

struct MeshReport {
  std::size_t vertices = 0;
  std::size_t faces = 0;
  std::size_t weldedVertices = 0;    ///< vertices at another's position (weld.h): one vertex for the counts below
  std::size_t components = 0;        ///< connected components over faces (unused vertices not counted)
  std::size_t boundaryEdges = 0;     ///< edges with exactly one incident face
  std::size_t nonManifoldEdges = 0;  ///< edges with three or more incident faces
  std::size_t degenerateFaces = 0;   ///< faces of zero area (repeated index or collinear corners;
                                     ///< |(b-a) x (c-a)| <= FLT_EPSILON * longest edge^2, in double)
  std::size_t unusedVertices = 0;    ///< vertices no face uses
  BoundingBox bounds;
  /// Which way the faces are wound, per piece and overall (mesh_orientation.h).
  OrientationReport orientation;
};

/// Computes the report in O(V log V + F log F), over the welded topology (weld.h: a file
/// split along seams is one surface): faces are connected when they share a vertex
/// (union-find); edges are counted by sorting 64-bit vertex-pair keys, and a face's edge
/// from a vertex to itself (a repeated index) is not an edge.
/// Throws posemls::Error if a triangle index is out of range.
MeshReport reportMesh(const Mesh& mesh);

/// What a user should know before rigging the mesh, one line each ("214 boundary edges:
/// the surface has holes", "the surface is inside-out ..."); empty for a clean closed mesh.
/// The CLI prints them as warnings, the GUI in its open-file report.
std::vector<std::string> reportWarnings(const MeshReport& report);

/// The report as human-readable lines ("vertices: 43,243" ...).
std::string formatReport(const MeshReport& report);

/// The report as a JSON object text (numbers as numbers, bounds as [x,y,z] arrays).
std::string reportToJson(const MeshReport& report);

}  // namespace posemls
