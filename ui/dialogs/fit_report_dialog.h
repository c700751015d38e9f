#pragma once
// The fit's per-chain report after Rig > Fit Template: one row per chain (placed, placed
// with warnings, failed, and why), failed rows marked; "Select Failed Joints" (or a double
// click on a row) selects the handles of the failed chains (or of that row's chain) so
// they are highlighted in the viewport and ready to fix. Not modal, shown without
// taking the focus from the viewport.

#include <QDialog>
#include <vector>

#include "posemls/rig/rig_fit.h"

class QListWidget;
class QPushButton;

namespace posemls::ui {

class Document;

class FitReportDialog : public QDialog {
  Q_OBJECT

 public:
  FitReportDialog(Document& document, QWidget* parent = nullptr);
  /// Shows the report of a fit whose rig the document now has.
  void setReport(const std::vector<ChainReport>& chains);
  /// Selects the handles of every failed chain; returns how many.
  int selectFailed();
  QListWidget* list() const { return list_; }

 private:
  Document& document_;
  std::vector<ChainReport> chains_;
  QListWidget* list_;
  QPushButton* select_;
};

}  // namespace posemls::ui
