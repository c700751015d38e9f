#include "actions/export_actions.h"

#include <QAction>
#include <QDir>
#include <QFileDialog>
#include <QFileInfo>
#include <QMainWindow>
#include <QMenu>
#include <QMenuBar>
#include <QSettings>
#include <QStandardPaths>
#include <QStatusBar>
#include <exception>

#include "common/eigen_qt.h"
#include "common/menu_lookup.h"
#include "dialogs/export_dialog.h"
#include "document/display_state.h"
#include "document/document.h"
#include "posemls/mesh/mesh_io.h"

namespace posemls::ui {

ExportActions::ExportActions(QMainWindow& window, Document& document, ErrorReporter reportError,
                             std::function<void()> beforeExport)
    : QObject(&window),
      window_(window),
      document_(document),
      reportError_(std::move(reportError)),
      beforeExport_(std::move(beforeExport)) {
  setObjectName(QStringLiteral("exportActions"));
  chooseFile_ = [this](const QString& title, const QString& suggested, const QString& filter) {
    return QFileDialog::getSaveFileName(&window_, title, suggested, filter);
  };
  exportGltfAction_ = new QAction(tr("Export &glTF..."), this);
  exportGltfAction_->setShortcut(QKeySequence(tr("Ctrl+E")));
  exportGltfAction_->setStatusTip(tr("Bake the clips and write them as glTF 2.0 animation (morph targets or a skin)"));
  connect(exportGltfAction_, &QAction::triggered, this, &ExportActions::showExportDialog);
  exportPoseAction_ = new QAction(tr("Export &Pose as Mesh..."), this);
  exportPoseAction_->setStatusTip(tr("Write the mesh as posed at the current frame (OBJ or PLY)"));
  connect(exportPoseAction_, &QAction::triggered, this, &ExportActions::choosePoseFile);
  if (QMenu* file = menuTitled(window, tr("File"))) {
    QAction* before = nullptr;  // above Quit, at the end of the menu
    const auto actions = file->actions();
    for (QAction* action : actions)
      if (action->menuRole() == QAction::QuitRole || action->shortcut() == QKeySequence::Quit) before = action;
    file->insertSeparator(before);
    file->insertAction(before, exportGltfAction_);
    file->insertAction(before, exportPoseAction_);
  } else {
    window.addAction(exportGltfAction_);
  }
}

ExportDialog* ExportActions::exportDialog() const { return exportDialog_.data(); }

QString ExportActions::suggestedPath(const QString& extension) const {
  // Beside the project when it can be written there (a mesh's folder may be read-only, a
  // project's may have gone), else the user's documents; the dialogs remember the last choice.
  const QFileInfo source(document_.sourcePath());
  const QFileInfo projectFolder(QFileInfo(document_.filePath()).absolutePath());
  QString folder = QStandardPaths::writableLocation(QStandardPaths::DocumentsLocation);
  if (!document_.filePath().isEmpty() && projectFolder.isDir() && projectFolder.isWritable()) {
    folder = projectFolder.absoluteFilePath();
  } else if (folder.isEmpty() || !QFileInfo(folder).isDir()) {
    folder = QDir::homePath();
  }
  const QString stem = source.fileName().isEmpty() ? QStringLiteral("figure") : source.completeBaseName();
  return folder + QLatin1Char('/') + stem + extension;
}

void ExportActions::showExportDialog() {
  if (exportDialog_) {
    exportDialog_->raise();
    exportDialog_->activateWindow();
    return;
  }
  const Deformer* deformer = document_.project() ? document_.deformer() : nullptr;
  if (!deformer) {
    reportError_(tr("Cannot export glTF"), document_.project() && !document_.rig().handles.empty()
                                               ? tr("The weights are still being computed; try again when they are ready.")
                                               : tr("The scene has no rig: add handles and animate them first."));
    return;
  }
  try {
    if (beforeExport_) beforeExport_();  // an export is a moment worth a recovery point
    // The rig as edited in this session (IK chains included): the one the view poses.
    exportDialog_ = new ExportDialog(document_.restMesh(), *deformer, document_.rig(), document_.project()->clips,
                                     suggestedPath(".glb"), &window_);
  } catch (const std::exception& e) {
    reportError_(tr("Cannot export glTF"), QString::fromStdString(e.what()));
    return;
  }
  exportDialog_->setAttribute(Qt::WA_DeleteOnClose);
  connect(exportDialog_, &ExportDialog::exported, this, [this](const ExportReport& report) {
    window_.statusBar()->showMessage(tr("Exported %1 frames, %2 targets").arg(report.frames).arg(report.targets), 5000);
  });
  exportDialog_->show();
}

void ExportActions::choosePoseFile() {
  QSettings settings;
  const QString key = QStringLiteral("export/poseMeshFolder");
  QString suggested = suggestedPath(".obj");
  if (const QFileInfo last(settings.value(key).toString()); !last.filePath().isEmpty() && last.isDir() && last.isWritable()) {
    suggested = last.absoluteFilePath() + QLatin1Char('/') + QFileInfo(suggested).fileName();
  }
  const QString path = chooseFile_(tr("Export Pose as Mesh"), suggested, tr("Meshes (*.obj *.ply)"));
  if (path.isEmpty()) return;
  settings.setValue(key, QFileInfo(path).absolutePath());
  exportPoseAsMesh(path);
}

bool ExportActions::exportPoseAsMesh(const QString& path) {
  try {
    Mesh posed = document_.restMesh();
    posed.positions = document_.display().positions();
    saveMesh(posed, toPath(path), &document_.display().normals());
    window_.statusBar()->showMessage(tr("Wrote the pose at frame %1 to %2").arg(document_.currentFrame()).arg(path), 5000);
    return true;
  } catch (const std::exception& e) {
    reportError_(tr("Cannot export the pose"), QString::fromStdString(e.what()));
    return false;
  }
}

}  // namespace posemls::ui
