#include "actions/mesh_frame_actions.h"

#include <QAction>
#include <QActionGroup>
#include <QMenu>
#include <QMessageBox>

#include "document/document.h"
#include "posemls/mesh/mesh_orientation.h"

namespace posemls::ui {

MeshFrameActions::MeshFrameActions(Document& document, QWidget* dialogParent, ErrorReporter report, QObject* parent)
    : QObject(parent), document_(document), dialogParent_(dialogParent), report_(std::move(report)) {
  group_ = new QActionGroup(this);
  group_->setExclusive(true);
  for (int i = 0; i < 6; ++i) {
    const auto axis = UpAxis(i);
    const QString name = QString::fromLatin1(upAxisName(axis)).toUpper();
    QAction* action = group_->addAction(tr("%1 Up").arg(name));
    action->setCheckable(true);
    action->setObjectName(QStringLiteral("upAxis") + QString::fromLatin1(upAxisName(axis)));
    action->setStatusTip(
        tr("The mesh file's %1 axis points up: the view, the grid, fitting and the export turn it to +Y").arg(name));
    connect(action, &QAction::triggered, this, [this, axis] {
      runGuarded(report_, tr("Cannot change the up axis"), [&] {
        document_.setMeshFrame({axis, document_.meshFrame().flipWinding});
      });
      syncChecks();
    });
    upAxis_[std::size_t(i)] = action;
  }
  auto_ = new QAction(tr("&Auto"), this);
  auto_->setObjectName(QStringLiteral("upAxisAuto"));
  auto_->setStatusTip(tr("Read the up axis from the character: the ground its feet stand on, its head, its symmetry"));
  connect(auto_, &QAction::triggered, this, [this] {
    runGuarded(report_, tr("Cannot change the up axis"), [&] {
      document_.setMeshFrame({document_.detectedUpAxis(), document_.meshFrame().flipWinding});
    });
    syncChecks();
  });
  flip_ = new QAction(tr("&Flip Faces"), this);
  flip_->setObjectName(QStringLiteral("flipWindingAction"));
  flip_->setCheckable(true);
  flip_->setStatusTip(tr("Reverse the winding of every face (for a mesh whose surface is inside-out)"));
  connect(flip_, &QAction::triggered, this, [this](bool on) {
    runGuarded(report_, tr("Cannot flip the faces"), [&] { document_.setMeshFrame({document_.meshFrame().upAxis, on}); });
    syncChecks();
  });
  connect(&document_, &Document::meshChanged, this, &MeshFrameActions::syncChecks);
  connect(&document_, &Document::meshFileOpened, this, &MeshFrameActions::offerFlip);
  syncChecks();
}

void MeshFrameActions::addTo(QMenu* menu) {
  QMenu* up = menu->addMenu(tr("&Up Axis"));
  up->menuAction()->setObjectName(QStringLiteral("upAxisMenu"));
  up->addAction(auto_);
  up->addSeparator();
  for (QAction* action : upAxis_) up->addAction(action);
  menu->addAction(flip_);
}

void MeshFrameActions::syncChecks() {
  const MeshFrame frame = document_.meshFrame();
  upAxis_[std::size_t(frame.upAxis)]->setChecked(true);
  flip_->setChecked(frame.flipWinding);
}

void MeshFrameActions::offerFlip() {
  if (document_.meshFrame().flipWinding) return;
  if (document_.restMeshReport().orientation.orientation != SurfaceOrientation::InsideOut) return;
  const QString text = tr("The surface of %1 is inside-out: every face is wound the wrong way, so its inside "
                          "reads as outside. Flip the faces? (The project remembers the choice; View > Flip Faces "
                          "changes it.)")
                           .arg(document_.displayName());
  const bool flip = question_ ? question_(text)
                              : QMessageBox::question(dialogParent_, tr("Inside-out mesh"), text,
                                                      QMessageBox::Yes | QMessageBox::No, QMessageBox::Yes) == QMessageBox::Yes;
  if (!flip) return;
  runGuarded(report_, tr("Cannot flip the faces"), [&] { document_.setMeshFrame({document_.meshFrame().upAxis, true}); });
  syncChecks();
}

}  // namespace posemls::ui
