#include "window/weights_status.h"

#include <QHBoxLayout>
#include <QLabel>
#include <QProgressBar>
#include <QToolButton>
#include <cmath>

#include "document/document.h"
#include "document/weights_service.h"

namespace posemls::ui {

WeightsStatus::WeightsStatus(Document& document, QWidget* parent)
    : QWidget(parent), document_(document), label_(new QLabel(tr("weights"))), bar_(new QProgressBar), cancel_(new QToolButton) {
  setObjectName("weightsStatus");
  auto* layout = new QHBoxLayout(this);
  layout->setContentsMargins(6, 0, 6, 0);
  bar_->setRange(0, 100);
  bar_->setMaximumWidth(120);
  bar_->setMaximumHeight(14);
  cancel_->setText(tr("Cancel"));
  cancel_->setObjectName("cancelWeightsButton");
  cancel_->setToolTip(tr("Stop computing the weights (the mesh keeps its last shape)"));
  layout->addWidget(label_);
  layout->addWidget(bar_);
  layout->addWidget(cancel_);
  connect(cancel_, &QToolButton::clicked, this, [this] { document_.weights().cancel(); });
  connect(&document_.weights(), &WeightsService::started, this, &WeightsStatus::started);
  connect(&document_.weights(), &WeightsService::progress, this, &WeightsStatus::progressed);
  connect(&document_.weights(), &WeightsService::finished, this, &WeightsStatus::finished);
  hide();
}

void WeightsStatus::started() {
  label_->setText(tr("computing weights"));
  bar_->setValue(0);
  bar_->show();
  cancel_->show();
  show();
}

void WeightsStatus::progressed(double fraction) { bar_->setValue(int(std::lround(100.0 * fraction))); }

void WeightsStatus::finished(bool ok, const QString& message) {
  if (ok || document_.weights().computing()) {
    hide();
    return;
  }
  label_->setText(tr("weights: %1").arg(message));
  label_->setToolTip(message);
  bar_->hide();
  cancel_->hide();
}

}  // namespace posemls::ui
