#include "docks/properties_dock.h"

#include <QComboBox>
#include <QDoubleSpinBox>
#include <QFormLayout>
#include <QGroupBox>
#include <QHBoxLayout>
#include <QLabel>
#include <QLineEdit>
#include <QScrollArea>
#include <QVBoxLayout>
#include <cmath>

#include "document/document.h"
#include "posemls/rig/rig_ops.h"
#include "posemls/rig/rotation_angles.h"
#include "viewport/handle_geometry.h"

namespace posemls::ui {

namespace {

// Merge keys: a run of edits of one field of one handle is one undo step.
constexpr int kTransformMergeBase = 1 << 24;
constexpr int kRadiusMergeBase = 2 << 24;
constexpr int kOptionsMergeBase = 3 << 24;

const RotationOrder kOrders[] = {RotationOrder::XYZ, RotationOrder::XZY, RotationOrder::YXZ,
                                 RotationOrder::YZX, RotationOrder::ZXY, RotationOrder::ZYX};
const TransformMode kModes[] = {TransformMode::Rigid, TransformMode::RigidFast, TransformMode::Similarity, TransformMode::Affine};

QHBoxLayout* row(std::initializer_list<QWidget*> widgets) {
  auto* layout = new QHBoxLayout;
  layout->setContentsMargins(0, 0, 0, 0);
  for (QWidget* w : widgets) layout->addWidget(w);
  return layout;
}

}  // namespace

PropertiesDock::PropertiesDock(Document& document, ErrorReporter report, QWidget* parent)
    : QDockWidget(tr("Properties"), parent), document_(document), report_(std::move(report)) {
  setObjectName("propertiesDock");
  auto* content = new QWidget;
  auto* layout = new QVBoxLayout(content);
  layout->addWidget(buildHandleGroup());
  layout->addWidget(buildOptionsGroup());
  layout->addStretch(1);
  auto* scroll = new QScrollArea;
  scroll->setWidget(content);
  scroll->setWidgetResizable(true);
  setWidget(scroll);

  for (const auto signal : {&Document::selectionChanged, &Document::poseChanged, &Document::rigChanged}) {
    connect(&document_, signal, this, &PropertiesDock::showHandle);
  }
  connect(&document_, &Document::optionsChanged, this, &PropertiesDock::showOptions);
  showHandle();
  showOptions();
}

QDoubleSpinBox* PropertiesDock::spin(double min, double max, double step, int decimals, const QString& name) {
  auto* box = new QDoubleSpinBox;
  box->setObjectName(name);
  box->setRange(min, max);
  box->setSingleStep(step);
  box->setDecimals(decimals);
  box->setKeyboardTracking(false);  // typed values apply on Enter or focus out; arrows and the wheel live
  box->setMinimumWidth(60);
  return box;
}

QWidget* PropertiesDock::buildHandleGroup() {
  handleGroup_ = new QGroupBox(tr("Handle"));
  auto* form = new QFormLayout(handleGroup_);
  type_ = new QLabel;
  name_ = new QLineEdit;
  name_->setObjectName("handleNameEdit");
  parent_ = new QComboBox;
  parent_->setObjectName("handleParentCombo");
  radius_ = spin(1e-5, 1e4, 0.005, 4, "handleRadiusSpin");
  for (int i = 0; i < 3; ++i) {
    translation_[i] = spin(-1e4, 1e4, 0.01, 4, QString("translation%1Spin").arg("XYZ"[i]));
    // Continuous readings may pass +-360 (a bone twisted round twice).
    rotation_[i] = spin(-3600.0, 3600.0, 5.0, 2, QString("rotation%1Spin").arg("XYZ"[i]));
    rotation_[i]->setSuffix(QStringLiteral("°"));
  }
  for (int i = 0; i < 2; ++i) scale_[i] = spin(0.01, 100.0, 0.05, 3, i == 0 ? "scaleAlongSpin" : "scaleAcrossSpin");
  form->addRow(tr("Type"), type_);
  form->addRow(tr("Name"), name_);
  form->addRow(tr("Parent"), parent_);
  form->addRow(tr("Radius"), radius_);
  form->addRow(tr("Location"), row({translation_[0], translation_[1], translation_[2]}));
  order_ = new QComboBox;
  order_->setObjectName("rotationOrderCombo");
  order_->setToolTip(tr("The order the rotations apply in (XYZ: about X first), in the bone's frame, Y along the bone"));
  for (RotationOrder order : kOrders) order_->addItem(rotationOrderName(order));
  form->addRow(tr("Rotation"), row({rotation_[0], rotation_[1], rotation_[2], order_}));
  form->addRow(tr("Scale"), row({scale_[0], scale_[1]}));
  scale_[0]->setToolTip(tr("Along the bone (a point handle's uniform scale)"));
  scale_[1]->setToolTip(tr("Across the bone"));

  connect(name_, &QLineEdit::editingFinished, this, &PropertiesDock::applyName);
  connect(parent_, &QComboBox::activated, this, &PropertiesDock::applyParent);
  connect(radius_, &QDoubleSpinBox::valueChanged, this, &PropertiesDock::applyRadius);
  for (int i = 0; i < 3; ++i) {
    connect(translation_[i], &QDoubleSpinBox::valueChanged, this, [this, i] { applyTransform(i); });
    connect(rotation_[i], &QDoubleSpinBox::valueChanged, this, [this, i] { applyTransform(3 + i); });
  }
  connect(order_, &QComboBox::activated, this, [this] {
    shownHandle_ = -1;  // read afresh: small numbers in the new order
    showHandle();
  });
  for (int i = 0; i < 2; ++i) connect(scale_[i], &QDoubleSpinBox::valueChanged, this, [this, i] { applyTransform(6 + i); });
  return handleGroup_;
}

QWidget* PropertiesDock::buildOptionsGroup() {
  auto* group = new QGroupBox(tr("Deformation"));
  auto* form = new QFormLayout(group);
  mode_ = new QComboBox;
  mode_->setObjectName("modeCombo");
  mode_->addItems({tr("Rigid"), tr("Rigid (fast)"), tr("Similarity"), tr("Affine")});
  distance_ = new QComboBox;
  distance_->setObjectName("distanceCombo");
  distance_->addItems({tr("Euclidean"), tr("Topological")});
  alpha_ = spin(0.0, 8.0, 0.25, 2, "alphaSpin");
  alpha_->setToolTip(tr("How fast a handle's influence falls off with distance (weights recompute in the background)"));
  form->addRow(tr("Mode"), mode_);
  form->addRow(tr("Distance"), distance_);
  form->addRow(tr("Alpha"), alpha_);
  // The weighting of docs/DEFORMATION.md: distances from the drawn ellipsoid's surface
  // (band: the blend's width at joints) and the weight of a bone's own rotation.
  falloff_ = new QComboBox;
  falloff_->setObjectName("falloffCombo");
  falloff_->addItems({tr("From the surface"), tr("Focal (paper)"), tr("Bone heat")});
  falloff_->setToolTip(
      tr("Where a bone's influence falls off from: its drawn capsule's surface, its focal segment (the paper's), or "
         "heat diffused over the surface from the nearest visible bone (Blender's automatic weights; alpha sharpens it)"));
  band_ = spin(0.01, 4.0, 0.05, 2, "bandSpin");
  band_->setToolTip(tr("Width of the blend between bones at a joint, in the rig's median bone size (surface falloff)"));
  frameWeight_ = spin(0.0, 64.0, 1.0, 1, "frameWeightSpin");
  frameWeight_->setToolTip(tr("How strongly a bone's own rotation (its twist too) turns the mesh around it"));
  form->addRow(tr("Falloff"), falloff_);
  form->addRow(tr("Band"), band_);
  reach_ = spin(0.0, 16.0, 0.5, 2, "reachSpin");
  reach_->setToolTip(
      tr("How far out from a bone's axis, in its radius, the point that carries the mesh sits: "
         "0 on the axis (the paper's), larger toward the skin, so the skin turns with its bone"));
  cutoff_ = spin(0.0, 0.45, 0.005, 3, "cutoffSpin");
  cutoff_->setToolTip(
      tr("Weights under this are dropped (under twice it faded), as Blender's bone heat does: a vertex one bone holds alone "
         "moves exactly with it"));
  form->addRow(tr("Frame weight"), frameWeight_);
  form->addRow(tr("Reach"), reach_);
  form->addRow(tr("Cutoff"), cutoff_);
  connect(mode_, &QComboBox::currentIndexChanged, this, [this] { applyOptions(0); });
  connect(distance_, &QComboBox::currentIndexChanged, this, [this] { applyOptions(1); });
  connect(alpha_, &QDoubleSpinBox::valueChanged, this, [this] { applyOptions(2); });
  connect(falloff_, &QComboBox::currentIndexChanged, this, [this] { applyOptions(3); });
  connect(band_, &QDoubleSpinBox::valueChanged, this, [this] { applyOptions(4); });
  connect(frameWeight_, &QDoubleSpinBox::valueChanged, this, [this] { applyOptions(5); });
  connect(reach_, &QDoubleSpinBox::valueChanged, this, [this] { applyOptions(6); });
  connect(cutoff_, &QDoubleSpinBox::valueChanged, this, [this] { applyOptions(7); });
  return group;
}

void PropertiesDock::showHandle() {
  if (updating_) return;
  updating_ = true;
  const int active = document_.activeHandle();
  const Rig& rig = document_.rig();
  handleGroup_->setEnabled(active >= 0);
  const QSignalBlocker blockParent(parent_);
  parent_->clear();
  if (active < 0) {
    type_->setText(tr("(nothing selected)"));
    name_->clear();
    updating_ = false;
    return;
  }
  const RigHandle& h = rig.handles[std::size_t(active)];
  type_->setText(h.type == HandleType::Point ? tr("point") : tr("bone"));
  name_->setText(QString::fromStdString(h.name));
  parent_->addItem(tr("(none)"), -1);
  const std::vector<int> subtree = handleSubtree(rig, active);
  for (std::size_t i = 0; i < rig.handles.size(); ++i) {
    if (std::find(subtree.begin(), subtree.end(), int(i)) != subtree.end()) continue;  // no cycles offered
    parent_->addItem(QString::fromStdString(rig.handles[i].name), int(i));
  }
  parent_->setCurrentIndex(std::max(parent_->findData(h.parent), 0));
  const LocalTransform& local = document_.pose().locals[std::size_t(active)];
  // The rotation is relative to the rest pose already; read it in the bone's frame, near
  // the last reading of the same handle so a drag reads continuously.
  const Eigen::Matrix3d bone = handleBoneAxes(h).cast<double>();
  const Eigen::Quaterniond inBone(bone.transpose() * local.rotation.cast<double>().toRotationMatrix() * bone);
  const Eigen::Vector3d near = shownHandle_ == active ? shownAngles_ : Eigen::Vector3d::Zero();
  shownAngles_ = anglesFromRotation(inBone, currentOrder(), near);
  shownHandle_ = active;
  const double values[] = {local.translation.x(), local.translation.y(), local.translation.z(), shownAngles_.x(),
                           shownAngles_.y(),      shownAngles_.z(),      local.scale.x(),       local.scale.y()};
  QDoubleSpinBox* boxes[] = {translation_[0], translation_[1], translation_[2], rotation_[0],
                             rotation_[1],    rotation_[2],    scale_[0],       scale_[1]};
  for (int i = 0; i < 8; ++i) {
    const QSignalBlocker block(boxes[i]);
    boxes[i]->setValue(values[i]);
  }
  scale_[1]->setEnabled(h.type == HandleType::Ellipsoid);
  const QSignalBlocker blockRadius(radius_);
  radius_->setValue(h.radius);
  updating_ = false;
}

RotationOrder PropertiesDock::currentOrder() const { return kOrders[std::clamp(order_->currentIndex(), 0, 5)]; }

void PropertiesDock::showOptions() {
  const DeformOptions& o = document_.options();
  const QSignalBlocker a(mode_), b(distance_), c(alpha_), d(falloff_), e(band_), f(frameWeight_), g(reach_), h(cutoff_);
  mode_->setCurrentIndex(int(std::find(std::begin(kModes), std::end(kModes), o.mode) - std::begin(kModes)));
  distance_->setCurrentIndex(o.weights.distance == DistanceType::Euclidean ? 0 : 1);
  alpha_->setValue(o.weights.alpha);
  falloff_->setCurrentIndex(o.weights.falloff == Falloff::Surface ? 0 : o.weights.falloff == Falloff::Focal ? 1 : 2);
  band_->setValue(o.weights.band);
  band_->setEnabled(o.weights.falloff == Falloff::Surface);
  frameWeight_->setValue(o.frameWeight);
  reach_->setValue(o.weights.reach);
  cutoff_->setValue(o.weights.cutoff);
}

void PropertiesDock::applyTransform(int field) {
  const int active = document_.activeHandle();
  if (active < 0 || updating_) return;
  updating_ = true;  // keep the fields as typed (Euler angles do not survive a round trip)
  runGuarded(report_, tr("Cannot change the pose"), [&] {
    Pose pose = document_.pose();
    LocalTransform& local = pose.locals[std::size_t(active)];
    local.translation = {float(translation_[0]->value()), float(translation_[1]->value()), float(translation_[2]->value())};
    if (field >= 3 && field < 6) {
      const Eigen::Vector3d angles(rotation_[0]->value(), rotation_[1]->value(), rotation_[2]->value());
      const Eigen::Matrix3d bone = handleBoneAxes(document_.rig().handles[std::size_t(active)]).cast<double>();
      const Eigen::Matrix3d r = bone * rotationFromAngles(angles, currentOrder()).toRotationMatrix() * bone.transpose();
      local.rotation = Eigen::Quaterniond(r).cast<float>().normalized();
      shownAngles_ = angles;
      shownHandle_ = active;
    }
    local.scale = {float(scale_[0]->value()), float(scale_[1]->value())};
    document_.setPose(pose, tr("Edit '%1'").arg(name_->text()), kTransformMergeBase + 8 * active + field);
  });
  updating_ = false;
}

void PropertiesDock::applyName() {
  const int active = document_.activeHandle();
  if (active < 0 || name_->text().toStdString() == document_.rig().handles[std::size_t(active)].name) return;
  if (!runGuarded(report_, tr("Cannot rename the handle"), [&] { document_.renameHandle(active, name_->text()); })) showHandle();
}

void PropertiesDock::applyParent(int comboIndex) {
  const int active = document_.activeHandle();
  if (active < 0) return;
  const int parent = parent_->itemData(comboIndex).toInt();
  runGuarded(report_, tr("Cannot reparent the handle"), [&] {
    Rig rig = document_.rig();
    reparentHandle(rig, active, parent);
    document_.setRig(rig, tr("Reparent '%1'").arg(name_->text()));
  });
}

void PropertiesDock::applyRadius(double radius) {
  const int active = document_.activeHandle();
  if (active < 0 || updating_) return;
  updating_ = true;
  runGuarded(report_, tr("Cannot change the radius"), [&] {
    Rig rig = document_.rig();
    rig.handles[std::size_t(active)].radius = float(radius);
    document_.setRig(rig, tr("Change Radius"), kRadiusMergeBase + active);
  });
  updating_ = false;
}

void PropertiesDock::applyOptions(int field) {
  runGuarded(report_, tr("Cannot change the deformation"), [&] {
    DeformOptions options = document_.options();
    options.mode = kModes[std::clamp(mode_->currentIndex(), 0, 3)];
    options.weights.distance = distance_->currentIndex() == 1 ? DistanceType::Topological : DistanceType::Euclidean;
    options.weights.alpha = float(alpha_->value());
    constexpr Falloff kFalloffs[] = {Falloff::Surface, Falloff::Focal, Falloff::Heat};
    options.weights.falloff = kFalloffs[std::clamp(falloff_->currentIndex(), 0, 2)];
    options.weights.band = float(band_->value());
    options.frameWeight = float(frameWeight_->value());
    options.weights.reach = float(reach_->value());
    options.weights.cutoff = float(cutoff_->value());
    document_.setOptions(options, tr("Change Deformation"), kOptionsMergeBase + field);
  });
}

}  // namespace posemls::ui
