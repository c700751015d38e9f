#include "document/scene_loading.h"

#include <QDir>
#include <QFileInfo>
#include <filesystem>
#include <utility>

#include "common/eigen_qt.h"
#include "posemls/import/gltf_skin.h"
#include "posemls/mesh/mesh_io.h"
#include "posemls/mesh/mesh_up_axis.h"
#include "posemls/project/mesh_frame.h"
#include "posemls/rig/rig_ops.h"
#include "posemls/shape/character_axes.h"
#include "posemls/shape/shape_analysis.h"

namespace posemls::ui {

std::unique_ptr<Project> emptyProject() { return std::make_unique<Project>(newProject(Rig{})); }

DisplayBuffers prepareDisplay(const Mesh& mesh, bool withProxySource) {
  DisplayBuffers display;
  display.normalIndex = VertexNormals(mesh.triangles, mesh.positions, /*weldSeams=*/true);  // pieces shade as one surface
  display.positions = mesh.positions;
  display.normalIndex.compute(display.positions, display.normals);
  if (withProxySource) display.proxySource = std::make_shared<const Mesh>(mesh);
  return display;
}

namespace {

/// `forward` with its +Y part removed, unit; +Z when nothing is left.
Eigen::Vector3f levelForward(Eigen::Vector3f forward) {
  forward.y() = 0.0f;
  return forward.norm() > 1e-3f ? Eigen::Vector3f(forward.normalized()) : Eigen::Vector3f::UnitZ();
}

}  // namespace

Eigen::Vector3f characterForward(const Mesh& mesh) {
  const ShapeAnalysis shape = analyseShape(mesh);
  return shape.problem.empty() ? levelForward(shape.frame.forward) : Eigen::Vector3f::UnitZ();
}

LoadedScene readMeshScene(const QString& path, const ProgressCallback& progress) {
  LoadedScene scene;
  reportProgress(progress, 0.0);
  scene.mesh = loadMesh(toPath(path));  // throws MeshIoError naming the file
  reportProgress(progress, 0.6);
  // Shown +Y up from the start; a flip is the window's question (meshFileOpened).
  scene.project = emptyProject();
  const ShapeAnalysis shape = analyseShape(scene.mesh);
  scene.project->mesh.upAxis = characterAxes(scene.mesh, shape).up;
  toWorkingFrame(scene.mesh, scene.project->mesh);
  scene.forward = levelForward(workingFrameRotation(scene.project->mesh) * shape.frame.forward);
  reportProgress(progress, 0.7);
  scene.report = reportMesh(scene.mesh);  // the status bar and the flip question read it at once
  scene.display = prepareDisplay(scene.mesh);
  reportProgress(progress, 1.0);
  scene.meshPath = QFileInfo(path).absoluteFilePath();
  scene.displayName = QFileInfo(path).fileName();
  scene.meshFile = true;
  return scene;
}

LoadedScene readSkinScene(const QString& path, std::vector<std::string>& notes, const ProgressCallback& progress) {
  LoadedScene scene = readMeshScene(path, progressStage(progress, 0.0, 0.3));
  SkinImport imported = importGltfSkin(toPath(path), workingFrameRotation(scene.project->mesh));
  Project& p = *scene.project;
  p.rig = std::move(imported.rig);
  p.deformation.weights = weightOptionsFor(p.rig, p.deformation.weights);
  if (!imported.clips.empty()) p.clips = std::move(imported.clips);
  p.activeClip = 0;
  notes = std::move(imported.notes);
  scene.deformer = std::make_shared<Deformer>(scene.mesh, p.rig.deformationHandles(), p.deformation, progressStage(progress, 0.4, 1.0));
  return scene;
}

LoadedScene readProjectScene(Project project, const QString& path, bool acceptChangedMesh, bool modified,
                             const ProgressCallback& progress) {
  // Everything is read and checked before the document changes: a bad file leaves it as it was.
  LoadedScene scene;
  scene.project = std::make_unique<Project>(std::move(project));
  reportProgress(progress, 0.0);
  scene.mesh = loadProjectMesh(*scene.project, toPath(path), acceptChangedMesh);
  reportProgress(progress, 0.3);
  const Project& p = *scene.project;
  if (!p.rig.handles.empty())
    scene.deformer =
        std::make_shared<Deformer>(scene.mesh, p.rig.deformationHandles(), p.deformation, progressStage(progress, 0.3, 0.9));
  scene.report = reportMesh(scene.mesh);
  scene.forward = characterForward(scene.mesh);  // Front and Side views face the character
  scene.display = prepareDisplay(scene.mesh);
  reportProgress(progress, 1.0);
  if (!p.mesh.builtinFigure) {
    const QString stored = toQString(std::filesystem::path(p.mesh.path));
    const QString meshPath = QFileInfo(stored).isAbsolute() ? stored : QFileInfo(path).absoluteDir().absoluteFilePath(stored);
    scene.meshPath = QDir::cleanPath(meshPath);
  }
  scene.filePath = QFileInfo(path).absoluteFilePath();
  scene.displayName = QFileInfo(path).fileName();
  scene.modified = modified;
  return scene;
}

}  // namespace posemls::ui
