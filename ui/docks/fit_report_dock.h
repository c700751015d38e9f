#pragma once
// The template fit's report, as a dock beside the view (it covers none of it): the frame
// the fit found, one wrapped row per chain (placed, placed with warnings, failed, and
// why; failed rows marked), what the mesh or the template had that the other lacked. A
// click on a row selects that chain's handles, so they show highlighted in the viewport;
// "Select Failed" selects every failed chain's. When markers would help (a failed chain,
// an uncertain frame) "Place Markers..." asks for them (markersRequested()).

#include <QDockWidget>
#include <vector>

#include "posemls/rig/rig_fit.h"

class QLabel;
class QListWidget;
class QPushButton;

namespace posemls::ui {

class Document;

class FitReportDock : public QDockWidget {
  Q_OBJECT

 public:
  explicit FitReportDock(Document& document, QWidget* parent = nullptr);
  /// Shows the report of a fit whose rig the document now has.
  void setReport(const FitResult& fit);
  /// Selects the handles of every failed chain; returns how many.
  int selectFailed();
  QListWidget* list() const { return list_; }
  QPushButton* markersButton() const { return markers_; }

 signals:
  /// The user asked to place markers for another fit.
  void markersRequested();

 private:
  Document& document_;
  std::vector<ChainReport> chains_;
  QLabel* summary_;
  QListWidget* list_;
  QPushButton* select_;
  QPushButton* markers_;
};

}  // namespace posemls::ui
