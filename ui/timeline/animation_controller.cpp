#include "timeline/animation_controller.h"

#include <QAction>
#include <QLabel>
#include <QMainWindow>
#include <QMenu>
#include <QMenuBar>
#include <QStatusBar>

#include "common/menu_lookup.h"
#include "dialogs/shortcuts_dialog.h"
#include "document/display_state.h"
#include "document/document.h"
#include "timeline/clip_editor.h"
#include "timeline/graph_editor_dock.h"
#include "timeline/graph_editor_widget.h"
#include "timeline/playback_controller.h"
#include "timeline/timeline_dock.h"

namespace posemls::ui {

namespace {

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

AnimationController::AnimationController(QMainWindow& window, Document& document, ErrorReporter reportError)
    : QObject(&window),
      window_(window),
      document_(document),
      reportError_(std::move(reportError)),
      clipEditor_(std::make_unique<DocumentClipEditor>(document)),
      dock_(new TimelineDock(&window)) {
  setObjectName(QStringLiteral("animationController"));
  dock_->setClipEditor(clipEditor_.get());
  connect(dock_, &TimelineDock::clipChosen, &document_, &Document::setActiveClip);
  window.addDockWidget(Qt::BottomDockWidgetArea, dock_);
  connect(&document_, &QObject::destroyed, dock_, [dock = dock_] { dock->setClip(nullptr); });
  graphDock_ = new GraphEditorDock(&window);
  graphDock_->graph()->setClipEditor(clipEditor_.get());
  // Below the timeline, not beside it: side by side their controls summed to more than a
  // 1,600-px screen.
  window.addDockWidget(Qt::BottomDockWidgetArea, graphDock_, Qt::Vertical);
  graphDock_->hide();  // View > Graph Editor
  connect(&document_, &QObject::destroyed, graphDock_, [dock = graphDock_] { dock->graph()->setClip(nullptr); });
  connect(graphDock_->graph(), &GraphEditorWidget::editFailed, this,
          [this](const QString& message) { reportError_(tr("Cannot edit the clip"), message); });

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
  shortcutsAction_ = new QAction(tr("&Keyboard Shortcuts"), this);
  shortcutsAction_->setShortcut(QKeySequence(tr("Ctrl+/")));
  connect(shortcutsAction_, &QAction::triggered, this, &AnimationController::showShortcuts);
  viewportKeys_ = viewportKeyList(this);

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
    if (playing) document_.display().beginInteraction();
    else
      document_.display().endInteraction();
  });
  connect(playback, &PlaybackController::playbackFailed, this,
          [this](const QString& message) { reportError_(tr("Playback stopped"), message); });
  connect(dock_, &TimelineDock::editFailed, this,
          [this](const QString& message) { reportError_(tr("Cannot edit the clip"), message); });
  connect(dock_->insertKeyAction(), &QAction::triggered, this, [this] {
    if (!document_.project()) return;
    std::vector<std::string> names;
    for (const QString& name : selectedHandleNames()) names.push_back(name.toStdString());
    runGuarded(reportError_, tr("Insert key"), [&] { document_.insertKeys(names); });
  });
  QAction* autoKey = dock_->autoKeyAction();
  autoKey->setChecked(document_.autoKey());
  connect(autoKey, &QAction::toggled, &document_, &Document::setAutoKey);
}

void AnimationController::updateClip() {
  dock_->setClip(document_.project() ? &document_.clip() : nullptr);
  if (document_.project()) {
    QStringList names;
    for (const Clip& clip : document_.project()->clips) names << QString::fromStdString(clip.name);
    dock_->setClipNames(names, document_.project()->activeClip);
  }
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

void AnimationController::showShortcuts() {
  auto* dialog = new ShortcutsDialog(&window_, viewportKeys_, &window_);
  dialog->setAttribute(Qt::WA_DeleteOnClose);
  dialog->show();
}

}  // namespace posemls::ui
