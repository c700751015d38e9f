#pragma once
// A project's working frame: the mesh file turned +Y up and, when the file is wound
// inside-out, its faces flipped. Everything after loadProjectMesh (the deformer, the GUI's
// camera and grid, fitting, the glTF export) sees the working frame only; the rig and the
// keys are stored in it.

#include <Eigen/Core>

#include "posemls/mesh/mesh.h"
#include "posemls/project/project.h"

namespace posemls {

/// What opening `fileMesh` should do by default: its detected up axis (detectCharacterAxes) and a
/// flip when every piece is inside-out (analyzeOrientation). The GUI asks before flipping.
/// (MeshFrame is in project.h.)
MeshFrame detectMeshFrame(const Mesh& fileMesh);

/// The rotation from the file's frame into the working frame (rotationToYUp).
Eigen::Matrix3f workingFrameRotation(const MeshSource& source);

/// Puts a mesh read from `source`'s file into the working frame, in place.
void toWorkingFrame(Mesh& mesh, const MeshSource& source);

/// Changes a project's frame to `frame`: `working` (the rest mesh in the old working frame)
/// is turned and flipped into the new one, and so are the rig, every key of every clip
/// (translations turned, rotations conjugated; scales are along and across the bones) and
/// the view's target. Returns the world rotation applied.
Eigen::Matrix3f reframeProject(Project& project, Mesh& working, const MeshFrame& frame);

}  // namespace posemls
