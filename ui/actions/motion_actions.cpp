#include "actions/motion_actions.h"

#include <QAction>
#include <QFileDialog>
#include <QFileInfo>

#include "common/eigen_qt.h"
#include "posemls/base/errors.h"
#include "dialogs/motion_mapping_dialog.h"
#include "document/document.h"
#include "posemls/import/bvh.h"
#include "posemls/import/motion_retarget.h"

namespace posemls::ui {

MotionActions::MotionActions(Document& document, QWidget* window, ErrorReporter report, QObject* parent)
    : QObject(parent), document_(document), window_(window), report_(std::move(report)) {
  import_ = new QAction(tr("Import &Motion..."), this);
  import_->setObjectName("importMotionAction");
  import_->setStatusTip(tr("Put a motion capture (BVH) on the rig as a new clip"));
  connect(import_, &QAction::triggered, this, [this] {
    const QString path = chooser_ ? chooser_()
                                  : QFileDialog::getOpenFileName(window_, tr("Import Motion"), QFileInfo(document_.sourcePath()).absolutePath(),
                                                                 tr("Motion capture (*.bvh)"));
    if (!path.isEmpty()) importMotion(path);
  });
}

bool MotionActions::importMotion(const QString& path) {
  bool added = false;
  runGuarded(report_, tr("Cannot import the motion"), [&] {
    if (document_.rig().handles.empty()) throw ProjectError("the project has no rig to put the motion on: load a template or add bones first");
    const BvhMotion motion = loadBvh(toPath(path));
    const Rig rig = document_.rig();
    MotionMappingDialog dialog(rig, motion, mapMotion(rig, motion), QFileInfo(path).completeBaseName(), window_);
    if ((runner_ ? runner_(dialog) : dialog.exec()) != QDialog::Accepted) return;
    const QString name = dialog.clipName().isEmpty() ? QFileInfo(path).completeBaseName() : dialog.clipName();
    document_.addClip(retargetMotion(rig, motion, dialog.mapping(), name.toStdString()), tr("Import Motion '%1'").arg(name));
    added = true;
  });
  return added;
}

}  // namespace posemls::ui
