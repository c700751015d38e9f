#pragma once
// A mesh file's up and forward axes read from the character's structure (shape_analysis.h):
// the coordinate axis nearest the frame its feet, symmetry and head give. Where the
// structure finds no ground to stand on (an object, a character lying down), up falls back
// to the flat "ground" side (mesh_up_axis.h's flatSideUpAxis) with a low confidence.

#include "posemls/mesh/mesh_up_axis.h"
#include "posemls/shape/shape_analysis.h"

namespace posemls {

struct CharacterAxes {
  UpAxis up = UpAxis::PosY;
  float upConfidence = 0.0f;       ///< 0 to 1
  UpAxis forward = UpAxis::PosZ;   ///< the axis the character faces (perpendicular to up)
  float forwardConfidence = 0.0f;  ///< 0 to 1
  bool fromStructure = false;      ///< false: up is the flat side's (no feet found)
};

/// The coordinate axis nearest `direction`.
UpAxis nearestAxis(const Eigen::Vector3f& direction);

/// The axes of `mesh` as analysed in `shape`.
CharacterAxes characterAxes(const Mesh& mesh, const ShapeAnalysis& shape);

/// analyseShape, then characterAxes: the mesh's up axis as the project and the CLI take it.
CharacterAxes detectCharacterAxes(const Mesh& mesh);

}  // namespace posemls
