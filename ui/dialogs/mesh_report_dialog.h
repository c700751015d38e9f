#pragma once
// View > Mesh Report: what the open-file checks found in the mesh (holes, unused vertices,
// non-manifold edges, degenerate faces, pieces, an inside-out surface) and its detected up
// axis. Not modal: the status bar shows the one-line summary when a mesh opens, this shows
// the details.

#include <QDialog>
#include <QString>

#include "posemls/mesh/mesh_report.h"

class QLabel;
class QPlainTextEdit;

namespace posemls::ui {

class Document;

/// The one status-bar line for a freshly opened mesh: its pieces first when there are
/// several, then up to one more finding ("ogre.obj: 44 separate pieces; 1,894 boundary
/// edges: ... (+1 more, View > Mesh Report)"); empty when the checks found nothing.
QString meshReportSummary(const MeshReport& report, const QString& name);

class MeshReportDialog : public QDialog {
  Q_OBJECT

 public:
  MeshReportDialog(Document& document, QWidget* parent = nullptr);
  /// Recomputes the report of the document's mesh (it follows meshChanged()).
  void refresh();
  QString text() const;

 private:
  Document& document_;
  QPlainTextEdit* text_;
};

}  // namespace posemls::ui
