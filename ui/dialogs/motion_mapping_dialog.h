#pragma once
// File > Import Motion's mapping: which capture joint drives each bone of the rig, as
// core's mapMotion proposed it, for the user to change (a combo box per bone; "(none)":
// the bone follows its parent), the new clip's name and whether to plant the feet.

#include <QDialog>
#include <vector>

#include "posemls/import/motion_retarget.h"

class QCheckBox;
class QComboBox;
class QLineEdit;

namespace posemls::ui {

class MotionMappingDialog : public QDialog {
  Q_OBJECT

 public:
  MotionMappingDialog(const Rig& rig, const MotionCapture& motion, const MotionMapping& proposed, const QString& clipName,
                      QWidget* parent = nullptr);

  /// The mapping as the boxes show it now (the joints no bone takes listed as dropped).
  MotionMapping mapping() const;
  QString clipName() const;
  /// Whether the feet are to be held still with IK while planted (plantFeet).
  bool plantFeet() const;
  /// The box of bone `name` (for tests); nullptr for a bone the rig does not have.
  QComboBox* jointBox(const QString& bone) const;

 private:
  const Rig& rig_;
  const MotionCapture& motion_;
  std::vector<QComboBox*> boxes_;  ///< per rig handle
  QLineEdit* name_ = nullptr;
  QCheckBox* plantFeet_ = nullptr;
};

}  // namespace posemls::ui
