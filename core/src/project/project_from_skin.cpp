// A project from a rigged glTF file: the rig and the clips the file brings (issue 35).

#include "posemls/import/gltf_skin.h"
#include "posemls/project/mesh_frame.h"
#include "posemls/project/project.h"
#include "posemls/rig/rig_ops.h"

namespace posemls {

Project newProjectFromSkin(const std::filesystem::path& meshPath, const std::filesystem::path& projectPath, std::optional<UpAxis> up,
                           std::optional<bool> flip, std::vector<std::string>* notes) {
  Project project = newProject(meshPath, Rig{}, projectPath, up, flip);
  SkinImport imported = importGltfSkin(meshPath, workingFrameRotation(project.mesh), 30.0);
  project.rig = std::move(imported.rig);
  project.deformation.weights = weightOptionsFor(project.rig, project.deformation.weights);
  if (!imported.clips.empty()) project.clips = std::move(imported.clips);
  project.activeClip = 0;
  if (notes) *notes = std::move(imported.notes);
  return project;
}

}  // namespace posemls
