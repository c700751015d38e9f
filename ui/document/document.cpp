// The document's files: opening projects and meshes, importing a mesh, saving.
// Scene editing is in document_edit.cpp.

#include "document/document.h"

#include <QDir>
#include <QFileInfo>
#include <QStringList>
#include <utility>

#include "common/eigen_qt.h"
#include "document/display_state.h"
#include "document/scene_loading.h"
#include "document/snapshot_command.h"
#include "document/weights_service.h"
#include "posemls/base/errors.h"
#include "posemls/figure/figure.h"
#include "posemls/mesh/mesh_io.h"
#include "posemls/mesh/mesh_up_axis.h"
#include "posemls/project/mesh_frame.h"
#include "posemls/shape/character_axes.h"
#include "posemls/rig/rig_ops.h"

namespace posemls::ui {

namespace {

QString meshExtensionList(const QString& prefix, const QString& separator) {
  QStringList list;
  for (const auto& extension : supportedMeshExtensions()) list << prefix + QString::fromStdString(extension);
  return list.join(separator);
}

}  // namespace

Document::Document(QObject* parent)
    : QObject(parent), project_(emptyProject()), weights_(new WeightsService(this)), display_(new DisplayState(this)) {
  connect(weights_, &WeightsService::ready, this, &Document::weightsReady);
  connect(display_, &DisplayState::failed, this, &Document::errorOccurred);
}

Document::~Document() = default;

Document::FileKind Document::fileKind(const QString& path) {
  const QString suffix = QLatin1Char('.') + QFileInfo(path).suffix().toLower();
  for (const auto& extension : supportedMeshExtensions()) {
    if (suffix == QLatin1String(extension.data(), qsizetype(extension.size()))) return FileKind::Mesh;
  }
  if (suffix == QLatin1String(".posemls")) return FileKind::Project;
  return FileKind::Unknown;
}

QString Document::openFileFilter() {
  return tr("Projects and meshes (*.posemls %1);;Projects (*.posemls);;Meshes (%1);;All files (*)")
      .arg(meshExtensionList("*", " "));
}

QString Document::meshFileFilter() { return tr("Meshes (%1);;All files (*)").arg(meshExtensionList("*", " ")); }

void Document::open(const QString& path) {
  switch (fileKind(path)) {
    case FileKind::Mesh: openMesh(path); return;
    case FileKind::Project: openProject(path); return;
    case FileKind::Unknown: break;
  }
  throw Error("cannot open '" + path.toStdString() +
              "': unknown file type (expected a .posemls project or a mesh: " + meshExtensionList("", " ").toStdString() + ")");
}

void Document::openMesh(const QString& path) { installScene(readMeshScene(path)); }

void Document::openProject(const QString& path) { openLoadedProject(loadProject(toPath(path)), path); }

void Document::openLoadedProject(Project loaded, const QString& path, bool acceptChangedMesh, bool modified) {
  installScene(readProjectScene(std::move(loaded), path, acceptChangedMesh, modified));
}

void Document::openFigure() {
  // Made once per process: it is the same every time, and takes a while to polygonise.
  static const Mesh figure = makeFigure();
  LoadedScene scene;
  scene.mesh = figure;
  scene.project = emptyProject();
  scene.project->mesh.builtinFigure = true;
  scene.project->mesh.figureResolution = FigureOptions{}.resolution;
  scene.displayName = tr("figure");
  installScene(std::move(scene));
}

void Document::setMesh(Mesh mesh, const QString& meshPath, const QString& displayName) {
  LoadedScene scene;
  scene.mesh = std::move(mesh);
  scene.project = emptyProject();
  scene.meshPath = meshPath;
  scene.displayName = displayName;
  installScene(std::move(scene));
}

void Document::installScene(LoadedScene scene) {
  rest_ = std::move(scene.mesh);
  grid_.reset();
  report_ = std::move(scene.report);
  forward_ = scene.forward;
  project_ = std::move(scene.project);
  weights_->install(std::move(scene.deformer), project_->rig, project_->deformation);
  clipPreview_.reset();
  resamplePose();
  selection_.clear();
  editingRig_ = false;
  meshPath_ = scene.meshPath;
  displayName_ = scene.displayName;
  undoStack_.clear();
  undoStack_.setClean();
  const bool pathChanged = scene.filePath != filePath_;
  filePath_ = scene.filePath;
  display_->setRestMesh(rest_, std::move(scene.display));
  showScene();
  if (scene.modified) undoStack_.resetClean();
  emit meshChanged();
  emit rigChanged();
  emit poseChanged();
  emit optionsChanged();
  emit clipChanged();
  emit selectionChanged();
  emit editingRigChanged(false);
  emit currentFrameChanged(project_->currentFrame);
  if (pathChanged) emit filePathChanged(filePath_);
  if (scene.meshFile) emit meshFileOpened();
}

void Document::importMesh(const QString& path) { importScene(readMeshScene(path)); }

void Document::importScene(LoadedScene scene) {
  project_->mesh = scene.project->mesh;  // its up axis: the rig is in the +Y-up working frame already
  rest_ = std::move(scene.mesh);
  meshPath_ = scene.meshPath;
  if (filePath_.isEmpty()) displayName_ = scene.displayName;
  restMeshReplaced(std::move(scene.display));
  report_ = std::move(scene.report);
  forward_ = scene.forward;
  emit meshChanged();
  requestWeights();
  emit meshFileOpened();
}

void Document::restMeshReplaced(DisplayBuffers display) {
  forward_.reset();
  restMeshChanged(std::move(display));
  undoStack_.clear();
  undoStack_.resetClean();  // modified until saved
}

void Document::restMeshChanged(DisplayBuffers display) {
  grid_.reset();
  report_.reset();
  weights_->clear();
  display_->setRestMesh(rest_, std::move(display));
  showScene();
}

MeshFrame Document::meshFrame() const { return {project_->mesh.upAxis, project_->mesh.flipWinding}; }

void Document::setMeshFrame(const MeshFrame& frame) {
  const MeshFrame now = meshFrame();
  if (frame.upAxis == now.upAxis && frame.flipWinding == now.flipWinding) return;
  applyMeshFrame(frame);
  const QString text = frame.upAxis != now.upAxis ? tr("Up Axis %1").arg(QString::fromLatin1(upAxisName(frame.upAxis)).toUpper())
                       : frame.flipWinding          ? tr("Flip Faces")
                                                    : tr("Unflip Faces");
  auto* command = new commands::MeshFrameCommand(now, frame, [this](const MeshFrame& f) { applyMeshFrame(f); }, text);
  undoStack_.push(command);
}

UpAxis Document::detectedUpAxis() const {
  Mesh file = rest_;  // back in the file's own frame
  const Eigen::Matrix3f toFile = workingFrameRotation(project_->mesh).transpose();
  for (Eigen::Vector3f& p : file.positions) p = toFile * p;
  return detectCharacterAxes(file).up;
}

Eigen::Matrix3f Document::fileAxes() const { return workingFrameRotation(project_->mesh); }

Eigen::Vector3f Document::characterForward() const {
  if (!forward_) forward_ = ui::characterForward(rest_);
  return *forward_;
}

void Document::applyMeshFrame(const MeshFrame& frame) {
  weights_->clear();
  const Eigen::Matrix3f turn = reframeProject(*project_, rest_, frame);
  if (forward_) forward_ = (turn * *forward_).normalized();
  clipPreview_.reset();
  resamplePose();
  restMeshChanged({});
  emit meshChanged();
  emit rigChanged();
  emit poseChanged();
  emit clipChanged();
  requestWeights();
}

void Document::save() {
  if (filePath_.isEmpty()) throw ProjectError("the project has no file yet: use Save As");
  writeProject(filePath_);
}

void Document::saveAs(const QString& path) {
  const QString absolute = QFileInfo(path).absoluteFilePath();
  writeProject(absolute);
  const bool changed = absolute != filePath_;
  filePath_ = absolute;
  displayName_ = QFileInfo(absolute).fileName();
  if (changed) emit filePathChanged(filePath_);
}

void Document::writeProject(const QString& path) {
  Project project = *project_;
  if (!project.mesh.builtinFigure) {
    if (meshPath_.isEmpty()) {
      throw ProjectError("cannot save '" + path.toStdString() +
                         "': the mesh was made in code and has no file (import a mesh file first)");
    }
    const auto folder = std::filesystem::absolute(toPath(path)).parent_path();
    const auto mesh = std::filesystem::absolute(toPath(meshPath_));
    project.mesh.path = mesh.lexically_relative(folder).generic_string();
    if (project.mesh.path.empty()) project.mesh.path = mesh.generic_string();
    project.mesh.contentHash = fileContentHash(mesh);
    project.mesh.vertexCount = rest_.vertexCount();
  }
  saveProject(project, toPath(path));  // throws ProjectError naming the file; atomic
  project_->mesh = project.mesh;
  undoStack_.setClean();
}

void Document::setViewSettings(const ViewSettings& view) { project_->view = view; }

const TriangleGrid& Document::restGrid() const {
  if (!grid_) grid_ = std::make_unique<TriangleGrid>(rest_);
  return *grid_;
}

const MeshReport& Document::restMeshReport() const {
  if (!report_) report_ = reportMesh(rest_);
  return *report_;
}

}  // namespace posemls::ui
