#include "posemls/project/mesh_frame.h"

#include <Eigen/Geometry>

#include "posemls/mesh/mesh_orientation.h"
#include "posemls/rig/rig_fit.h"
#include "posemls/shape/character_axes.h"

namespace posemls {

namespace {

void rotatePositions(Mesh& mesh, const Eigen::Matrix3f& rotation) {
  if (rotation.isIdentity()) return;
  for (Eigen::Vector3f& p : mesh.positions) p = rotation * p;
}

void rotateClip(Clip& clip, const Eigen::Matrix3f& rotation) {
  const Eigen::Quaternionf q(rotation);
  for (auto& [name, track] : clip.tracks) {
    for (TranslationKey& key : track.translation) key.value = rotation * key.value;
    for (RotationKey& key : track.rotation) key.value = (q * key.value * q.conjugate()).normalized();
  }
}

}  // namespace

MeshFrame detectMeshFrame(const Mesh& fileMesh) {
  MeshFrame frame;
  frame.upAxis = detectCharacterAxes(fileMesh).up;
  frame.flipWinding = analyzeOrientation(fileMesh).orientation == SurfaceOrientation::InsideOut;
  return frame;
}

Eigen::Matrix3f workingFrameRotation(const MeshSource& source) { return rotationToYUp(source.upAxis); }

void toWorkingFrame(Mesh& mesh, const MeshSource& source) {
  if (source.flipWinding) flipWinding(mesh);
  rotatePositions(mesh, workingFrameRotation(source));
}

Eigen::Matrix3f reframeProject(Project& project, Mesh& working, const MeshFrame& frame) {
  // Old working frame -> file frame -> new working frame.
  const Eigen::Matrix3f rotation = rotationToYUp(frame.upAxis) * workingFrameRotation(project.mesh).transpose();
  rotatePositions(working, rotation);
  if (frame.flipWinding != project.mesh.flipWinding) flipWinding(working);
  rotateRig(project.rig, rotation);
  for (Clip& clip : project.clips) rotateClip(clip, rotation);
  project.view.target = rotation * project.view.target;
  project.mesh.upAxis = frame.upAxis;
  project.mesh.flipWinding = frame.flipWinding;
  return rotation;
}

}  // namespace posemls
