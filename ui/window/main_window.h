#pragma once
// The application window: menus, toolbar and status bar round the viewport, file
// opening (dialog, recent files, drag and drop, command line) and settings. Every slot
// that reaches core catches its errors and reports them; nothing escapes to Qt.

#include <QMainWindow>
#include <QStringList>
#include <functional>

#include "actions/export_actions.h"
#include "actions/mesh_frame_actions.h"
#include "actions/project_actions.h"
#include "common/error_reporter.h"
#include "dialogs/mesh_relink.h"
#include "timeline/animation_controller.h"
#include "viewport/camera.h"
#include "window/disk_change_prompt.h"
#include "window/session_recovery.h"

class QAction;
class QLabel;
class QMenu;
class QMimeData;
class QToolBar;

namespace posemls::ui {

class Document;
class OutlinerDock;
class MotionActions;
class PoseActions;
class PropertiesDock;
class UndoHistoryDock;
class RecentFiles;
class RigActions;
class Viewport;
class WeightsStatus;

class MainWindow : public QMainWindow {
  Q_OBJECT

 public:
  /// Shows an error to the user: `title` says what failed, `message` is core's text.
  using ErrorReporter = posemls::ui::ErrorReporter;

  /// Builds the window on an empty document and restores the saved geometry, layout,
  /// recent files and view options (QSettings "PoseMLS"/"PoseMLS").
  explicit MainWindow(QWidget* parent = nullptr);
  ~MainWindow() override;

  Document& document() { return *document_; }
  Viewport& viewport() { return *viewport_; }
  /// The Rig and Pose menus (a menu is hidden while it has no action).
  QMenu* rigMenu() const { return rigMenu_; }
  QMenu* poseMenu() const { return poseMenu_; }
  OutlinerDock& outliner() { return *outliner_; }
  PropertiesDock& properties() { return *properties_; }
  /// Edit > Undo History.
  UndoHistoryDock& undoHistory() { return *undoHistory_; }
  ProjectActions& projectActions() { return *projectActions_; }
  PoseActions& poseActions() { return *poseActions_; }
  RigActions& rigActions() { return *rigActions_; }

  /// Replaces how errors are shown (default: a modal QMessageBox). Tests install one
  /// that records the message instead of blocking.
  void setErrorReporter(ErrorReporter reporter);
  /// Replaces the question a close with unsaved changes asks (default: a modal QMessageBox
  /// with Save, Discard and Cancel).
  void setSaveQuestion(ProjectActions::SaveQuestion question);
  /// The timeline, the graph editor and playback.
  AnimationController& animation() { return *animation_; }
  /// File > Export glTF and Export Pose as Mesh.
  ExportActions& exports() { return *exports_; }
  /// File > Import Motion.
  MotionActions& motions() { return *motionActions_; }
  /// Autosave and recovery after a crash.
  SessionRecovery& recovery() { return *recovery_; }
  /// Replaces the question start-up asks about a crashed session's recovery file (default:
  /// a modal QMessageBox).
  void setRecoveryQuestion(SessionRecovery::RecoveryQuestion question) { recoveryQuestion_ = std::move(question); }
  /// Replaces the question asked when a project's mesh is missing or changed (default: a
  /// message box with Locate Mesh..., Open Anyway and Cancel).
  void setMeshProblemQuestion(MeshProblemQuestion question) { meshProblemQuestion_ = std::move(question); }
  /// Replaces the question asked when another program changes the project or its mesh on
  /// disk (default: Reload from Disk / Keep My Version).
  void setDiskChangeQuestion(DiskChangeQuestion question);
  /// Replaces the question a rigged glTF asks on open: use its skin and animations as the
  /// rig and clips? (default: Yes/No message box; the text names the file).
  using SkinQuestion = std::function<bool(const QString& text)>;
  void setSkinQuestion(SkinQuestion question) { skinQuestion_ = std::move(question); }
  /// Replaces the question an inside-out mesh asks on open (default: Yes/No message box).
  void setFlipQuestion(MeshFrameActions::FlipQuestion question);

  /// Most recent first; at most kMaxRecentFiles.
  QStringList recentFiles() const;
  static constexpr int kMaxRecentFiles = 10;

 public slots:
  /// What start-up opens: a crashed session's recovery file if the user wants it back;
  /// else `path`, or the bundled example when it is empty. If the file fails to open the
  /// error is reported and the example is shown instead.
  void openStartupFile(const QString& path);
  /// Opens `path` (any kind Document::open reads); reports failure. True on success.
  bool openFile(const QString& path);
  /// Shows the bundled example figure.
  void openFigure();
  /// Shows the last deformation's time in the status bar; a negative or NaN time shows
  /// "deform: – ms".
  void showDeformTime(double milliseconds);

 protected:
  void closeEvent(QCloseEvent* event) override;
  void dragEnterEvent(QDragEnterEvent* event) override;
  void dropEvent(QDropEvent* event) override;
  bool eventFilter(QObject* watched, QEvent* event) override;

 private slots:
  void chooseFileToOpen();
  void exportViewImage();
  void showAbout();
  void updateTitle();
  void updateMeshStatus();

 private:
  void createActions();
  void createMenus();
  void createToolBar();
  void createStatusBar();
  void createDocks();
  void readSettings();
  void writeSettings() const;
  /// Shrinks the window back to its screen's available area, or to `allowed` where that
  /// is larger (a window the user made larger than the screen stays so), and moves it inside.
  void keepOnScreen(QSize allowed = {});
  void addRecentFile(const QString& path);
  /// Opens `path` as openFile does, without asking about unsaved changes (a reload).
  bool openFromDisk(const QString& path);
  /// Whether to open the rigged glTF `path` with its skin as the rig (it has one and the user says so).
  bool offersSkin(const QString& path);
  void removeRecentFile(const QString& path);
  /// Runs `action`, turning any exception into a report titled `title`. True if it threw nothing.
  bool guarded(const QString& title, const std::function<void()>& action);
  /// Reports through whatever reporter is installed now (for the parts made before it).
  ErrorReporter forwardingReporter();
  void reportError(const QString& title, const QString& message);
  static QString droppedFile(const QMimeData* mime);

  Document* document_;
  Viewport* viewport_;
  AnimationController* animation_ = nullptr;
  ExportActions* exports_ = nullptr;
  SessionRecovery* recovery_ = nullptr;
  SessionRecovery::RecoveryQuestion recoveryQuestion_;
  MeshProblemQuestion meshProblemQuestion_;
  SkinQuestion skinQuestion_;
  MotionActions* motionActions_ = nullptr;
  ErrorReporter reportError_;
  ProjectActions* projectActions_ = nullptr;
  MeshFrameActions* meshFrameActions_ = nullptr;
  DiskChangePrompt* diskChange_ = nullptr;
  PoseActions* poseActions_ = nullptr;
  RigActions* rigActions_ = nullptr;
  OutlinerDock* outliner_ = nullptr;
  PropertiesDock* properties_ = nullptr;
  UndoHistoryDock* undoHistory_ = nullptr;
  WeightsStatus* weightsStatus_ = nullptr;
  RecentFiles* recent_ = nullptr;

  QAction* openAction_ = nullptr;
  QAction* openFigureAction_ = nullptr;
  QAction* exportImageAction_ = nullptr;
  QAction* quitAction_ = nullptr;
  QAction* undoAction_ = nullptr;
  QAction* redoAction_ = nullptr;
  QAction* frameAllAction_ = nullptr;
  QAction* frameSelectedAction_ = nullptr;
  QAction* wireframeAction_ = nullptr;
  QAction* handlesAction_ = nullptr;
  QAction* influenceAction_ = nullptr;
  QAction* frontViewAction_ = nullptr;
  QAction* sideViewAction_ = nullptr;
  QAction* threeQuarterViewAction_ = nullptr;
  QAction* aboutAction_ = nullptr;
  QAction* aboutQtAction_ = nullptr;
  QMenu* recentMenu_ = nullptr;
  QMenu* rigMenu_ = nullptr;
  QMenu* poseMenu_ = nullptr;
  QMenu* viewMenu_ = nullptr;
  QToolBar* toolBar_ = nullptr;
  QLabel* meshLabel_ = nullptr;
  QString meshWarning_;  ///< the status line's open-file warning, while it may still show
  QLabel* deformLabel_ = nullptr;
};

}  // namespace posemls::ui
