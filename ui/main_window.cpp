#include "main_window.h"

#include <QAction>
#include <QApplication>
#include <QCloseEvent>
#include <QDir>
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
#include <QSettings>
#include <QStatusBar>
#include <QStyle>
#include <QToolBar>
#include <QUndoStack>
#include <QUrl>
#include <cmath>
#include <exception>

#include "document.h"
#include "posemls/errors.h"
#include "screenshot.h"
#include "viewport.h"

namespace posemls::ui {

namespace {

const QString kGeometryKey = QStringLiteral("mainWindow/geometry");
const QString kStateKey = QStringLiteral("mainWindow/state");
const QString kRecentFilesKey = QStringLiteral("recentFiles");
const QString kWireframeKey = QStringLiteral("view/wireframe");
const QString kLastFolderKey = QStringLiteral("lastFolder");

}  // namespace

MainWindow::MainWindow(QWidget* parent)
    : QMainWindow(parent), document_(new Document(this)), viewport_(new Viewport(*document_, this)) {
  setObjectName(QStringLiteral("mainWindow"));
  setCentralWidget(viewport_);
  setAcceptDrops(true);
  reportError_ = [this](const QString& title, const QString& message) { QMessageBox::critical(this, title, message); };

  createActions();
  createMenus();
  createToolBar();
  createStatusBar();

  connect(document_, &Document::meshChanged, this, &MainWindow::updateMeshStatus);
  connect(document_, &Document::meshChanged, this, &MainWindow::updateTitle);
  connect(document_->undoStack(), &QUndoStack::cleanChanged, this, &MainWindow::updateTitle);
  connect(viewport_, &Viewport::renderingFailed, this,
          [this](const QString& message) { reportError(tr("Cannot draw the view"), message); });

  readSettings();
  updateTitle();
  updateMeshStatus();
}

MainWindow::~MainWindow() = default;

void MainWindow::setErrorReporter(ErrorReporter reporter) { reportError_ = std::move(reporter); }

void MainWindow::createActions() {
  openAction_ = new QAction(style()->standardIcon(QStyle::SP_DialogOpenButton), tr("&Open Mesh..."), this);
  openAction_->setShortcut(QKeySequence::Open);
  openAction_->setStatusTip(tr("Open a mesh (OBJ, PLY, OFF, STL, glTF, GLB)"));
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
  file->addAction(openFigureAction_);
  file->addSeparator();
  file->addAction(exportImageAction_);
  file->addSeparator();
  file->addAction(quitAction_);

  QMenu* edit = menuBar()->addMenu(tr("&Edit"));
  edit->addAction(undoAction_);
  edit->addAction(redoAction_);

  // Filled by the rig and pose features; a menu shows once it has an action.
  rigMenu_ = menuBar()->addMenu(tr("&Rig"));
  poseMenu_ = menuBar()->addMenu(tr("&Pose"));
  for (QMenu* menu : {rigMenu_, poseMenu_}) {
    menu->menuAction()->setVisible(false);
    menu->installEventFilter(this);
  }

  QMenu* view = menuBar()->addMenu(tr("&View"));
  view->addAction(frameAllAction_);
  view->addAction(wireframeAction_);
  view->addSeparator();
  view->addAction(frontViewAction_);
  view->addAction(sideViewAction_);
  view->addAction(threeQuarterViewAction_);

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
  showDeformTime(-1.0);
}

void MainWindow::readSettings() {
  QSettings settings;
  if (!restoreGeometry(settings.value(kGeometryKey).toByteArray())) resize(1280, 860);
  restoreState(settings.value(kStateKey).toByteArray());
  recentFiles_ = settings.value(kRecentFilesKey).toStringList();
  while (recentFiles_.size() > kMaxRecentFiles) recentFiles_.removeLast();
  wireframeAction_->setChecked(settings.value(kWireframeKey, false).toBool());
  rebuildRecentMenu();
}

void MainWindow::writeSettings() const {
  QSettings settings;
  settings.setValue(kGeometryKey, saveGeometry());
  settings.setValue(kStateKey, saveState());
  settings.setValue(kRecentFilesKey, recentFiles_);
  settings.setValue(kWireframeKey, wireframeAction_->isChecked());
}

void MainWindow::closeEvent(QCloseEvent* event) {
  writeSettings();
  event->accept();
}

bool MainWindow::guarded(const QString& title, const std::function<void()>& action) {
  try {
    action();
    return true;
  } catch (const posemls::Error& e) {
    reportError(title, QString::fromStdString(e.what()));
  } catch (const std::exception& e) {
    reportError(title, tr("Unexpected error: %1").arg(QString::fromStdString(e.what())));
  }
  return false;
}

void MainWindow::reportError(const QString& title, const QString& message) {
  statusBar()->showMessage(title, 5000);
  if (reportError_) reportError_(title, message);
}

void MainWindow::openStartupFile(const QString& path) {
  if (!path.isEmpty() && openFile(path)) return;
  // The bundled example project when it is there (a source checkout), else the bare figure.
  const QString example = QStringLiteral(POSEMLS_EXAMPLE_PROJECT);
  if (QFileInfo::exists(example) && openFile(example)) return;
  openFigure();
}

bool MainWindow::openFile(const QString& path) {
  if (!guarded(tr("Cannot open file"), [&] { document_->open(path); })) {
    if (!QFileInfo::exists(path)) removeRecentFile(path);
    return false;
  }
  addRecentFile(document_->filePath());
  return true;
}

void MainWindow::openFigure() {
  guarded(tr("Cannot make the example figure"), [&] { document_->openFigure(); });
}

void MainWindow::chooseFileToOpen() {
  QSettings settings;
  const QString folder = settings.value(kLastFolderKey, QDir::homePath()).toString();
  const QString path = QFileDialog::getOpenFileName(this, tr("Open Mesh"), folder, Document::openFileFilter());
  if (path.isEmpty()) return;
  settings.setValue(kLastFolderKey, QFileInfo(path).absolutePath());
  openFile(path);
}

void MainWindow::exportViewImage() {
  const QString base = document_->filePath().isEmpty() ? QStringLiteral("figure") : QFileInfo(document_->filePath()).completeBaseName();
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
  QMessageBox::about(this, tr("About PoseMLS"),
                     tr("<h3>PoseMLS %1</h3><p>Posing and animating 3D characters by moving-least-squares "
                        "deformation.</p><p>%2</p>")
                         .arg(QCoreApplication::applicationVersion(), gl.isEmpty() ? tr("OpenGL not started") : gl.toHtmlEscaped()));
}

void MainWindow::addRecentFile(const QString& path) {
  if (path.isEmpty()) return;
  recentFiles_.removeAll(path);
  recentFiles_.prepend(path);
  while (recentFiles_.size() > kMaxRecentFiles) recentFiles_.removeLast();
  rebuildRecentMenu();
  writeSettings();
}

void MainWindow::removeRecentFile(const QString& path) {
  if (recentFiles_.removeAll(QFileInfo(path).absoluteFilePath()) + recentFiles_.removeAll(path) == 0) return;
  rebuildRecentMenu();
  writeSettings();
}

void MainWindow::clearRecentFiles() {
  recentFiles_.clear();
  rebuildRecentMenu();
  writeSettings();
}

void MainWindow::rebuildRecentMenu() {
  recentMenu_->clear();
  for (int i = 0; i < recentFiles_.size(); ++i) {
    const QString path = recentFiles_[i];
    const QString label = i < 9 ? tr("&%1 %2").arg(i + 1).arg(QFileInfo(path).fileName()) : QFileInfo(path).fileName();
    QAction* action = recentMenu_->addAction(label);
    action->setToolTip(QDir::toNativeSeparators(path));
    action->setStatusTip(QDir::toNativeSeparators(path));
    connect(action, &QAction::triggered, this, [this, path] { openFile(path); });
  }
  if (!recentFiles_.isEmpty()) recentMenu_->addSeparator();
  QAction* clear = recentMenu_->addAction(tr("&Clear Menu"));
  clear->setEnabled(!recentFiles_.isEmpty());
  connect(clear, &QAction::triggered, this, &MainWindow::clearRecentFiles);
  recentMenu_->setEnabled(!recentFiles_.isEmpty());
}

void MainWindow::updateTitle() {
  const QString name = document_->displayName().isEmpty() ? tr("untitled") : document_->displayName();
  setWindowFilePath(document_->filePath());
  setWindowTitle(tr("%1[*] - PoseMLS").arg(name));
  setWindowModified(!document_->undoStack()->isClean());
}

void MainWindow::updateMeshStatus() {
  const auto& mesh = document_->restMesh();
  const QLocale locale;
  meshLabel_->setText(tr("%1 vertices, %2 triangles")
                          .arg(locale.toString(qulonglong(mesh.vertexCount())), locale.toString(qulonglong(mesh.faceCount()))));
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
  QMetaObject::invokeMethod(this, [this, path] { openFile(path); }, Qt::QueuedConnection);
}

}  // namespace posemls::ui
