#include "dialogs/fit_report_dialog.h"

#include <QDialogButtonBox>
#include <QListWidget>
#include <QPushButton>
#include <QVBoxLayout>

#include "document/document.h"

namespace posemls::ui {

FitReportDialog::FitReportDialog(Document& document, QWidget* parent) : QDialog(parent), document_(document) {
  setObjectName(QStringLiteral("fitReportDialog"));
  setWindowTitle(tr("Fit Report"));
  setModal(false);
  setAttribute(Qt::WA_ShowWithoutActivating);
  list_ = new QListWidget(this);
  auto* buttons = new QDialogButtonBox(QDialogButtonBox::Close, this);
  select_ = buttons->addButton(tr("Select Failed Joints"), QDialogButtonBox::ActionRole);
  connect(select_, &QPushButton::clicked, this, &FitReportDialog::selectFailed);
  connect(buttons, &QDialogButtonBox::rejected, this, &QDialog::close);
  connect(list_, &QListWidget::itemDoubleClicked, this, [this](QListWidgetItem* item) {
    const auto row = static_cast<std::size_t>(list_->row(item));
    if (row < chains_.size()) document_.setSelection(chains_[row].handles);
  });
  auto* layout = new QVBoxLayout(this);
  layout->addWidget(list_);
  layout->addWidget(buttons);
  resize(560, 320);
}

void FitReportDialog::setReport(const std::vector<ChainReport>& chains) {
  chains_ = chains;
  list_->clear();
  bool failed = false;
  for (const ChainReport& c : chains_) {
    QString text = QString::fromStdString(c.name) + QStringLiteral(": ") + QString::fromLatin1(chainStatusName(c.status));
    if (!c.retry.empty()) text += QStringLiteral(" (") + QString::fromStdString(c.retry) + QLatin1Char(')');
    for (const std::string& p : c.problems) text += QStringLiteral("; ") + QString::fromStdString(p);
    auto* item = new QListWidgetItem(text, list_);
    if (c.status == ChainStatus::Failed) item->setForeground(QColor(220, 60, 50)), failed = true;
    else if (c.status == ChainStatus::Warnings)
      item->setForeground(QColor(200, 150, 30));
  }
  select_->setEnabled(failed);
}

int FitReportDialog::selectFailed() {
  std::vector<int> handles;
  for (const ChainReport& c : chains_)
    if (c.status == ChainStatus::Failed) handles.insert(handles.end(), c.handles.begin(), c.handles.end());
  const int valid = static_cast<int>(document_.rig().handles.size());
  handles.erase(std::remove_if(handles.begin(), handles.end(), [&](int h) { return h >= valid; }), handles.end());
  document_.setSelection(handles);
  return static_cast<int>(handles.size());
}

}  // namespace posemls::ui
