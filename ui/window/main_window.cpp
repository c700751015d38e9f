#include "window/main_window.h"

#include <QAction>
#include <QApplication>
#include <QCloseEvent>
#include <QDir>
#include <QDockWidget>
#include <QDragEnterEvent>
#include <QDropEvent>
#include <QFileDialog>
#include <QFileInfo>
#include <QLabel>
#include <QLocale>
#include <QMenu>
#include <QMenuBar>
#include <QMessageBox>
#include <QMimeData>
#include <QScreen>
#include <QSettings>
#include <QStatusBar>
#include <QStyle>
#include <QTimer>
#include <QToolBar>
#include <QUndoStack>
#include <QUrl>
#include <cmath>
#include <exception>

#include "actions/ik_actions.h"
#include "actions/mesh_frame_actions.h"
#include "actions/onion_skin_actions.h"
#include "actions/pose_actions.h"
#include "actions/recent_files.h"
#include "actions/rig_actions.h"
#include "common/eigen_qt.h"
#include "common/progress_wait.h"
#include "dialogs/mesh_report_dialog.h"
#include "docks/outliner_dock.h"
#include "docks/properties_dock.h"
#include "docks/undo_history_dock.h"
#include "document/display_state.h"
#include "document/document.h"
#include "actions/motion_actions.h"
#include "document/scene_loading.h"
#include "posemls/import/gltf_skin.h"
#include "viewport/screenshot.h"
#include "viewport/viewport.h"
#include "window/antialiasing_menu.h"
#include "window/proxy_menu.h"
#include "window/viewport_key_router.h"
#include "window/weights_status.h"

namespace posemls::ui {

namespace {

const QString kGeometryKey = QStringLiteral("mainWindow/geometry");
const QString kStateKey = QStringLiteral("mainWindow/state");
// Layouts saved before the Graph Editor sat below the timeline (version 0) are not restored:
// they put it beside the timeline, wider than the screen.
constexpr int kDockLayoutVersion = 1;
const QString kWireframeKey = QStringLiteral("view/wireframe");
const QString kLastFolderKey = QStringLiteral("lastFolder");

}  // namespace

MainWindow::MainWindow(QWidget* parent)
    : QMainWindow(parent), document_(new Document(this)), viewport_(new Viewport(*document_, this)) {
  setObjectName(QStringLiteral("mainWindow"));
  setCentralWidget(viewport_);
  setAcceptDrops(true);
  reportError_ = [this](const QString& title, const QString& message) { QMessageBox::critical(this, title, message); };
  projectActions_ = new ProjectActions(*document_, *viewport_, this, forwardingReporter(), this);
  motionActions_ = new MotionActions(*document_, this, forwardingReporter(), this);
  meshFrameActions_ = new MeshFrameActions(*document_, this, forwardingReporter(), this);
  poseActions_ = new PoseActions(*document_, viewport_->poseTool(), forwardingReporter(), this);
  rigActions_ = new RigActions(*document_, viewport_->rigTool(), viewport_->markerTool(), this, forwardingReporter(), this);
  diskChange_ = new DiskChangePrompt(
      *document_, *projectActions_, this, [this] { return openFromDisk(document_->sourcePath()); }, this);
  connect(projectActions_, &ProjectActions::saved, this, [this](const QString& path) {
    addRecentFile(path);
    updateTitle();
  });

  createActions();
  createMenus();
  createToolBar();
  createStatusBar();
  createDocks();
  animation_ = new AnimationController(*this, *document_, forwardingReporter());
  recovery_ = new SessionRecovery(*this, *document_, forwardingReporter());
  exports_ = new ExportActions(*this, *document_, forwardingReporter(), [this] { recovery_->autosaveNow(); });
  meshProblemQuestion_ = meshProblemDialog(this);
  recoveryQuestion_ = [this](const RecoveryCandidate& candidate) {
    const QString what =
        candidate.originalPath.isEmpty() ? tr("an unsaved project") : QDir::toNativeSeparators(candidate.originalPath);
    return QMessageBox::question(this, tr("Recover"),
                                 tr("PoseMLS did not close properly. Recover the changes to %1, autosaved %2?")
                                     .arg(what, QLocale().toString(candidate.savedAt.toLocalTime(), QLocale::ShortFormat))) ==
           QMessageBox::Yes;
  };

  connect(document_, &Document::meshChanged, this, &MainWindow::updateMeshStatus);
  connect(document_, &Document::meshChanged, this, &MainWindow::updateTitle);
  connect(document_, &Document::filePathChanged, this, &MainWindow::updateTitle);
  connect(document_->undoStack(), &QUndoStack::cleanChanged, this, &MainWindow::updateTitle);
  connect(&document_->display(), &DisplayState::deformed, this, &MainWindow::showDeformTime);
  connect(document_, &Document::errorOccurred, this, [this](const QString& message) { reportError(tr("Error"), message); });
  connect(viewport_, &Viewport::errorOccurred, this, [this](const QString& message) { reportError(tr("Cannot edit"), message); });
  connect(viewport_, &Viewport::statusMessage, this, [this](const QString& text) {
    if (text.isEmpty()) statusBar()->clearMessage();
    else
      statusBar()->showMessage(text);
  });
  connect(viewport_, &Viewport::renderingFailed, this,
          [this](const QString& message) { reportError(tr("Cannot draw the view"), message); });

  // A dock shown from the View menu, or a saved geometry from a larger screen, must not push
  // the window past the screen (the Graph Editor once widened it to 1,675 px on 1,600).
  // The size before the dock's layout request is handled is what the window may keep.
  for (QDockWidget* dock : findChildren<QDockWidget*>())
    connect(dock->toggleViewAction(), &QAction::toggled, this, [this] {
      const QSize before = size();
      QTimer::singleShot(0, this, [this, before] { keepOnScreen(before); });
    });

  readSettings();
  updateTitle();
  updateMeshStatus();
}

void MainWindow::keepOnScreen(QSize allowed) {
  const QScreen* screen = this->screen();
  if (!screen || isMaximized() || isFullScreen()) return;
  const QRect available = screen->availableGeometry();
  const QSize frame = frameGeometry().size() - size();  // the title bar and borders
  const QSize fits = size().boundedTo((available.size() - frame).expandedTo(allowed));
  if (fits != size()) resize(fits);  // never below the layout's minimum: Qt keeps that
  QRect outer = frameGeometry();
  if (outer.right() > available.right()) outer.moveRight(available.right());
  if (outer.bottom() > available.bottom()) outer.moveBottom(available.bottom());
  if (outer.left() < available.left()) outer.moveLeft(available.left());
  if (outer.top() < available.top()) outer.moveTop(available.top());
  if (outer.topLeft() != frameGeometry().topLeft()) move(outer.topLeft());
}

MainWindow::~MainWindow() = default;

void MainWindow::setErrorReporter(ErrorReporter reporter) { reportError_ = std::move(reporter); }

void MainWindow::setSaveQuestion(ProjectActions::SaveQuestion question) { projectActions_->setSaveQuestion(std::move(question)); }

void MainWindow::setDiskChangeQuestion(DiskChangeQuestion question) { diskChange_->setQuestion(std::move(question)); }

void MainWindow::setFlipQuestion(MeshFrameActions::FlipQuestion question) {
  meshFrameActions_->setFlipQuestion(std::move(question));
}

ErrorReporter MainWindow::forwardingReporter() {
  return [this](const QString& title, const QString& message) { reportError(title, message); };
}

void MainWindow::createDocks() {
  outliner_ = new OutlinerDock(
      *document_, [this](int index, int parent) { rigActions_->reparent(index, parent); }, forwardingReporter(), this);
  properties_ = new PropertiesDock(*document_, forwardingReporter(), this);
  new ViewportKeyRouter(*viewport_, *outliner_, this);  // G, R, S, Tab after picking in the Outliner
  addDockWidget(Qt::LeftDockWidgetArea, outliner_);
  addDockWidget(Qt::RightDockWidgetArea, properties_);
  QMenu* view = viewMenu_;
  view->addSeparator();
  view->addAction(outliner_->toggleViewAction());
  view->addAction(properties_->toggleViewAction());

  undoHistory_ = new UndoHistoryDock(document_->undoStack(), this);
  addDockWidget(Qt::RightDockWidgetArea, undoHistory_);
  undoHistory_->hide();
  QAction* history = undoHistory_->toggleViewAction();
  history->setObjectName(QStringLiteral("undoHistoryAction"));
  history->setText(tr("Undo &History"));
  for (QAction* menu : menuBar()->actions())
    if (menu->menu() && menu->menu()->actions().contains(undoAction_)) {
      menu->menu()->addSeparator();
      menu->menu()->addAction(history);
    }
}

void MainWindow::createActions() {
  openAction_ = new QAction(style()->standardIcon(QStyle::SP_DialogOpenButton), tr("&Open..."), this);
  openAction_->setShortcut(QKeySequence::Open);
  openAction_->setStatusTip(tr("Open a project (.posemls) or a mesh (OBJ, PLY, OFF, STL, glTF, GLB)"));
  connect(openAction_, &QAction::triggered, this, &MainWindow::chooseFileToOpen);

  openFigureAction_ = new QAction(tr("Open Example &Figure"), this);
  openFigureAction_->setStatusTip(tr("Show the bundled example character"));
  connect(openFigureAction_, &QAction::triggered, this, &MainWindow::openFigure);

  exportImageAction_ = new QAction(tr("&Export View Image..."), this);
  exportImageAction_->setShortcut(QKeySequence(tr("Ctrl+Shift+E")));
  exportImageAction_->setStatusTip(tr("Save what the viewport shows as an image"));
  connect(exportImageAction_, &QAction::triggered, this, &MainWindow::exportViewImage);

  quitAction_ = new QAction(tr("&Quit"), this);
  quitAction_->setShortcut(QKeySequence::Quit);
  quitAction_->setMenuRole(QAction::QuitRole);
  connect(quitAction_, &QAction::triggered, this, &QWidget::close);

  undoAction_ = document_->undoStack()->createUndoAction(this, tr("&Undo"));
  undoAction_->setShortcut(QKeySequence::Undo);
  undoAction_->setIcon(style()->standardIcon(QStyle::SP_ArrowBack));
  redoAction_ = document_->undoStack()->createRedoAction(this, tr("&Redo"));
  redoAction_->setShortcut(QKeySequence::Redo);
  redoAction_->setIcon(style()->standardIcon(QStyle::SP_ArrowForward));

  frameAllAction_ = new QAction(tr("&Frame All"), this);
  frameAllAction_->setShortcut(QKeySequence(Qt::Key_Home));
  frameAllAction_->setStatusTip(tr("Aim the camera at the whole mesh"));
  connect(frameAllAction_, &QAction::triggered, viewport_, &Viewport::frameAll);
  frameSelectedAction_ = new QAction(tr("Frame &Selected"), this);
  frameSelectedAction_->setShortcut(QKeySequence(Qt::Key_F));
  frameSelectedAction_->setStatusTip(tr("Aim the camera at the selected handles"));
  connect(frameSelectedAction_, &QAction::triggered, viewport_, &Viewport::frameSelected);

  handlesAction_ = new QAction(tr("Show &Handles"), this);
  handlesAction_->setCheckable(true);
  handlesAction_->setChecked(true);
  handlesAction_->setShortcut(QKeySequence(tr("Shift+H")));
  connect(handlesAction_, &QAction::toggled, viewport_, &Viewport::setHandlesVisible);
  connect(viewport_, &Viewport::handlesVisibleChanged, handlesAction_, &QAction::setChecked);
  influenceAction_ = new QAction(tr("&Influence"), this);
  influenceAction_->setCheckable(true);
  influenceAction_->setShortcut(QKeySequence(tr("Ctrl+Shift+I")));
  influenceAction_->setStatusTip(tr("Colour the mesh by the selected handle's weight"));
  connect(influenceAction_, &QAction::toggled, viewport_, &Viewport::setInfluenceVisible);
  connect(viewport_, &Viewport::influenceVisibleChanged, influenceAction_, &QAction::setChecked);

  wireframeAction_ = new QAction(tr("&Wireframe"), this);
  wireframeAction_->setCheckable(true);
  wireframeAction_->setShortcut(QKeySequence(tr("Ctrl+Shift+W")));
  wireframeAction_->setStatusTip(tr("Draw the triangle edges over the shading"));
  connect(wireframeAction_, &QAction::toggled, viewport_, &Viewport::setWireframe);
  connect(viewport_, &Viewport::wireframeChanged, wireframeAction_, &QAction::setChecked);

  const auto viewAction = [this](const QString& text, const QString& shortcut, ViewPreset preset) {
    auto* action = new QAction(text, this);
    action->setShortcut(QKeySequence(shortcut));
    connect(action, &QAction::triggered, viewport_, [this, preset] { viewport_->showView(preset); });
    return action;
  };
  frontViewAction_ = viewAction(tr("F&ront"), tr("Ctrl+1"), ViewPreset::Front);
  sideViewAction_ = viewAction(tr("&Side"), tr("Ctrl+2"), ViewPreset::Side);
  threeQuarterViewAction_ = viewAction(tr("&Three-Quarter"), tr("Ctrl+3"), ViewPreset::ThreeQuarter);

  aboutAction_ = new QAction(tr("&About PoseMLS"), this);
  aboutAction_->setMenuRole(QAction::AboutRole);
  connect(aboutAction_, &QAction::triggered, this, &MainWindow::showAbout);
  aboutQtAction_ = new QAction(tr("About &Qt"), this);
  aboutQtAction_->setMenuRole(QAction::AboutQtRole);
  connect(aboutQtAction_, &QAction::triggered, qApp, &QApplication::aboutQt);
}

void MainWindow::createMenus() {
  QMenu* file = menuBar()->addMenu(tr("&File"));
  file->addAction(openAction_);
  recentMenu_ = file->addMenu(tr("Open &Recent"));
  recent_ = new RecentFiles(recentMenu_, this);
  connect(recent_, &RecentFiles::openRequested, this, &MainWindow::openFile);
  file->addAction(openFigureAction_);
  file->addAction(projectActions_->importAction());
  file->addAction(motionActions_->importMotionAction());
  file->addSeparator();
  file->addAction(projectActions_->saveAction());
  file->addAction(projectActions_->saveAsAction());
  file->addSeparator();
  file->addAction(exportImageAction_);
  file->addSeparator();
  file->addAction(quitAction_);

  QMenu* edit = menuBar()->addMenu(tr("&Edit"));
  edit->addAction(undoAction_);
  edit->addAction(redoAction_);

  // Filled by the rig and pose features; a menu shows once it has an action. Alt+R is
  // Reset Selected (as in Blender), so the Rig menu opens with Alt+I.
  rigMenu_ = menuBar()->addMenu(tr("R&ig"));
  poseMenu_ = menuBar()->addMenu(tr("&Pose"));
  for (QMenu* menu : {rigMenu_, poseMenu_}) {
    menu->menuAction()->setVisible(false);
    menu->installEventFilter(this);
  }

  QMenu* view = menuBar()->addMenu(tr("&View"));
  viewMenu_ = view;
  view->addAction(frameAllAction_);
  view->addAction(frameSelectedAction_);
  view->addAction(wireframeAction_);
  view->addAction(handlesAction_);
  view->addAction(influenceAction_);
  addOnionSkinActions(view, *viewport_, this);
  addDisplayProxyMenu(view, *document_);
  addAntialiasingMenu(view);
  view->addSeparator();
  view->addAction(frontViewAction_);
  view->addAction(sideViewAction_);
  view->addAction(threeQuarterViewAction_);
  view->addSeparator();
  // The open-file report's details.
  QAction* report = view->addAction(tr("Mesh &Report..."));
  report->setObjectName(QStringLiteral("meshReportAction"));
  connect(report, &QAction::triggered, this, [this] {
    auto* dialog = findChild<MeshReportDialog*>(QStringLiteral("meshReportDialog"));
    if (!dialog) dialog = new MeshReportDialog(*document_, this);
    dialog->show();
    dialog->raise();
  });
  meshFrameActions_->addTo(view);

  QMenu* help = menuBar()->addMenu(tr("&Help"));
  help->addAction(aboutAction_);
  help->addAction(aboutQtAction_);
}

bool MainWindow::eventFilter(QObject* watched, QEvent* event) {
  if (event->type() == QEvent::ActionAdded || event->type() == QEvent::ActionRemoved) {
    if (auto* menu = qobject_cast<QMenu*>(watched); menu == rigMenu_ || menu == poseMenu_) {
      menu->menuAction()->setVisible(!menu->actions().isEmpty());
    }
  }
  return QMainWindow::eventFilter(watched, event);
}

void MainWindow::createToolBar() {
  QToolBar* bar = addToolBar(tr("Main"));
  toolBar_ = bar;
  bar->setObjectName(QStringLiteral("mainToolBar"));  // for saveState
  bar->setToolButtonStyle(Qt::ToolButtonTextBesideIcon);
  bar->addAction(openAction_);
  bar->addSeparator();
  bar->addAction(undoAction_);
  bar->addAction(redoAction_);
  bar->addSeparator();
  bar->addAction(frameAllAction_);
  bar->addAction(wireframeAction_);
  bar->addSeparator();
  bar->addAction(frontViewAction_);
  bar->addAction(sideViewAction_);
  bar->addAction(threeQuarterViewAction_);
  poseActions_->populate(poseMenu_, bar);
  rigActions_->populate(rigMenu_, bar);
  (new IkActions(*document_, forwardingReporter(), this))->populate(rigMenu_);
  viewport_->addAction(rigActions_->editAction());  // Tab in the view only
}

void MainWindow::createStatusBar() {
  meshLabel_ = new QLabel(this);
  meshLabel_->setObjectName(QStringLiteral("meshStatusLabel"));
  deformLabel_ = new QLabel(this);
  deformLabel_->setObjectName(QStringLiteral("deformTimeLabel"));
  for (QLabel* label : {meshLabel_, deformLabel_}) {
    label->setContentsMargins(10, 0, 10, 0);
    statusBar()->addPermanentWidget(label);
  }
  weightsStatus_ = new WeightsStatus(*document_, this);
  statusBar()->addPermanentWidget(weightsStatus_);
  showDeformTime(-1.0);
}

void MainWindow::readSettings() {
  QSettings settings;
  if (!restoreGeometry(settings.value(kGeometryKey).toByteArray())) resize(1280, 860);
  restoreState(settings.value(kStateKey).toByteArray(), kDockLayoutVersion);
  keepOnScreen();
  wireframeAction_->setChecked(settings.value(kWireframeKey, false).toBool());
}

void MainWindow::writeSettings() const {
  QSettings settings;
  settings.setValue(kGeometryKey, saveGeometry());
  settings.setValue(kStateKey, saveState(kDockLayoutVersion));
  settings.setValue(kWireframeKey, wireframeAction_->isChecked());
}

void MainWindow::closeEvent(QCloseEvent* event) {
  if (!projectActions_->maybeSave()) {
    event->ignore();
    return;
  }
  writeSettings();
  recovery_->endSession();  // a clean exit leaves no recovery file
  event->accept();
}

bool MainWindow::guarded(const QString& title, const std::function<void()>& action) {
  return runGuarded(forwardingReporter(), title, action);
}

void MainWindow::reportError(const QString& title, const QString& message) {
  statusBar()->showMessage(title, 5000);
  if (reportError_) reportError_(title, message);
}

void MainWindow::openStartupFile(const QString& path) {
  if (recovery_->offerRecovery(recoveryQuestion_)) return;
  if (!path.isEmpty() && openFile(path)) return;
  // The bundled example project when it is there (a source checkout), else the bare figure.
  const QString example = QStringLiteral(POSEMLS_EXAMPLE_PROJECT);
  if (QFileInfo::exists(example) && openFile(example)) return;
  openFigure();
}

bool MainWindow::openFile(const QString& path) {
  if (!projectActions_->maybeSave()) return false;
  if (!openFromDisk(path)) {
    if (!QFileInfo::exists(path)) removeRecentFile(path);
    return false;
  }
  addRecentFile(document_->sourcePath());
  return true;
}

bool MainWindow::openFromDisk(const QString& path) {
  bool cancelled = false;
  // The reading runs on a worker thread (runWithProgress): the window stays responsive
  // and the user can cancel; the document changes only once everything is read.
  const auto open = [&] {
    LoadedScene scene;
    const QString label = tr("Opening %1...").arg(QFileInfo(path).fileName());
    switch (Document::fileKind(path)) {
      case Document::FileKind::Mesh:
        if (offersSkin(path)) {
          std::vector<std::string> notes;
          runWithProgress(this, label, [&](const ProgressCallback& progress) { scene = readSkinScene(path, notes, progress); });
          QStringList lines;
          for (const std::string& note : notes) lines << QString::fromStdString(note);
          if (!lines.isEmpty()) statusBar()->showMessage(tr("Skin imported; left out: %1").arg(lines.join("; ")), 10000);
          break;
        }
        runWithProgress(this, label, [&](const ProgressCallback& progress) { scene = readMeshScene(path, progress); });
        break;
      case Document::FileKind::Project: {
        // A project whose mesh went missing or changed: explain, and let the user locate it.
        Project project = loadProject(toPath(path));
        bool acceptChanged = false, modified = false;
        cancelled = !resolveProjectMesh(project, path, meshProblemQuestion_, acceptChanged, modified);
        if (cancelled) return;
        runWithProgress(this, label, [&](const ProgressCallback& progress) {
          scene = readProjectScene(std::move(project), path, acceptChanged, modified, progress);
        });
        break;
      }
      case Document::FileKind::Unknown: return document_->open(path);  // throws the message naming the file
    }
    document_->installScene(std::move(scene));
  };
  if (progressWaitsRunning() > 0) return false;  // a file is being opened already
  if (!guarded(tr("Cannot open file"), open) || cancelled) return false;
  if (!document_->filePath().isEmpty()) viewport_->applyViewSettings(document_->project()->view);
  diskChange_->trackDocument();
  return true;
}

bool MainWindow::offersSkin(const QString& path) {
  const QString suffix = QFileInfo(path).suffix().toLower();
  if ((suffix != "gltf" && suffix != "glb") || !gltfHasSkin(toPath(path))) return false;
  const QString text = tr("%1 is rigged: it has a skeleton (a glTF skin).\n\nUse its skeleton as the rig and its animations as "
                          "clips? The character is then posed by PoseMLS, not by the file's weights.")
                           .arg(QFileInfo(path).fileName());
  if (skinQuestion_) return skinQuestion_(text);
  return QMessageBox::question(this, tr("Rigged character"), text, QMessageBox::Yes | QMessageBox::No, QMessageBox::Yes) ==
         QMessageBox::Yes;
}

void MainWindow::openFigure() {
  if (!projectActions_->maybeSave()) return;
  guarded(tr("Cannot make the example figure"), [&] { document_->openFigure(); });
  diskChange_->trackDocument();
}

void MainWindow::chooseFileToOpen() {
  QSettings settings;
  const QString folder = settings.value(kLastFolderKey, QDir::homePath()).toString();
  const QString path = QFileDialog::getOpenFileName(this, tr("Open"), folder, Document::openFileFilter());
  if (path.isEmpty()) return;
  settings.setValue(kLastFolderKey, QFileInfo(path).absolutePath());
  openFile(path);
}

void MainWindow::exportViewImage() {
  const QString base =
      document_->filePath().isEmpty() ? QStringLiteral("figure") : QFileInfo(document_->filePath()).completeBaseName();
  QSettings settings;
  const QString folder = settings.value(kLastFolderKey, QDir::homePath()).toString();
  const QString path = QFileDialog::getSaveFileName(this, tr("Export View Image"), QDir(folder).filePath(base + ".png"),
                                                    tr("Images (*.png *.jpg)"));
  if (path.isEmpty()) return;
  guarded(tr("Cannot export the image"), [&] {
    const QImage image = viewport_->grabFramebuffer();
    if (image.isNull()) throw Error("the viewport has no picture to save (OpenGL is not running)");
    saveImage(image.convertToFormat(QImage::Format_RGB32), path);
    statusBar()->showMessage(tr("Saved %1").arg(QDir::toNativeSeparators(path)), 5000);
  });
}

void MainWindow::showAbout() {
  const QString gl = viewport_->glDescription();
  QMessageBox::about(
      this, tr("About PoseMLS"),
      tr("<h3>PoseMLS %1</h3><p>Posing and animating 3D characters by moving-least-squares "
         "deformation.</p><p>%2</p>")
          .arg(QCoreApplication::applicationVersion(), gl.isEmpty() ? tr("OpenGL not started") : gl.toHtmlEscaped()));
}

void MainWindow::addRecentFile(const QString& path) { recent_->add(path); }

void MainWindow::removeRecentFile(const QString& path) { recent_->remove(path); }

QStringList MainWindow::recentFiles() const { return recent_->files(); }

void MainWindow::updateTitle() {
  const QString name = document_->displayName().isEmpty() ? tr("untitled") : document_->displayName();
  setWindowFilePath(document_->filePath());
  setWindowTitle(tr("%1[*] - PoseMLS").arg(name));
  setWindowModified(!document_->undoStack()->isClean());
}

void MainWindow::updateMeshStatus() {
  const auto& mesh = document_->restMesh();
  // The open-file checks: one line here, the details in View > Mesh Report. A window
  // before its first mesh has nothing to report (its empty mesh read "no faces"), and a
  // clean mesh takes the previous mesh's warning away.
  const QString summary =
      mesh.vertexCount() == 0 ? QString() : meshReportSummary(document_->restMeshReport(), document_->displayName());
  if (!summary.isEmpty()) statusBar()->showMessage(summary, 15000);
  else if (!meshWarning_.isEmpty() && statusBar()->currentMessage() == meshWarning_)
    statusBar()->clearMessage();
  meshWarning_ = summary;
  const QLocale locale;
  meshLabel_->setText(tr("%1 vertices, %2 triangles, %3 up")
                          .arg(locale.toString(qulonglong(mesh.vertexCount())), locale.toString(qulonglong(mesh.faceCount())),
                               QString::fromLatin1(upAxisName(document_->meshFrame().upAxis))));
}

void MainWindow::showDeformTime(double milliseconds) {
  if (!(milliseconds >= 0.0) || !std::isfinite(milliseconds)) {
    deformLabel_->setText(tr("deform: %1 ms").arg(QChar(0x2013)));
  } else {
    deformLabel_->setText(tr("deform: %1 ms").arg(milliseconds, 0, 'f', milliseconds < 10.0 ? 2 : 1));
  }
}

QString MainWindow::droppedFile(const QMimeData* mime) {
  if (!mime || !mime->hasUrls()) return {};
  for (const QUrl& url : mime->urls()) {
    if (url.isLocalFile() && Document::canOpen(url.toLocalFile())) return url.toLocalFile();
  }
  return {};
}

void MainWindow::dragEnterEvent(QDragEnterEvent* event) {
  if (!droppedFile(event->mimeData()).isEmpty()) event->acceptProposedAction();
}

void MainWindow::dropEvent(QDropEvent* event) {
  const QString path = droppedFile(event->mimeData());
  if (path.isEmpty()) return;
  event->acceptProposedAction();
  // Queued: an error dialog must not open while the drag source waits for the drop.
  QMetaObject::invokeMethod(
      this, [this, path] { openFile(path); }, Qt::QueuedConnection);
}

}  // namespace posemls::ui
