#pragma once
// The animation side of the main window, over the document: the timeline dock on the
// active clip (scrub, keys, playback at the clip's fps with the achieved fps in the status
// bar), insert key and auto key, File > Export glTF (the export dialog) and Export Pose as
// Mesh, autosave to a recovery file and recovery after a crash, and Help > Keyboard
// Shortcuts. It owns no scene state: every edit goes through the Document and its undo stack.

#include <QList>
#include <QObject>
#include <QPointer>
#include <QStringList>
#include <functional>
#include <memory>

#include "dialogs/recovery.h"

class QAction;
class QLabel;
class QMainWindow;
class QMenu;

namespace posemls::ui {

class Document;
class ExportDialog;
class GraphEditorDock;
class TimelineDock;
class UndoStackClipEditor;

class AnimationController : public QObject {
  Q_OBJECT

 public:
  /// Shows an error: `title` says what failed, `message` is core's text.
  using ErrorReporter = std::function<void(const QString& title, const QString& message)>;
  /// Asked at start-up about a recovery file; true recovers it.
  using RecoveryQuestion = std::function<bool(const RecoveryCandidate& candidate)>;
  /// Chooses a file to write (`filter` as QFileDialog's); empty: cancelled.
  using SaveFileChooser = std::function<QString(const QString& title, const QString& suggested, const QString& filter)>;

  /// Adds the timeline dock to `window`, its actions to a Playback menu before Help and to
  /// the File and Help menus (found by title), and a status-bar label for the playback fps.
  /// `recovery` is where autosaves go (tests pass a scratch folder).
  AnimationController(QMainWindow& window, Document& document, ErrorReporter reportError,
                      RecoveryStore recovery = RecoveryStore());
  ~AnimationController() override;

  TimelineDock* timelineDock() const;
  /// The graph editor (View > Graph Editor), editing the same clip as the timeline.
  GraphEditorDock* graphEditorDock() const;
  QAction* exportGltfAction() const { return exportGltfAction_; }
  QAction* exportPoseAction() const { return exportPoseAction_; }
  QAction* shortcutsAction() const { return shortcutsAction_; }
  /// The export dialog while it is open.
  ExportDialog* exportDialog() const;
  const RecoveryStore& recovery() const { return recovery_; }
  Autosaver& autosaver() { return *autosaver_; }

  /// Replaces the save-file dialog (tests choose the file without a dialog).
  void setSaveFileChooser(SaveFileChooser chooser) { chooseFile_ = std::move(chooser); }

  /// At start-up: for each recovery file a crashed session left, asks `question`; a yes
  /// copies it beside the project it stands for ("NAME (recovered).posemls"; into the
  /// recovery folder for an unsaved one) and opens that; the recovery file is removed
  /// either way. Returns true if a project was recovered.
  bool offerRecovery(const RecoveryQuestion& question);
  /// Removes this session's recovery file: call on a clean exit.
  void endSession();

 public slots:
  /// Writes the recovery file now.
  void autosaveNow();
  /// Opens the export dialog on the active clip (not modal); reports why if it cannot.
  void showExportDialog();
  /// Writes the mesh as shown (the current frame's pose) to `path` (.obj or .ply).
  bool exportPoseAsMesh(const QString& path);
  void showShortcuts();

 private:
  void createActions(QMainWindow& window);
  void connectDocument();
  void updateClip();
  void updateHandleFilter();
  /// The selected handles' names (the timeline's filter, what I keys).
  QStringList selectedHandleNames() const;
  void choosePoseFile();
  QString suggestedPath(const QString& extension) const;

  QMainWindow& window_;
  Document& document_;
  ErrorReporter reportError_;
  RecoveryStore recovery_;
  std::unique_ptr<UndoStackClipEditor> clipEditor_;
  QPointer<TimelineDock> dock_;
  QPointer<GraphEditorDock> graphDock_;
  Autosaver* autosaver_ = nullptr;
  QLabel* fpsLabel_ = nullptr;
  QAction* exportGltfAction_ = nullptr;
  QAction* exportPoseAction_ = nullptr;
  QAction* shortcutsAction_ = nullptr;
  QList<QAction*> viewportKeys_;  // listed in the shortcuts window (the viewport handles the keys)
  QPointer<ExportDialog> exportDialog_;
  SaveFileChooser chooseFile_;
};

}  // namespace posemls::ui
