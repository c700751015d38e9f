#pragma once
// The Properties dock: the active handle's name, parent, radius and its local transform
// in the pose (translation; rotation as Euler angles in degrees, in an order the user
// picks, relative to the rest pose and in the bone's frame, Y along the bone, so a
// twist reads as a turn about Y, continuous while it changes; scale along and across), and the deformation options (global mode,
// distance, alpha, falloff, band, frame weight). Edits apply live; a run of edits of one field is one undo step.

#include <Eigen/Core>
#include <QDockWidget>

#include "common/error_reporter.h"
#include "posemls/rig/rotation_angles.h"

class QComboBox;
class QDoubleSpinBox;
class QGroupBox;
class QLabel;
class QLineEdit;

namespace posemls::ui {

class Document;

class PropertiesDock : public QDockWidget {
  Q_OBJECT

 public:
  PropertiesDock(Document& document, ErrorReporter report, QWidget* parent = nullptr);

  // The editors, for tests and keyboard users.
  QLineEdit* nameEdit() const { return name_; }
  QComboBox* parentCombo() const { return parent_; }
  QDoubleSpinBox* radiusSpin() const { return radius_; }
  QDoubleSpinBox* translationSpin(int axis) const { return translation_[axis]; }
  QDoubleSpinBox* rotationSpin(int axis) const { return rotation_[axis]; }
  QComboBox* rotationOrderCombo() const { return order_; }
  QDoubleSpinBox* scaleSpin(int i) const { return scale_[i]; }
  QComboBox* modeCombo() const { return mode_; }
  QComboBox* distanceCombo() const { return distance_; }
  QDoubleSpinBox* alphaSpin() const { return alpha_; }
  QComboBox* falloffCombo() const { return falloff_; }
  QDoubleSpinBox* bandSpin() const { return band_; }
  QDoubleSpinBox* frameWeightSpin() const { return frameWeight_; }
  QDoubleSpinBox* reachSpin() const { return reach_; }
  QDoubleSpinBox* cutoffSpin() const { return cutoff_; }

 private slots:
  void showHandle();
  void showOptions();
  void applyTransform(int field);
  void applyName();
  void applyParent(int comboIndex);
  void applyRadius(double radius);
  void applyOptions(int field);

 private:
  QWidget* buildHandleGroup();
  QWidget* buildOptionsGroup();
  RotationOrder currentOrder() const;
  QDoubleSpinBox* spin(double min, double max, double step, int decimals, const QString& name);

  Document& document_;
  ErrorReporter report_;
  bool updating_ = false;
  QGroupBox* handleGroup_ = nullptr;
  QLabel* type_ = nullptr;
  QLineEdit* name_ = nullptr;
  QComboBox* parent_ = nullptr;
  QDoubleSpinBox* radius_ = nullptr;
  QDoubleSpinBox* translation_[3] = {};
  QDoubleSpinBox* rotation_[3] = {};
  QComboBox* order_ = nullptr;
  int shownHandle_ = -1;                                   // whose angles the fields show
  Eigen::Vector3d shownAngles_ = Eigen::Vector3d::Zero();  // the next reading stays near these
  QDoubleSpinBox* scale_[2] = {};
  QComboBox* mode_ = nullptr;
  QComboBox* distance_ = nullptr;
  QDoubleSpinBox* alpha_ = nullptr;
  QComboBox* falloff_ = nullptr;
  QDoubleSpinBox* band_ = nullptr;
  QDoubleSpinBox* frameWeight_ = nullptr;
  QDoubleSpinBox* reach_ = nullptr;
  QDoubleSpinBox* cutoff_ = nullptr;
};

}  // namespace posemls::ui
