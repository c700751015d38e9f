#include "actions/project_actions.h"

#include <QAction>
#include <QDir>
#include <QFileDialog>
#include <QFileInfo>
#include <QSettings>
#include <QUndoStack>

#include "common/progress_wait.h"
#include "document/document.h"
#include "document/scene_loading.h"
#include "viewport/viewport.h"

namespace posemls::ui {

namespace {
const QString kLastFolderKey = QStringLiteral("lastFolder");
}

ProjectActions::ProjectActions(Document& document, Viewport& viewport, QWidget* dialogParent, ErrorReporter report,
                               QObject* parent)
    : QObject(parent), document_(document), viewport_(viewport), dialogParent_(dialogParent), report_(std::move(report)) {
  question_ = [this](const QString& text) {
    return QMessageBox::question(dialogParent_, tr("Unsaved changes"), text,
                                 QMessageBox::Save | QMessageBox::Discard | QMessageBox::Cancel, QMessageBox::Save);
  };
  chooser_ = [this](const QString& suggestion) {
    return QFileDialog::getSaveFileName(dialogParent_, tr("Save Project As"), suggestion, tr("Projects (*.posemls)"));
  };
  save_ = new QAction(tr("&Save"), this);
  save_->setObjectName("saveAction");
  save_->setShortcut(QKeySequence::Save);
  connect(save_, &QAction::triggered, this, &ProjectActions::save);
  saveAs_ = new QAction(tr("Save &As..."), this);
  saveAs_->setObjectName("saveAsAction");
  // The platform's Save As keys, and Ctrl+Shift+S where the platform has none (the generic
  // and offscreen themes: Windows' scheme, which has no Save As key).
  const QList<QKeySequence> saveAsKeys = QKeySequence::keyBindings(QKeySequence::SaveAs);
  saveAs_->setShortcuts(saveAsKeys.isEmpty() ? QList<QKeySequence>{QKeySequence(tr("Ctrl+Shift+S"))} : saveAsKeys);
  connect(saveAs_, &QAction::triggered, this, &ProjectActions::saveAs);
  import_ = new QAction(tr("&Import Mesh..."), this);
  import_->setObjectName("importMeshAction");
  import_->setShortcut(QKeySequence(tr("Ctrl+I")));
  import_->setStatusTip(tr("Replace the mesh under the rig with another mesh file"));
  connect(import_, &QAction::triggered, this, &ProjectActions::chooseMeshToImport);
}

bool ProjectActions::maybeSave() {
  if (document_.undoStack()->isClean()) return true;
  const auto answer = question_(tr("Save the changes to %1 before closing?").arg(document_.displayName()));
  if (answer == QMessageBox::Save) return save();
  return answer == QMessageBox::Discard;
}

bool ProjectActions::save() {
  if (document_.filePath().isEmpty()) return saveAs();
  return saveTo(document_.filePath());
}

bool ProjectActions::saveAs() {
  QString suggestion = document_.filePath();
  if (suggestion.isEmpty()) {
    // A new project goes beside its mesh (where a user looks for it), unless that folder
    // cannot be written; then where the last project went, then home.
    const QFileInfo meshFolder(QFileInfo(document_.meshPath()).absolutePath());
    const QString folder = !document_.meshPath().isEmpty() && meshFolder.isDir() && meshFolder.isWritable()
                               ? meshFolder.absoluteFilePath()
                               : QSettings().value(kLastFolderKey, QDir::homePath()).toString();
    suggestion = QDir(folder).filePath(QFileInfo(document_.displayName()).completeBaseName() + ".posemls");
  }
  QString path = chooser_ ? chooser_(suggestion) : QString();
  if (path.isEmpty()) return false;
  if (QFileInfo(path).suffix().isEmpty()) path += ".posemls";
  return saveTo(path);
}

bool ProjectActions::saveTo(const QString& path) {
  if (overwriteCheck_ && !overwriteCheck_(QFileInfo(path).absoluteFilePath())) return false;
  const bool ok = runGuarded(report_, tr("Cannot save the project"), [&] {
    document_.setViewSettings(viewport_.viewSettings());
    if (path == document_.filePath()) document_.save();
    else
      document_.saveAs(path);
  });
  if (ok) {
    QSettings().setValue(kLastFolderKey, QFileInfo(path).absolutePath());
    emit saved(document_.filePath());
  }
  return ok;
}

bool ProjectActions::importMesh(const QString& path) {
  return runGuarded(report_, tr("Cannot import the mesh"), [&] {
    LoadedScene scene;
    runWithProgress(dialogParent_, tr("Importing %1...").arg(QFileInfo(path).fileName()),
                    [&](const ProgressCallback& progress) { scene = readMeshScene(path, progress); });
    document_.importScene(std::move(scene));
  });
}

void ProjectActions::chooseMeshToImport() {
  const QString folder = QSettings().value(kLastFolderKey, QDir::homePath()).toString();
  const QString path = QFileDialog::getOpenFileName(dialogParent_, tr("Import Mesh"), folder, Document::meshFileFilter());
  if (!path.isEmpty()) importMesh(path);
}

}  // namespace posemls::ui
