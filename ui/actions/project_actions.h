#pragma once
// The File menu's project actions: Save, Save As (.posemls through core's atomic
// saveProject), Import Mesh (a new rest mesh under the current rig), and the question a
// close asks about unsaved changes. The question and the Save As file choice can be
// replaced, so tests need no modal dialog.

#include <QMessageBox>
#include <QObject>
#include <functional>

#include "common/error_reporter.h"

class QAction;
class QMenu;
class QWidget;

namespace posemls::ui {

class Document;
class Viewport;

class ProjectActions : public QObject {
  Q_OBJECT

 public:
  /// Asks whether to save changes: returns Save, Discard or Cancel. `text` names the document.
  using SaveQuestion = std::function<QMessageBox::StandardButton(const QString& text)>;
  /// Chooses where Save As writes; empty cancels.
  using PathChooser = std::function<QString(const QString& suggestion)>;

  ProjectActions(Document& document, Viewport& viewport, QWidget* dialogParent, ErrorReporter report, QObject* parent);

  QAction* saveAction() const { return save_; }
  QAction* saveAsAction() const { return saveAs_; }
  QAction* importAction() const { return import_; }

  void setSaveQuestion(SaveQuestion question) { question_ = std::move(question); }
  void setPathChooser(PathChooser chooser) { chooser_ = std::move(chooser); }
  /// Asked before a save writes `path`: false cancels it (another program changed the file).
  using OverwriteCheck = std::function<bool(const QString& path)>;
  void setOverwriteCheck(OverwriteCheck check) { overwriteCheck_ = std::move(check); }

  /// With unsaved changes, asks whether to save them; true when the caller may go on
  /// (saved, discarded, or nothing to save), false when cancelled or the save failed.
  bool maybeSave();

 public slots:
  /// Saves to the project's file (Save As when it has none). True on success.
  bool save();
  /// Asks for a file and saves there. True on success.
  bool saveAs();
  /// Writes the project to `path` and makes it the document's file. True on success.
  bool saveTo(const QString& path);
  /// Replaces the rest mesh with the mesh file `path`, keeping the rig. True on success.
  bool importMesh(const QString& path);

 private slots:
  void chooseMeshToImport();

 signals:
  /// A project file was written.
  void saved(const QString& path);

 private:
  Document& document_;
  Viewport& viewport_;
  QWidget* dialogParent_;
  ErrorReporter report_;
  SaveQuestion question_;
  PathChooser chooser_;
  OverwriteCheck overwriteCheck_;
  QAction* save_ = nullptr;
  QAction* saveAs_ = nullptr;
  QAction* import_ = nullptr;
};

}  // namespace posemls::ui
