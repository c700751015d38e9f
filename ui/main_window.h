#pragma once
// The application window: menus, toolbar and status bar round the viewport, file
// opening (dialog, recent files, drag and drop, command line) and settings. Every slot
// that reaches core catches its errors and reports them; nothing escapes to Qt.

#include <QMainWindow>
#include <QStringList>
#include <functional>

#include "camera.h"

class QAction;
class QLabel;
class QMenu;
class QMimeData;

namespace posemls::ui {

class Document;
class Viewport;

class MainWindow : public QMainWindow {
  Q_OBJECT

 public:
  /// Shows an error to the user: `title` says what failed, `message` is core's text.
  using ErrorReporter = std::function<void(const QString& title, const QString& message)>;

  /// Builds the window on an empty document and restores the saved geometry, layout,
  /// recent files and view options (QSettings "PoseMLS"/"PoseMLS").
  explicit MainWindow(QWidget* parent = nullptr);
  ~MainWindow() override;

  Document& document() { return *document_; }
  Viewport& viewport() { return *viewport_; }
  /// The Rig and Pose menus, for the issues that fill them (hidden while empty).
  QMenu* rigMenu() const { return rigMenu_; }
  QMenu* poseMenu() const { return poseMenu_; }

  /// Replaces how errors are shown (default: a modal QMessageBox). Tests install one
  /// that records the message instead of blocking.
  void setErrorReporter(ErrorReporter reporter);
  /// Most recent first; at most kMaxRecentFiles.
  QStringList recentFiles() const { return recentFiles_; }
  static constexpr int kMaxRecentFiles = 10;

 public slots:
  /// What start-up opens: `path`, or the bundled figure when it is empty. If the file
  /// fails to open the error is reported and the figure is shown instead.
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
  void clearRecentFiles();
  void updateTitle();
  void updateMeshStatus();
  void rebuildRecentMenu();

 private:
  void createActions();
  void createMenus();
  void createToolBar();
  void createStatusBar();
  void readSettings();
  void writeSettings() const;
  void addRecentFile(const QString& path);
  void removeRecentFile(const QString& path);
  /// Runs `action`, turning any exception into a report titled `title`. True if it threw nothing.
  bool guarded(const QString& title, const std::function<void()>& action);
  void reportError(const QString& title, const QString& message);
  static QString droppedFile(const QMimeData* mime);

  Document* document_;
  Viewport* viewport_;
  ErrorReporter reportError_;
  QStringList recentFiles_;

  QAction* openAction_ = nullptr;
  QAction* openFigureAction_ = nullptr;
  QAction* exportImageAction_ = nullptr;
  QAction* quitAction_ = nullptr;
  QAction* undoAction_ = nullptr;
  QAction* redoAction_ = nullptr;
  QAction* frameAllAction_ = nullptr;
  QAction* wireframeAction_ = nullptr;
  QAction* frontViewAction_ = nullptr;
  QAction* sideViewAction_ = nullptr;
  QAction* threeQuarterViewAction_ = nullptr;
  QAction* aboutAction_ = nullptr;
  QAction* aboutQtAction_ = nullptr;
  QMenu* recentMenu_ = nullptr;
  QMenu* rigMenu_ = nullptr;
  QMenu* poseMenu_ = nullptr;
  QLabel* meshLabel_ = nullptr;
  QLabel* deformLabel_ = nullptr;
};

}  // namespace posemls::ui
