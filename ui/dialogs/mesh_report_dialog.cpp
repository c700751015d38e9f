#include "dialogs/mesh_report_dialog.h"

#include <QDialogButtonBox>
#include <algorithm>
#include <QPlainTextEdit>
#include <QVBoxLayout>

#include "document/document.h"
#include "posemls/mesh/mesh_report.h"
#include "posemls/shape/character_axes.h"

namespace posemls::ui {

QString meshReportSummary(const MeshReport& report, const QString& name) {
  std::vector<std::string> warnings = reportWarnings(report);
  if (warnings.empty()) return QString();
  // How many pieces a character is made of says most about how it will rig and pose (an
  // ogre's 44 pieces hid behind "+2 more"): that first, then the first other finding.
  const auto pieces = std::find_if(warnings.begin(), warnings.end(),
                                   [](const std::string& w) { return w.find("separate piece") != std::string::npos; });
  if (pieces != warnings.end()) std::rotate(warnings.begin(), pieces, pieces + 1);
  const std::size_t shown = std::min<std::size_t>(warnings.size(), 2);
  QString line = name + QStringLiteral(": ");
  for (std::size_t i = 0; i < shown; ++i) line += (i ? QStringLiteral("; ") : QString()) + QString::fromStdString(warnings[i]);
  if (warnings.size() > shown) line += QObject::tr(" (+%1 more, View > Mesh Report)").arg(warnings.size() - shown);
  else
    line += QObject::tr(" (View > Mesh Report)");
  return line;
}

MeshReportDialog::MeshReportDialog(Document& document, QWidget* parent) : QDialog(parent), document_(document) {
  setObjectName(QStringLiteral("meshReportDialog"));
  setWindowTitle(tr("Mesh Report"));
  setModal(false);
  text_ = new QPlainTextEdit(this);
  text_->setReadOnly(true);
  auto* buttons = new QDialogButtonBox(QDialogButtonBox::Close, this);
  connect(buttons, &QDialogButtonBox::rejected, this, &QDialog::close);
  auto* layout = new QVBoxLayout(this);
  layout->addWidget(text_);
  layout->addWidget(buttons);
  resize(520, 380);
  connect(&document_, &Document::meshChanged, this, &MeshReportDialog::refresh);
  refresh();
}

void MeshReportDialog::refresh() {
  const Mesh& mesh = document_.restMesh();
  const MeshReport& report = document_.restMeshReport();
  const CharacterAxes axes = detectCharacterAxes(mesh);
  QString text = QString::fromStdString(formatReport(report));
  text += tr("detected up axis: %1 (confidence %2), forward axis: %3 (confidence %4)\n")
              .arg(upAxisName(axes.up))
              .arg(double(axes.upConfidence), 0, 'f', 2)
              .arg(upAxisName(axes.forward))
              .arg(double(axes.forwardConfidence), 0, 'f', 2);
  for (const std::string& w : reportWarnings(report)) text += tr("warning: ") + QString::fromStdString(w) + QLatin1Char('\n');
  text_->setPlainText(text);
}

QString MeshReportDialog::text() const { return text_->toPlainText(); }

}  // namespace posemls::ui
