#include "document.h"

#include <QFileInfo>
#include <QStringList>
#include <utility>

#include "eigen_qt.h"
#include "posemls/errors.h"
#include "posemls/figure.h"
#include "posemls/mesh_io.h"

namespace posemls::ui {

namespace {

QString meshExtensionList(const QString& prefix, const QString& separator) {
  QStringList list;
  for (const auto& extension : supportedMeshExtensions()) list << prefix + QString::fromStdString(extension);
  return list.join(separator);
}

}  // namespace

Document::Document(QObject* parent) : QObject(parent) {}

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

void Document::open(const QString& path) {
  switch (fileKind(path)) {
    case FileKind::Mesh: openMesh(path); return;
    case FileKind::Project: openProject(path); return;
    case FileKind::Unknown: break;
  }
  throw Error("cannot open '" + path.toStdString() + "': unknown file type (expected a .posemls project or a mesh: " +
              meshExtensionList("", " ").toStdString() + ")");
}

void Document::openMesh(const QString& path) {
  Mesh mesh = loadMesh(toPath(path));  // throws MeshIoError naming the file
  setMesh(std::move(mesh), QFileInfo(path).absoluteFilePath(), QFileInfo(path).fileName());
}

void Document::openProject(const QString& path) {
  // Everything is read and checked before the document changes: a bad file leaves it as it was.
  auto project = std::make_unique<Project>(loadProject(toPath(path)));
  Mesh mesh = loadProjectMesh(*project, toPath(path));
  auto deformer = std::make_unique<Deformer>(mesh, project->rig, project->deformation);
  std::vector<Eigen::Vector3f> posed(mesh.vertexCount());
  evaluateFrame(*deformer, project->clip(), project->currentFrame, posed);
  setMesh(std::move(mesh), QFileInfo(path).absoluteFilePath(), QFileInfo(path).fileName());
  project_ = std::move(project);
  deformer_ = std::move(deformer);
  setDisplayedPositions(posed);
}

void Document::openFigure() {
  // Made once per process: it is the same every time, and takes a while to polygonise.
  static const Mesh figure = makeFigure();
  setMesh(figure, QString(), tr("figure"));
}

void Document::setMesh(Mesh mesh, const QString& path, const QString& displayName) {
  project_.reset();  // a bare mesh; openProject() sets its project after this
  deformer_.reset();
  rest_ = std::move(mesh);
  positions_ = rest_.positions;
  computeVertexNormals(positions_, rest_.triangles, normals_);
  displayName_ = displayName;
  undoStack_.clear();
  undoStack_.setClean();
  const bool pathChanged = path != filePath_;
  filePath_ = path;
  emit meshChanged();
  if (pathChanged) emit filePathChanged(filePath_);
}

void Document::setDisplayedPositions(const std::vector<Eigen::Vector3f>& positions) {
  if (positions.size() != rest_.positions.size()) {
    throw Error("displayed positions: " + std::to_string(positions.size()) + " given, expected " +
                std::to_string(rest_.positions.size()) + " (the rest mesh's vertex count)");
  }
  positions_ = positions;
  computeVertexNormals(positions_, rest_.triangles, normals_);
  emit positionsChanged();
}

}  // namespace posemls::ui
