#pragma once
// Which way a mesh's faces are wound: outward (counter-clockwise seen from outside, what
// normals, winding-number inside tests and the renderer expect), inside-out (every face
// flipped, as some scans and mirrored exports are), or mixed; and turning it outward.

#include <cstddef>
#include <string>
#include <vector>

#include "posemls/mesh/mesh.h"

namespace posemls {

enum class SurfaceOrientation {
  Outward,       ///< every piece encloses positive volume and its faces agree along shared edges
  InsideOut,     ///< every piece encloses negative volume (all faces flipped)
  Mixed,         ///< some pieces one way, some the other, or a piece whose faces disagree
  Undetermined,  ///< no faces, or no piece encloses volume (a flat sheet)
};

/// "outward", "inside-out", "mixed", "undetermined" (the CLI's and the JSON's words).
const char* orientationName(SurfaceOrientation orientation);

/// One piece: faces joined through edges shared by exactly two faces.
struct PieceOrientation {
  std::size_t faces = 0;
  /// Volume enclosed, measured from the piece's area centroid so a piece with a hole
  /// (a scan's missing bottom) still gives its sign; positive when wound outward.
  double signedVolume = 0.0;
  /// Two-face edges whose faces run the same way along them (0 for a consistently wound piece).
  std::size_t disagreeingEdges = 0;
  SurfaceOrientation orientation = SurfaceOrientation::Undetermined;
};

struct OrientationReport {
  SurfaceOrientation orientation = SurfaceOrientation::Undetermined;  ///< of the whole mesh
  std::vector<PieceOrientation> pieces;                               ///< largest first
  std::size_t outwardPieces = 0, insideOutPieces = 0, mixedPieces = 0, flatPieces = 0;
  std::size_t disagreeingEdges = 0;
};

/// The orientation of every piece and of the mesh, in O(V + F): edges are gathered per
/// lower vertex (no global sort), pieces by union-find. A piece is undetermined when
/// |volume| is below 1e-3 of area^1.5 (a sphere's is 0.094 area^1.5). Throws
/// posemls::Error if a triangle indexes past the positions.
/// Reads the welded topology (weld.h): a mesh split along seams is one piece.
OrientationReport analyzeOrientation(const Mesh& mesh);
/// The same over a topology already welded (weldedTopology's result).
OrientationReport analyzeWeldedOrientation(const Mesh& topology);

/// Reverses the winding of every face.
void flipWinding(Mesh& mesh);

/// Makes every piece's faces agree along its shared edges (a walk from its largest
/// agreeing patch) and every piece that encloses negative volume outward. Returns the
/// number of faces flipped. Flat pieces are only made consistent. Pieces are those of the
/// welded topology; the faces keep their own vertices.
std::size_t orientOutward(Mesh& mesh);

/// One line: "outward", "inside-out (every face wound the wrong way)",
/// "mixed: 2 pieces outward, 1 inside-out, 14 edges whose faces disagree".
std::string describeOrientation(const OrientationReport& report);

}  // namespace posemls
