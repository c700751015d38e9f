#include "dialogs/motion_mapping_dialog.h"

#include <QCheckBox>
#include <QComboBox>
#include <QDialogButtonBox>
#include <QFormLayout>
#include <QLabel>
#include <QLineEdit>
#include <QScrollArea>
#include <QVBoxLayout>
#include <set>

#include "common/arrow_keys.h"

namespace posemls::ui {

MotionMappingDialog::MotionMappingDialog(const Rig& rig, const MotionCapture& motion, const MotionMapping& proposed,
                                         const QString& clipName, QWidget* parent)
    : QDialog(parent), rig_(rig), motion_(motion) {
  setObjectName("motionMappingDialog");
  setWindowTitle(tr("Import Motion"));
  auto* layout = new QVBoxLayout(this);
  layout->addWidget(new QLabel(tr("%1 frames at %2 fps. Each bone takes the motion of the joint chosen; a bone without one "
                                  "follows its parent.")
                                   .arg(motion.frames)
                                   .arg(motion.fps, 0, 'f', 1),
                               this));
  name_ = new QLineEdit(clipName, this);
  name_->setObjectName("clipName");
  auto* nameRow = new QFormLayout;
  nameRow->addRow(tr("Clip"), name_);
  layout->addLayout(nameRow);
  auto* area = new QScrollArea(this);
  auto* table = new QWidget(area);
  auto* form = new QFormLayout(table);
  QStringList joints{tr("(none)")};
  for (const CaptureJoint& j : motion.joints)
    if (!j.endSite) joints << QString::fromStdString(j.name);
  for (const RigHandle& h : rig.handles) {
    auto* box = new QComboBox(table);
    box->setObjectName(QString::fromStdString("joint:" + h.name));
    box->addItems(joints);
    keepArrowKeys(box);
    for (const auto& [bone, joint] : proposed.pairs)
      if (bone == h.name) box->setCurrentIndex(std::max(0, box->findText(QString::fromStdString(joint))));
    form->addRow(QString::fromStdString(h.name), box);
    boxes_.push_back(box);
  }
  area->setWidget(table);
  area->setWidgetResizable(true);
  layout->addWidget(area, 1);
  plantFeet_ = new QCheckBox(tr("&Keep planted feet still (IK chains on the feet, made where there are none)"), this);
  plantFeet_->setObjectName("plantFeet");
  layout->addWidget(plantFeet_);
  auto* buttons = new QDialogButtonBox(QDialogButtonBox::Ok | QDialogButtonBox::Cancel, this);
  connect(buttons, &QDialogButtonBox::accepted, this, &QDialog::accept);
  connect(buttons, &QDialogButtonBox::rejected, this, &QDialog::reject);
  layout->addWidget(buttons);
  resize(420, 560);
}

MotionMapping MotionMappingDialog::mapping() const {
  MotionMapping m;
  std::set<std::string> taken;
  for (std::size_t i = 0; i < boxes_.size(); ++i) {
    if (boxes_[i]->currentIndex() <= 0) {
      m.unmappedBones.push_back(rig_.handles[i].name);
      continue;
    }
    const std::string joint = boxes_[i]->currentText().toStdString();
    m.pairs.emplace_back(rig_.handles[i].name, joint);
    taken.insert(joint);
  }
  for (const CaptureJoint& j : motion_.joints)
    if (!j.endSite && !taken.count(j.name)) m.droppedJoints.push_back(j.name);
  return m;
}

QString MotionMappingDialog::clipName() const { return name_->text().trimmed(); }

bool MotionMappingDialog::plantFeet() const { return plantFeet_->isChecked(); }

QComboBox* MotionMappingDialog::jointBox(const QString& bone) const {
  const int index = rig_.find(bone.toStdString());
  return index >= 0 ? boxes_[std::size_t(index)] : nullptr;
}

}  // namespace posemls::ui
