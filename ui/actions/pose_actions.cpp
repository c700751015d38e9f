#include "actions/pose_actions.h"

#include <QAction>
#include <QActionGroup>
#include <QMenu>
#include <QToolBar>
#include <tuple>

#include "document/document.h"
#include "tools/pose_tool.h"

namespace posemls::ui {

PoseActions::PoseActions(Document& document, PoseTool& tool, ErrorReporter report, QObject* parent)
    : QObject(parent), document_(document), tool_(tool), report_(std::move(report)) {
  const auto make = [this](const QString& text, const QKeySequence& shortcut, const QString& name, auto slot) {
    auto* action = new QAction(text, this);
    action->setShortcut(shortcut);
    action->setObjectName(name);
    connect(action, &QAction::triggered, this, slot);
    return action;
  };
  resetSelected_ = make(tr("Reset &Selected"), QKeySequence(tr("Alt+R")), "resetSelectedAction", &PoseActions::resetSelected);
  resetAll_ = make(tr("Reset &All"), QKeySequence(tr("Alt+Shift+R")), "resetAllAction", &PoseActions::resetAll);
  copy_ = make(tr("&Copy Pose"), QKeySequence::Copy, "copyPoseAction", &PoseActions::copy);
  paste_ = make(tr("&Paste Pose"), QKeySequence::Paste, "pastePoseAction", &PoseActions::paste);
  pasteFlipped_ = make(tr("Paste &Flipped"), QKeySequence(tr("Ctrl+Shift+V")), "pasteFlippedAction", &PoseActions::pasteFlipped);
  mirror_ = make(tr("&Mirror Pose"), QKeySequence(tr("Ctrl+M")), "mirrorPoseAction", &PoseActions::mirror);
  autoKey_ = new QAction(tr("Auto &Keying"), this);
  autoKey_->setObjectName("autoKeyAction");
  autoKey_->setCheckable(true);
  autoKey_->setChecked(document_.autoKey());
  autoKey_->setStatusTip(tr("Key the handles you pose at the current frame"));
  connect(autoKey_, &QAction::toggled, this, [this](bool on) { document_.setAutoKey(on); });

  gizmoGroup_ = new QActionGroup(this);
  for (const auto& [text, kind, name] : {std::tuple{tr("Move"), GizmoKind::Translate, "moveGizmoAction"},
                                         std::tuple{tr("Rotate"), GizmoKind::Rotate, "rotateGizmoAction"},
                                         std::tuple{tr("Scale"), GizmoKind::Scale, "scaleGizmoAction"}}) {
    QAction* action = gizmoGroup_->addAction(text);
    action->setObjectName(name);
    action->setCheckable(true);
    action->setChecked(tool_.gizmoKind() == kind);
    action->setStatusTip(tr("The gizmo on the selected handle (or G, R, S in the view)"));
    connect(action, &QAction::triggered, this, [this, k = kind] { tool_.setGizmoKind(k); });
  }
  spaceGroup_ = new QActionGroup(this);
  for (const auto& [text, space, name] : {std::tuple{tr("Local"), TransformSpace::Local, "localSpaceAction"},
                                          std::tuple{tr("Parent"), TransformSpace::Parent, "parentSpaceAction"}}) {
    QAction* action = spaceGroup_->addAction(text);
    action->setObjectName(name);
    action->setCheckable(true);
    action->setChecked(tool_.space() == space);
    action->setStatusTip(tr("The gizmo's axes: the handle's own, or its parent's"));
    connect(action, &QAction::triggered, this, [this, s = space] { tool_.setSpace(s); });
  }
  connect(&document_, &Document::selectionChanged, this, &PoseActions::updateEnabled);
  connect(&document_, &Document::rigChanged, this, &PoseActions::updateEnabled);
  updateEnabled();
}

void PoseActions::populate(QMenu* menu, QToolBar* toolBar) {
  menu->addAction(resetSelected_);
  menu->addAction(resetAll_);
  menu->addSeparator();
  menu->addAction(copy_);
  menu->addAction(paste_);
  menu->addAction(pasteFlipped_);
  menu->addAction(mirror_);
  menu->addSeparator();
  menu->addAction(autoKey_);
  menu->addSeparator();
  menu->addActions(gizmoGroup_->actions());
  menu->addSeparator();
  menu->addActions(spaceGroup_->actions());
  toolBar->addSeparator();
  toolBar->addActions(gizmoGroup_->actions());
  toolBar->addActions(spaceGroup_->actions());
}

std::vector<std::string> PoseActions::selectedNames() const {
  std::vector<std::string> names;
  for (int h : document_.selection()) names.push_back(document_.rig().handles[std::size_t(h)].name);
  return names;
}

void PoseActions::updateEnabled() {
  const bool rig = !document_.rig().handles.empty();
  const bool selected = !document_.selection().empty();
  resetSelected_->setEnabled(selected);
  for (QAction* a : {resetAll_, copy_, mirror_}) a->setEnabled(rig);
  paste_->setEnabled(rig && hasClipboard());
  pasteFlipped_->setEnabled(rig && hasClipboard());
}

void PoseActions::resetSelected() {
  runGuarded(report_, tr("Cannot reset the pose"), [&] {
    Pose pose = document_.pose();
    resetHandles(pose, document_.rig(), selectedNames());
    document_.setPose(pose, tr("Reset Selected"));
  });
}

void PoseActions::resetAll() {
  runGuarded(report_, tr("Cannot reset the pose"), [&] {
    Pose pose = document_.pose();
    resetPose(pose);
    document_.setPose(pose, tr("Reset Pose"));
  });
}

void PoseActions::copy() {
  runGuarded(report_, tr("Cannot copy the pose"), [&] {
    clipboard_ = copyPose(document_.rig(), document_.pose(), selectedNames());
    updateEnabled();
  });
}

void PoseActions::paste() {
  runGuarded(report_, tr("Cannot paste the pose"), [&] {
    Pose pose = document_.pose();
    pastePose(clipboard_, document_.rig(), pose);
    document_.setPose(pose, tr("Paste Pose"));
  });
}

void PoseActions::pasteFlipped() {
  runGuarded(report_, tr("Cannot paste the pose"), [&] {
    Pose pose = document_.pose();
    PasteOptions options;
    options.flipped = true;
    pastePose(clipboard_, document_.rig(), pose, options);
    document_.setPose(pose, tr("Paste Flipped"));
  });
}

void PoseActions::mirror() {
  runGuarded(report_, tr("Cannot mirror the pose"), [&] {
    MirrorOptions options;
    options.only = selectedNames();
    document_.setPose(mirrorPose(document_.rig(), document_.pose(), options), tr("Mirror Pose"));
  });
}

}  // namespace posemls::ui
