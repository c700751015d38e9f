#include "docks/fit_report_dock.h"

#include <QHBoxLayout>
#include <QLabel>
#include <QListWidget>
#include <QPushButton>
#include <QVBoxLayout>
#include <algorithm>

#include "document/document.h"

namespace posemls::ui {

FitReportDock::FitReportDock(Document& document, QWidget* parent) : QDockWidget(tr("Fit Report"), parent), document_(document) {
  setObjectName(QStringLiteral("fitReportDock"));
  auto* body = new QWidget(this);
  summary_ = new QLabel(body);
  summary_->setWordWrap(true);
  list_ = new QListWidget(body);
  list_->setObjectName(QStringLiteral("fitReportList"));
  list_->setWordWrap(true);
  list_->setTextElideMode(Qt::ElideNone);
  list_->setResizeMode(QListView::Adjust);
  select_ = new QPushButton(tr("Select Failed"), body);
  markers_ = new QPushButton(tr("Place Markers..."), body);
  markers_->setObjectName(QStringLiteral("placeMarkersButton"));
  markers_->setToolTip(tr("Click chin, wrists, elbows, knees and groin (or nose, paws and tail) on the mesh, then fit again"));
  connect(select_, &QPushButton::clicked, this, &FitReportDock::selectFailed);
  connect(markers_, &QPushButton::clicked, this, &FitReportDock::markersRequested);
  connect(list_, &QListWidget::itemClicked, this, [this](QListWidgetItem* item) {
    const auto row = static_cast<std::size_t>(item->data(Qt::UserRole).toInt());
    if (row < chains_.size()) document_.setSelection(chains_[row].handles);
  });
  auto* buttons = new QHBoxLayout;
  buttons->addWidget(select_);
  buttons->addWidget(markers_);
  buttons->addStretch();
  auto* layout = new QVBoxLayout(body);
  layout->addWidget(summary_);
  layout->addWidget(list_);
  layout->addLayout(buttons);
  setWidget(body);
}

void FitReportDock::setReport(const FitResult& fit) {
  chains_ = fit.chains;
  list_->clear();
  summary_->setText(tr("%1 chains, %2 with warnings, %3 failed; up (%4, %5, %6), forward (%7, %8, %9)")
                        .arg(fit.chains.size())
                        .arg(fit.warningChains())
                        .arg(fit.failedChains())
                        .arg(double(fit.frame.up.x()), 0, 'f', 2)
                        .arg(double(fit.frame.up.y()), 0, 'f', 2)
                        .arg(double(fit.frame.up.z()), 0, 'f', 2)
                        .arg(double(fit.frame.forward.x()), 0, 'f', 2)
                        .arg(double(fit.frame.forward.y()), 0, 'f', 2)
                        .arg(double(fit.frame.forward.z()), 0, 'f', 2));
  // Failed chains first: they are what the user came to read.
  std::vector<std::size_t> order(chains_.size());
  for (std::size_t i = 0; i < order.size(); ++i) order[i] = i;
  std::stable_sort(order.begin(), order.end(),
                   [&](std::size_t a, std::size_t b) { return int(chains_[a].status) > int(chains_[b].status); });
  for (std::size_t row : order) {
    const ChainReport& c = chains_[row];
    QString text = QString::fromStdString(c.name) + QStringLiteral(" (") + QString::fromLatin1(chainRoleName(c.role)) +
                   QStringLiteral("): ") + QString::fromLatin1(chainStatusName(c.status));
    if (!c.extremity.empty()) text += tr(" at the %1").arg(QString::fromStdString(c.extremity));
    for (const std::string& p : c.problems) text += QStringLiteral("; ") + QString::fromStdString(p);
    auto* item = new QListWidgetItem(text, list_);
    item->setData(Qt::UserRole, int(row));
    if (c.status == ChainStatus::Failed) item->setForeground(QColor(220, 60, 50));
    else if (c.status == ChainStatus::Warnings) item->setForeground(QColor(200, 150, 30));
  }
  for (const std::string& left : fit.unmatched) {
    auto* item = new QListWidgetItem(tr("unmatched: %1").arg(QString::fromStdString(left)), list_);
    item->setData(Qt::UserRole, -1);
    item->setForeground(QColor(150, 150, 150));
  }
  if (!fit.shapeProblem.empty()) summary_->setText(summary_->text() + QStringLiteral("\n") + QString::fromStdString(fit.shapeProblem));
  select_->setEnabled(fit.failedChains() > 0);
  markers_->setVisible(fit.wantsMarkers());
}

int FitReportDock::selectFailed() {
  std::vector<int> handles;
  for (const ChainReport& c : chains_)
    if (c.status == ChainStatus::Failed) handles.insert(handles.end(), c.handles.begin(), c.handles.end());
  const int valid = static_cast<int>(document_.rig().handles.size());
  handles.erase(std::remove_if(handles.begin(), handles.end(), [&](int h) { return h >= valid; }), handles.end());
  document_.setSelection(handles);
  return static_cast<int>(handles.size());
}

}  // namespace posemls::ui
