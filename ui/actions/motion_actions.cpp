#include "actions/motion_actions.h"

#include <QAction>
#include <QFileDialog>
#include <QFileInfo>
#include <QInputDialog>

#include "common/eigen_qt.h"
#include "posemls/base/errors.h"
#include "dialogs/motion_mapping_dialog.h"
#include "document/document.h"
#include "posemls/animation/foot_plant.h"
#include "posemls/import/motion_capture.h"
#include "posemls/import/motion_retarget.h"

namespace posemls::ui {

MotionActions::MotionActions(Document& document, QWidget* window, ErrorReporter report, QObject* parent)
    : QObject(parent), document_(document), window_(window), report_(std::move(report)) {
  import_ = new QAction(tr("Import &Motion..."), this);
  import_->setObjectName("importMotionAction");
  import_->setStatusTip(tr("Put a motion capture (BVH) or a glTF animation on the rig as a new clip"));
  connect(import_, &QAction::triggered, this, [this] {
    const QString path = chooser_ ? chooser_()
                                  : QFileDialog::getOpenFileName(window_, tr("Import Motion"), QFileInfo(document_.sourcePath()).absolutePath(),
                                                                 tr("Motion (*.bvh *.glb *.gltf);;Motion capture (*.bvh);;glTF (*.glb *.gltf)"));
    if (!path.isEmpty()) importMotion(path);
  });
}

bool MotionActions::importMotion(const QString& path) {
  bool added = false;
  runGuarded(report_, tr("Cannot import the motion"), [&] {
    if (document_.rig().handles.empty()) throw ProjectError("the project has no rig to put the motion on: load a template or add bones first");
    QString animation;
    const QString suffix = QFileInfo(path).suffix().toLower();
    if (suffix == "glb" || suffix == "gltf") {
      QStringList names;
      for (const std::string& n : gltfAnimationNames(toPath(path))) names << QString::fromStdString(n);
      if (names.size() > 1) {
        QInputDialog choice(window_);
        choice.setObjectName("motionAnimationChoice");
        choice.setWindowTitle(tr("Import Motion"));
        choice.setLabelText(tr("Animation of %1:").arg(QFileInfo(path).fileName()));
        choice.setComboBoxItems(names);
        if ((runner_ ? runner_(choice) : choice.exec()) != QDialog::Accepted) return;
        animation = choice.textValue();
      }
    }
    const MotionCapture motion = loadMotion(toPath(path), animation.toStdString());
    Rig rig = document_.rig();
    const QString proposed = animation.isEmpty() ? QFileInfo(path).completeBaseName() : animation;
    MotionMappingDialog dialog(rig, motion, mapMotion(rig, motion), proposed, window_);
    if ((runner_ ? runner_(dialog) : dialog.exec()) != QDialog::Accepted) return;
    const QString name = dialog.clipName().isEmpty() ? proposed : dialog.clipName();
    Clip clip = retargetMotion(rig, motion, dialog.mapping(), name.toStdString());
    if (dialog.plantFeet()) plantFeet(clip, rig);
    document_.addClip(std::move(clip), tr("Import Motion '%1'").arg(name), dialog.plantFeet() ? &rig : nullptr);
    added = true;
  });
  return added;
}

}  // namespace posemls::ui
