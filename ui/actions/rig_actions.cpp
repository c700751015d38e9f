#include "actions/rig_actions.h"

#include <QAction>
#include <QApplication>
#include <QFileDialog>
#include <QFileInfo>
#include <QPointer>
#include <QMainWindow>
#include <QMenu>
#include <QStatusBar>
#include <QToolBar>
#include <algorithm>

#include "common/eigen_qt.h"
#include "common/progress_wait.h"
#include "docks/fit_report_dock.h"
#include "document/document.h"
#include "posemls/rig/rig_io.h"
#include "posemls/rig/rig_ops.h"
#include "posemls/base/errors.h"
#include "tools/marker_tool.h"
#include "tools/rig_tool.h"

namespace posemls::ui {

RigActions::RigActions(Document& document, RigTool& tool, MarkerTool& markers, QWidget* dialogParent, ErrorReporter report,
                       QObject* parent)
    : QObject(parent),
      document_(document),
      tool_(tool),
      dialogParent_(dialogParent),
      report_(std::move(report)),
      markerTool_(markers) {
  edit_ = new QAction(tr("&Edit Rig"), this);
  edit_->setObjectName("editRigAction");
  edit_->setCheckable(true);
  edit_->setShortcut(QKeySequence(Qt::Key_Tab));
  edit_->setShortcutContext(Qt::WidgetWithChildrenShortcut);
  edit_->setStatusTip(tr("Show the rest pose to move joints, add and remove handles (Tab)"));
  connect(edit_, &QAction::toggled, this, [this](bool on) {
    document_.setEditingRig(on);
    if (!on) tool_.setMode(RigTool::Mode::Edit);
  });

  const auto mode = [this](const QString& text, const QString& shortcut, const char* name, RigTool::Mode m) {
    auto* action = new QAction(text, this);
    action->setObjectName(name);
    action->setCheckable(true);
    action->setShortcut(QKeySequence(shortcut));
    connect(action, &QAction::triggered, this, [this, m](bool on) {
      document_.setEditingRig(true);
      tool_.setMode(on ? m : RigTool::Mode::Edit);
      updateActions();
    });
    return action;
  };
  addBone_ = mode(tr("Add &Bone"), tr("Shift+B"), "addBoneAction", RigTool::Mode::AddBone);
  addBone_->setStatusTip(
      tr("Click along a limb: each click puts a joint in the middle of the limb; Esc ends the chain and the tool"));
  tool_.setModeListener([self = QPointer<RigActions>(this)] {
    if (self) self->updateActions();  // the tool may outlive these actions
  });
  addPoint_ = mode(tr("Add &Point Handle"), tr("Shift+P"), "addPointAction", RigTool::Mode::AddPoint);
  addPoint_->setStatusTip(tr("Click on the surface to add a point handle there"));

  delete_ = new QAction(tr("&Delete Handles"), this);
  delete_->setObjectName("deleteHandlesAction");
  delete_->setShortcut(QKeySequence::Delete);
  connect(delete_, &QAction::triggered, this, &RigActions::deleteSelected);
  mirror_ = new QAction(tr("&Mirror Chain"), this);
  mirror_->setObjectName("mirrorChainAction");
  mirror_->setStatusTip(tr("Copy the selected handle and its children to the other side (hand.L -> hand.R)"));
  connect(mirror_, &QAction::triggered, this, &RigActions::mirrorChain);
  template_ = new QAction(tr("Load &Template..."), this);
  template_->setObjectName("loadTemplateAction");
  template_->setStatusTip(tr("Load a rig template from rigs/ and fit it into the mesh"));
  connect(template_, &QAction::triggered, this, &RigActions::chooseTemplate);
  placeMarkers_ = new QAction(tr("Place &Markers..."), this);
  placeMarkers_->setObjectName("placeMarkersAction");
  placeMarkers_->setStatusTip(
      tr("Click chin, wrists, elbows, knees and groin (a quadruped: nose, paws, tail) on the mesh, then fit the template again"));
  connect(placeMarkers_, &QAction::triggered, this, &RigActions::placeMarkers);
  connect(&markerTool_, &MarkerTool::finished, this, [this](const FitMarkers& markers) {
    if (!templatePath_.isEmpty()) fitTemplate(templatePath_, markers);
  });

  connect(&document_, &Document::editingRigChanged, this, &RigActions::updateActions);
  connect(&document_, &Document::selectionChanged, this, &RigActions::updateActions);
  connect(&document_, &Document::rigChanged, this, &RigActions::updateActions);
  updateActions();
}

void RigActions::populate(QMenu* menu, QToolBar* toolBar) {
  menu->addAction(edit_);
  menu->addAction(addBone_);
  menu->addAction(addPoint_);
  menu->addSeparator();
  menu->addAction(delete_);
  menu->addAction(mirror_);
  menu->addSeparator();
  menu->addAction(template_);
  menu->addAction(placeMarkers_);
  toolBar->addSeparator();
  toolBar->addAction(edit_);
  toolBar->addAction(addBone_);
  toolBar->addAction(addPoint_);
}

void RigActions::updateActions() {
  const QSignalBlocker block(edit_);
  edit_->setChecked(document_.editingRig());
  addBone_->setChecked(document_.editingRig() && tool_.mode() == RigTool::Mode::AddBone);
  addPoint_->setChecked(document_.editingRig() && tool_.mode() == RigTool::Mode::AddPoint);
  delete_->setEnabled(!document_.selection().empty());
  mirror_->setEnabled(document_.activeHandle() >= 0);
}

void RigActions::chooseTemplate() {
  const QString folder = QFileInfo::exists(POSEMLS_RIGS_DIR) ? QStringLiteral(POSEMLS_RIGS_DIR) : QString();
  const QString path =
      QFileDialog::getOpenFileName(dialogParent_, tr("Load Rig Template"), folder, tr("Rigs (*.json);;All files (*)"));
  if (!path.isEmpty()) loadTemplate(path);
}

bool RigActions::loadTemplate(const QString& path) { return fitTemplate(path, {}); }

void RigActions::placeMarkers() {
  if (templatePath_.isEmpty()) chooseTemplate();  // fits it once, and remembers it
  if (templatePath_.isEmpty()) return;
  runGuarded(report_, tr("Cannot place markers"), [&] {
    const std::vector<MarkerMeaning> wanted = markersFor(loadRig(toPath(templatePath_)));
    if (wanted.empty()) throw RigError("template '" + templatePath_.toStdString() + "' has no handle any marker names");
    markerTool_.start(wanted);
  });
}

bool RigActions::fitTemplate(const QString& path, const FitMarkers& markers) {
  return runGuarded(report_, tr("Cannot load the rig template"), [&] {
    const Rig templateRig = loadRig(toPath(path));
    templatePath_ = path;
    // On a worker (the window stays responsive); the rest mesh cannot change meanwhile,
    // as the progress dialog is window-modal.
    FitResult fit;
    FitOptions options;
    options.markers = markers;
    options.up = UpAxis::PosY;  // the document's working frame is +Y up (View > Up Axis turns the file)
    const Mesh& rest = document_.restMesh();
    runWithProgress(dialogParent_, tr("Fitting %1...").arg(QFileInfo(path).completeBaseName()),
                    [&](const ProgressCallback&) { fit = fitRig(templateRig, rest, options); });
    document_.setSelection({});
    document_.setRig(fit.rig, tr("Fit Template '%1'").arg(QFileInfo(path).completeBaseName()));
    // The per-chain report: a line in the status bar; failed chains open the report panel
    // (without taking the focus) with their handles selected, so they show highlighted.
    QString line = tr("Fitted '%1': %2 chains, %3 with warnings, %4 failed")
                       .arg(QFileInfo(path).completeBaseName())
                       .arg(fit.chains.size())
                       .arg(fit.warningChains())
                       .arg(fit.failedChains());
    if (!markers.empty()) line += tr(", with %1 markers").arg(markers.points.size());
    if (fit.wantsMarkers()) line += tr(" (Rig > Place Markers guides the fit)");
    if (auto* window = qobject_cast<QMainWindow*>(dialogParent_)) window->statusBar()->showMessage(line, 15000);
    auto* panel = dialogParent_ ? dialogParent_->findChild<FitReportDock*>(QStringLiteral("fitReportDock")) : nullptr;
    if (!panel) {
      panel = new FitReportDock(document_, dialogParent_);
      connect(panel, &FitReportDock::markersRequested, this, &RigActions::placeMarkers);
      if (auto* window = qobject_cast<QMainWindow*>(dialogParent_)) {
        window->addDockWidget(Qt::RightDockWidgetArea, panel);
        panel->hide();
      }
    }
    panel->setReport(fit);
    if (fit.failedChains() > 0 || !fit.unmatched.empty() || fit.wantsMarkers()) {
      panel->selectFailed();
      panel->show();
    }
  });
}

void RigActions::deleteSelected() {
  runGuarded(report_, tr("Cannot delete the handles"), [&] {
    std::vector<int> selected = document_.selection();
    if (selected.empty()) return;
    std::sort(selected.rbegin(), selected.rend());
    Rig rig = document_.rig();
    for (int h : selected) removeHandle(rig, h);
    document_.setSelection({});
    document_.setRig(rig, selected.size() == 1 ? tr("Delete Handle") : tr("Delete Handles"));
  });
}

void RigActions::mirrorChain() {
  runGuarded(report_, tr("Cannot mirror the chain"), [&] {
    const int active = document_.activeHandle();
    if (active < 0) return;
    Rig rig = document_.rig();
    // A rig that never set its plane mirrors across the character's own (not the file's
    // x = 0, which a scan may be off by centimetres), and a chain drawn without sides in
    // its names is named by the side it lies on.
    if (rig.symmetry == SymmetryPlane{})
      if (const auto plane = characterSymmetry(document_.restMesh())) rig.symmetry = *plane;
    const float diagonal = boundingBox(document_.restMesh().positions).diagonal();
    nameSidesByPosition(rig, active, 0.01f * diagonal);
    const std::vector<int> created = mirrorHandles(rig, active, true);
    if (created.empty())
      throw RigError("'" + rig.handles[std::size_t(active)].name +
                     "' and the handles under it lie on the symmetry plane: there is no other side to copy them to");
    document_.setRig(rig, tr("Mirror Chain"));
    document_.setSelection(created);
  });
}

void RigActions::reparent(int index, int parent) {
  runGuarded(report_, tr("Cannot reparent the handle"), [&] {
    Rig rig = document_.rig();
    reparentHandle(rig, index, parent);
    document_.setRig(rig, tr("Reparent '%1'").arg(QString::fromStdString(rig.handles[std::size_t(index)].name)));
  });
}

}  // namespace posemls::ui
