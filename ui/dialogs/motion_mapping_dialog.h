#pragma once
// File > Import Motion's mapping: which BVH joint drives each bone of the rig, as
// core's mapMotion proposed it, for the user to change (a combo box per bone; "(none)":
// the bone follows its parent), and the new clip's name.

#include <QDialog>
#include <vector>

#include "posemls/import/motion_retarget.h"

class QComboBox;
class QLineEdit;

namespace posemls::ui {

class MotionMappingDialog : public QDialog {
  Q_OBJECT

 public:
  MotionMappingDialog(const Rig& rig, const BvhMotion& motion, const MotionMapping& proposed, const QString& clipName,
                      QWidget* parent = nullptr);

  /// The mapping as the boxes show it now (the joints no bone takes listed as dropped).
  MotionMapping mapping() const;
  QString clipName() const;
  /// The box of bone `name` (for tests); nullptr for a bone the rig does not have.
  QComboBox* jointBox(const QString& bone) const;

 private:
  const Rig& rig_;
  const BvhMotion& motion_;
  std::vector<QComboBox*> boxes_;  ///< per rig handle
  QLineEdit* name_ = nullptr;
};

}  // namespace posemls::ui
