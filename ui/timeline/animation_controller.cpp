#include "timeline/animation_controller.h"

#include <QAction>
#include <QDir>
#include <QFileDialog>
#include <QFileInfo>
#include <QLabel>
#include <QMainWindow>
#include <QMenu>
#include <QMenuBar>
#include <QSettings>
#include <QStandardPaths>
#include <QStatusBar>
#include <QUndoStack>
#include <exception>

#include "common/eigen_qt.h"
#include "dialogs/export_dialog.h"
#include "dialogs/shortcuts_dialog.h"
#include "document/document.h"
#include "posemls/mesh/mesh_io.h"
#include "timeline/clip_editor.h"
#include "timeline/graph_editor_dock.h"
#include "timeline/graph_editor_widget.h"
#include "timeline/playback_controller.h"
#include "timeline/timeline_dock.h"

namespace posemls::ui {

namespace {

/// The menu of the window's menu bar titled `title` (ignoring '&'), or nullptr.
QMenu* menuTitled(QMainWindow& window, const QString& title) {
  for (QAction* action : window.menuBar()->actions())
    if (action->menu() && action->text().remove(QLatin1Char('&')) == title) return action->menu();
  return nullptr;
}

/// The keys the viewport handles itself, listed in the shortcuts window.
QList<QAction*> viewportKeyList(QObject* owner) {
  const std::pair<const char*, const char*> keys[] = {
      {"Grab (move) the selected handles", "G"},
      {"Rotate the selected handles (twist: the ring about the bone)", "R"},
      {"Scale the selected handles", "S"},
      {"Constrain to the X / Y / Z axis (Shift: the plane across it)", "X"},
      {"Constrain to the Y axis", "Y"},
      {"Constrain to the Z axis", "Z"},
      {"Confirm a transform", "Return"},
      {"Cancel a transform or end a bone chain (also right-click)", "Esc"},
      {"Orbit (Alt + left drag for trackpads)", "Middle drag"},
      {"Pan", "Shift+Middle drag"},
  };
  QList<QAction*> list;
  for (const auto& [text, key] : keys) {
    auto* action = new QAction(QObject::tr(text), owner);
    action->setShortcut(QKeySequence(QString::fromLatin1(key)));
    if (action->shortcut().isEmpty()) action->setText(action->text() + QStringLiteral(" (") + QLatin1String(key) + ')');
    list << action;
  }
  return list;
}

}  // namespace

AnimationController::AnimationController(QMainWindow& window, Document& document, ErrorReporter reportError,
                                         RecoveryStore recovery)
    : QObject(&window),
      window_(window),
      document_(document),
      reportError_(std::move(reportError)),
      recovery_(std::move(recovery)),
      dock_(new TimelineDock(&window)) {
  setObjectName(QStringLiteral("animationController"));
  chooseFile_ = [this](const QString& title, const QString& suggested, const QString& filter) {
    return QFileDialog::getSaveFileName(&window_, title, suggested, filter);
  };
  clipEditor_ = std::make_unique<UndoStackClipEditor>(
      document_.undoStack(), [this]() -> const Clip* { return document_.project() ? &document_.clip() : nullptr; },
      [this](const Clip& clip) { document_.restoreClip(clip); },
      [this](const Clip* preview) {  // a key drag shows its pose live, without an undo step
        if (!document_.project()) return;
        document_.previewPose(sampleClip(preview ? *preview : document_.clip(), document_.rig(), document_.currentFrame()));
      });
  dock_->setClipEditor(clipEditor_.get());
  window.addDockWidget(Qt::BottomDockWidgetArea, dock_);
  connect(&document_, &QObject::destroyed, dock_, [dock = dock_] { dock->setClip(nullptr); });
  graphDock_ = new GraphEditorDock(&window);
  graphDock_->graph()->setClipEditor(clipEditor_.get());
  window.addDockWidget(Qt::BottomDockWidgetArea, graphDock_);
  graphDock_->hide();  // View > Graph Editor
  connect(&document_, &QObject::destroyed, graphDock_, [dock = graphDock_] { dock->graph()->setClip(nullptr); });
  connect(graphDock_->graph(), &GraphEditorWidget::editFailed, this,
          [this](const QString& message) { reportError_(tr("Cannot edit the clip"), message); });

  autosaver_ = new Autosaver([this] { autosaveNow(); }, [this] { return !document_.undoStack()->isClean(); }, this);
  autosaver_->setErrorHandler([this](const QString& message) {
    window_.statusBar()->showMessage(tr("Autosave failed: %1").arg(message), 10000);
  });
  fpsLabel_ = new QLabel(&window);
  fpsLabel_->setObjectName(QStringLiteral("playbackFpsLabel"));
  window.statusBar()->addPermanentWidget(fpsLabel_);
  fpsLabel_->hide();

  createActions(window);
  connectDocument();
  updateClip();
}

AnimationController::~AnimationController() {
  // The window deletes its children in creation order: the document may be gone already.
  if (dock_) {
    dock_->setClip(nullptr);
    dock_->setClipEditor(nullptr);
  }
  if (graphDock_) {
    graphDock_->graph()->setClip(nullptr);
    graphDock_->graph()->setClipEditor(nullptr);
  }
}

void AnimationController::createActions(QMainWindow& window) {
  exportGltfAction_ = new QAction(tr("Export &glTF..."), this);
  exportGltfAction_->setShortcut(QKeySequence(tr("Ctrl+E")));
  exportGltfAction_->setStatusTip(tr("Bake the active clip and write it as glTF 2.0 morph-target animation"));
  connect(exportGltfAction_, &QAction::triggered, this, &AnimationController::showExportDialog);
  exportPoseAction_ = new QAction(tr("Export &Pose as Mesh..."), this);
  exportPoseAction_->setStatusTip(tr("Write the mesh as posed at the current frame (OBJ or PLY)"));
  connect(exportPoseAction_, &QAction::triggered, this, &AnimationController::choosePoseFile);
  shortcutsAction_ = new QAction(tr("&Keyboard Shortcuts"), this);
  shortcutsAction_->setShortcut(QKeySequence(tr("Ctrl+/")));
  connect(shortcutsAction_, &QAction::triggered, this, &AnimationController::showShortcuts);
  viewportKeys_ = viewportKeyList(this);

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
  QMenu* playback = new QMenu(tr("Play&back"), &window);  // Alt+P is the Pose menu
  playback->addActions(dock_->shortcutActions());
  // Space, the arrows and I belong to the viewport and the timeline: window-wide they
  // would take the arrow keys from every spin box and text field of the docks.
  for (QAction* action : dock_->shortcutActions()) {
    action->setShortcutContext(Qt::WidgetWithChildrenShortcut);
    dock_->addAction(action);
    if (QWidget* view = window.centralWidget()) view->addAction(action);
  }
  QAction* graphToggle = graphDock_->toggleViewAction();
  graphToggle->setObjectName(QStringLiteral("graphEditorAction"));
  graphToggle->setText(tr("&Graph Editor"));
  if (QMenu* view = menuTitled(window, tr("View"))) view->addAction(graphToggle);
  QMenu* help = menuTitled(window, tr("Help"));
  window.menuBar()->insertMenu(help ? help->menuAction() : nullptr, playback);
  if (help) {
    help->insertAction(help->actions().value(0), shortcutsAction_);
  } else {
    window.addAction(shortcutsAction_);
  }
}

void AnimationController::connectDocument() {
  // The clip object may be replaced (a new project, a rig undo restoring every clip).
  for (auto signal : {&Document::meshChanged, &Document::clipChanged, &Document::rigChanged})
    connect(&document_, signal, this, &AnimationController::updateClip);
  connect(&document_, &Document::filePathChanged, this, &AnimationController::updateClip);
  connect(&document_, &Document::selectionChanged, this, &AnimationController::updateHandleFilter);
  PlaybackController* playback = dock_->playback();
  connect(playback, &PlaybackController::frameChanged, &document_, &Document::setCurrentFrame);
  connect(&document_, &Document::currentFrameChanged, playback, &PlaybackController::setCurrentFrame);
  connect(&document_, &Document::currentFrameChanged, graphDock_->graph(), &GraphEditorWidget::setCurrentFrame);
  connect(playback, &PlaybackController::achievedFpsMeasured, this, [this](double fps) {
    fpsLabel_->setText(tr("playback: %1 fps").arg(fps, 0, 'f', 1));
    fpsLabel_->show();
  });
  connect(playback, &PlaybackController::playingChanged, this, [this](bool playing) {
    if (!playing) fpsLabel_->hide();
    // While it plays the view may draw the display proxy; stopped, the full mesh.
    if (playing) document_.beginInteraction();
    else document_.endInteraction();
  });
  connect(playback, &PlaybackController::playbackFailed, this,
          [this](const QString& message) { reportError_(tr("Playback stopped"), message); });
  connect(dock_, &TimelineDock::editFailed, this, [this](const QString& message) { reportError_(tr("Cannot edit the clip"), message); });
  connect(dock_->insertKeyAction(), &QAction::triggered, this, [this] {
    if (!document_.project()) return;
    dock_->insertPoseKeys(document_.rig(), document_.pose(), selectedHandleNames());
  });
  QAction* autoKey = dock_->autoKeyAction();
  autoKey->setChecked(document_.autoKey());
  connect(autoKey, &QAction::toggled, &document_, &Document::setAutoKey);
}

void AnimationController::updateClip() {
  dock_->setClip(document_.project() ? &document_.clip() : nullptr);
  dock_->refresh();
  graphDock_->graph()->setClip(document_.project() ? &document_.clip() : nullptr);
  if (document_.project()) {
    dock_->playback()->setCurrentFrame(document_.currentFrame());
    graphDock_->graph()->setCurrentFrame(document_.currentFrame());
  }
  updateHandleFilter();
}

QStringList AnimationController::selectedHandleNames() const {
  QStringList names;
  if (document_.project())
    for (int handle : document_.selection())
      if (handle >= 0 && std::size_t(handle) < document_.rig().handles.size())
        names << QString::fromStdString(document_.rig().handles[std::size_t(handle)].name);
  return names;
}

void AnimationController::updateHandleFilter() {
  dock_->setHandleFilter(selectedHandleNames());
  graphDock_->graph()->setHandleFilter(selectedHandleNames());
}

TimelineDock* AnimationController::timelineDock() const { return dock_.data(); }

GraphEditorDock* AnimationController::graphEditorDock() const { return graphDock_.data(); }

ExportDialog* AnimationController::exportDialog() const { return exportDialog_.data(); }

void AnimationController::autosaveNow() {
  if (!document_.project()) return;
  recovery_.write(*document_.project(), document_.filePath(), document_.meshPath());
}

QString AnimationController::suggestedPath(const QString& extension) const {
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

void AnimationController::showExportDialog() {
  if (exportDialog_) {
    exportDialog_->raise();
    exportDialog_->activateWindow();
    return;
  }
  const Deformer* deformer = document_.project() ? document_.deformer() : nullptr;
  if (!deformer) {
    reportError_(tr("Cannot export glTF"),
                 document_.project() && !document_.rig().handles.empty()
                     ? tr("The weights are still being computed; try again when they are ready.")
                     : tr("The scene has no rig: add handles and animate them first."));
    return;
  }
  try {
    autosaver_->saveNow();  // an export is a moment worth a recovery point
    exportDialog_ = new ExportDialog(document_.restMesh(), *deformer, document_.project()->clips, suggestedPath(".glb"), &window_);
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

void AnimationController::choosePoseFile() {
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

bool AnimationController::exportPoseAsMesh(const QString& path) {
  try {
    Mesh posed = document_.restMesh();
    posed.positions = document_.positions();
    saveMesh(posed, toPath(path), &document_.normals());
    window_.statusBar()->showMessage(tr("Wrote the pose at frame %1 to %2").arg(document_.currentFrame()).arg(path), 5000);
    return true;
  } catch (const std::exception& e) {
    reportError_(tr("Cannot export the pose"), QString::fromStdString(e.what()));
    return false;
  }
}

void AnimationController::showShortcuts() {
  auto* dialog = new ShortcutsDialog(&window_, viewportKeys_, &window_);
  dialog->setAttribute(Qt::WA_DeleteOnClose);
  dialog->show();
}

bool AnimationController::offerRecovery(const RecoveryQuestion& question) {
  bool recovered = false;
  for (const RecoveryCandidate& candidate : recovery_.orphans()) {
    if (recovered) continue;  // one document at a time: the others wait for the next start
    if (question(candidate)) {
      // Beside the project it stands for, so the mesh path and Save behave as before the crash.
      const QFileInfo original(candidate.originalPath);
      const QString folder = candidate.originalPath.isEmpty() ? recovery_.folder() : original.absolutePath();
      const QString stem = candidate.originalPath.isEmpty() ? tr("untitled") : original.completeBaseName();
      QString target = folder + QLatin1Char('/') + tr("%1 (recovered).posemls").arg(stem);
      for (int n = 2; QFileInfo::exists(target); ++n)
        target = folder + QLatin1Char('/') + tr("%1 (recovered %2).posemls").arg(stem).arg(n);
      try {
        if (!QFile::copy(candidate.recoveryPath, target)) throw Error("cannot write '" + target.toStdString() + "'");
        document_.open(target);
        recovered = true;
      } catch (const std::exception& e) {
        reportError_(tr("Cannot recover the session"), QString::fromStdString(e.what()));
        continue;  // keep the recovery file for another try
      }
    }
    RecoveryStore::remove(candidate);  // recovered, or declined
  }
  return recovered;
}

void AnimationController::endSession() { recovery_.discard(); }

}  // namespace posemls::ui
