#pragma once
// File > Export glTF (the export dialog, on the document's rig, deformer and clips) and
// File > Export Pose as Mesh (the current frame as OBJ or PLY), with the file proposed
// beside the project. Before an export the window makes a recovery point (beforeExport).

#include <QObject>
#include <QPointer>
#include <QString>
#include <functional>

#include "common/error_reporter.h"

class QAction;
class QMainWindow;

namespace posemls::ui {

class Document;
class ExportDialog;

class ExportActions : public QObject {
  Q_OBJECT

 public:
  /// Chooses a file to write (`filter` as QFileDialog's); empty: cancelled.
  using SaveFileChooser = std::function<QString(const QString& title, const QString& suggested, const QString& filter)>;

  /// Adds both actions to `window`'s File menu, above Quit (or to the window without one).
  /// `beforeExport` runs before each glTF export starts (an autosave).
  ExportActions(QMainWindow& window, Document& document, ErrorReporter reportError, std::function<void()> beforeExport);

  QAction* exportGltfAction() const { return exportGltfAction_; }
  QAction* exportPoseAction() const { return exportPoseAction_; }
  /// The export dialog while it is open.
  ExportDialog* exportDialog() const;
  /// Replaces the save-file dialog (tests choose the file without a dialog).
  void setSaveFileChooser(SaveFileChooser chooser) { chooseFile_ = std::move(chooser); }

 public slots:
  /// Opens the export dialog on every clip (not modal); reports why if it cannot.
  void showExportDialog();
  /// Writes the mesh as shown (the current frame's pose) to `path` (.obj or .ply).
  bool exportPoseAsMesh(const QString& path);

 private:
  void choosePoseFile();
  QString suggestedPath(const QString& extension) const;

  QMainWindow& window_;
  Document& document_;
  ErrorReporter reportError_;
  std::function<void()> beforeExport_;
  QAction* exportGltfAction_ = nullptr;
  QAction* exportPoseAction_ = nullptr;
  QPointer<ExportDialog> exportDialog_;
  SaveFileChooser chooseFile_;
};

}  // namespace posemls::ui
