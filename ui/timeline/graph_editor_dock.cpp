#include "timeline/graph_editor_dock.h"

#include <QComboBox>
#include <QHBoxLayout>
#include <QLabel>
#include <QSignalBlocker>
#include <QToolButton>
#include <QVBoxLayout>

#include "timeline/graph_editor_widget.h"

namespace posemls::ui {

namespace {

QComboBox* comboBox(QWidget* parent, const char* name, const QStringList& items, const QString& tip) {
  auto* box = new QComboBox(parent);
  box->setObjectName(QLatin1String(name));
  box->addItems(items);
  box->setToolTip(tip);
  // Shrinks with the dock rather than holding the window wider than its screen.
  box->setSizeAdjustPolicy(QComboBox::AdjustToMinimumContentsLengthWithIcon);
  box->setMinimumContentsLength(5);
  return box;
}

}  // namespace

GraphEditorDock::GraphEditorDock(QWidget* parent) : QDockWidget(tr("Graph Editor"), parent) {
  setObjectName(QStringLiteral("graphEditorDock"));
  auto* body = new QWidget(this);
  auto* bar = new QHBoxLayout;
  bar->setContentsMargins(4, 2, 4, 2);
  channels_ = comboBox(body, "graphChannels", {tr("All channels"), tr("Location"), tr("Rotation"), tr("Scale")},
                       tr("The channels shown"));
  order_ = new QComboBox(body);
  order_->setObjectName(QStringLiteral("graphRotationOrder"));
  order_->setToolTip(tr("The order the rotation curves' angles apply in"));
  for (RotationOrder order :
       {RotationOrder::XYZ, RotationOrder::XZY, RotationOrder::YXZ, RotationOrder::YZX, RotationOrder::ZXY, RotationOrder::ZYX})
    order_->addItem(QString::fromLatin1(rotationOrderName(order)), int(order));
  interpolation_ = comboBox(body, "graphInterpolation", {tr("Constant"), tr("Linear"), tr("Bezier")},
                            tr("Interpolation from the selected keys to the next"));
  handleType_ = comboBox(body, "graphHandleType", {tr("Auto clamped"), tr("Aligned"), tr("Free"), tr("Vector")},
                         tr("The selected keys' Bezier handles"));
  auto* frameAll = new QToolButton(body);
  frameAll->setObjectName(QStringLiteral("graphFrameAll"));
  frameAll->setText(tr("Frame All"));
  frameAll->setToolTip(tr("Show every curve (Home)"));
  auto* frameSelected = new QToolButton(body);
  frameSelected->setObjectName(QStringLiteral("graphFrameSelected"));
  frameSelected->setText(tr("Frame Selected"));
  frameSelected->setToolTip(tr("Show the selected keys (F)"));
  bar->addWidget(channels_);
  bar->addWidget(new QLabel(tr("Order"), body));
  bar->addWidget(order_);
  bar->addSpacing(12);
  bar->addWidget(new QLabel(tr("Interpolation"), body));
  bar->addWidget(interpolation_);
  bar->addWidget(new QLabel(tr("Handles"), body));
  bar->addWidget(handleType_);
  bar->addStretch(1);
  bar->addWidget(frameAll);
  bar->addWidget(frameSelected);

  graph_ = new GraphEditorWidget(body);
  auto* layout = new QVBoxLayout(body);
  layout->setContentsMargins(0, 0, 0, 0);
  layout->setSpacing(0);
  layout->addLayout(bar);
  layout->addWidget(graph_, 1);
  setWidget(body);

  connect(channels_, &QComboBox::currentIndexChanged, this, [this](int index) {
    GraphChannels shown;
    if (index > 0) shown = {index == 1, index == 2, index == 3};
    graph_->setChannels(shown);
  });
  connect(order_, &QComboBox::currentIndexChanged, this,
          [this](int index) { graph_->setRotationOrder(RotationOrder(order_->itemData(index).toInt())); });
  connect(interpolation_, &QComboBox::activated, this,
          [this](int index) { graph_->setSelectedInterpolation(Interpolation(index)); });
  connect(handleType_, &QComboBox::activated, this, [this](int index) { graph_->setSelectedHandleType(KeyHandleType(index)); });
  connect(frameAll, &QToolButton::clicked, graph_, &GraphEditorWidget::frameAll);
  connect(frameSelected, &QToolButton::clicked, graph_, &GraphEditorWidget::frameSelected);
  connect(graph_, &GraphEditorWidget::selectionChanged, this, &GraphEditorDock::showSelection);
  showSelection();
}

void GraphEditorDock::showSelection() {
  // The boxes show the first selected key's settings; they apply to every selected key.
  const auto& selection = graph_->selection();
  interpolation_->setEnabled(!selection.empty());
  handleType_->setEnabled(!selection.empty());
  if (selection.empty()) return;
  const auto where = findGraphKey(graph_->curves(), selection.front());
  if (!where) return;
  const GraphKey& key = graph_->curves()[where->first].keys[where->second];
  const QSignalBlocker a(interpolation_), b(handleType_);
  interpolation_->setCurrentIndex(int(key.interpolation));
  handleType_->setCurrentIndex(int(key.handles));
}

}  // namespace posemls::ui
