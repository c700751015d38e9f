#pragma once
// File > Export glTF: the options of `posemls-cli export` (a skin among them), an estimate of the file's size,
// and the bake and write on a worker thread with a progress bar and a cancel button. The
// result (frames, targets, error, size) is shown at the end; the choices are remembered
// (QSettings "export/...").

#include <QDialog>
#include <memory>
#include <optional>

#include "posemls/animation/animation.h"
#include "posemls/export/gltf_export.h"
#include "posemls/mesh/mesh.h"
#include "posemls/mls/deformer.h"
#include "posemls/rig/rig.h"

class QCheckBox;
class QComboBox;
class QDialogButtonBox;
class QDoubleSpinBox;
class QLabel;
class QLineEdit;
class QProgressBar;
class QPushButton;
class QSpinBox;

namespace posemls::ui {

class BackgroundTask;

class ExportDialog : public QDialog {
  Q_OBJECT

 public:
  /// Exports `clips` (one animation each) of the scene `rest` posing `rig` (its IK chains
  /// included) deformed by `deformer` (all copied: the window keeps posing and editing
  /// while the export runs). `suggestedPath` is used when no earlier choice is remembered.
  ExportDialog(const Mesh& rest, const Deformer& deformer, Rig rig, std::vector<Clip> clips, const QString& suggestedPath,
               QWidget* parent = nullptr);
  ~ExportDialog() override;

  /// The output file and the options as the controls show them.
  QString path() const;
  void setPath(const QString& path);
  GltfExportOptions options() const;
  void setOptions(const GltfExportOptions& options);
  /// The estimate shown: bytes of a per-frame file, or of a compressed one per target.
  QString sizeEstimate() const;

  bool exporting() const;
  /// The last finished export's report; nullopt before one or after a failure.
  const std::optional<ExportReport>& lastReport() const { return report_; }
  /// The last failure's message (core's), empty after a success.
  QString lastError() const { return error_; }

  QPushButton* exportButton() const { return exportButton_; }
  QPushButton* cancelButton() const { return cancelButton_; }
  QProgressBar* progressBar() const { return progress_; }

 public slots:
  /// Starts the export (does nothing while one runs).
  void startExport();
  /// Asks the running export to stop; the previous file, if any, is kept.
  void cancelExport();

 signals:
  /// An export finished and wrote its files.
  void exported(const posemls::ExportReport& report);
  /// An export failed or was cancelled; `message` says which.
  void exportFailed(const QString& message);

 protected:
  void reject() override;

 private:
  void buildControls();
  void chooseFile();
  void updateEstimate();
  void updateEnabled();
  QString skinResultText(const ExportReport& report) const;
  void setRunning(bool running);
  void finishExport(const QString& error, bool cancelled);
  void readSettings();
  void writeSettings() const;

  Mesh rest_;
  std::shared_ptr<const Deformer> deformer_;
  Rig rig_;
  std::vector<Clip> clips_;
  BackgroundTask* task_;
  std::shared_ptr<ExportReport> running_;  // filled by the worker
  std::optional<ExportReport> report_;
  QString error_;

  QLineEdit* pathEdit_ = nullptr;
  QComboBox* encoding_ = nullptr;
  QDoubleSpinBox* maxError_ = nullptr;
  QSpinBox* frameStep_ = nullptr;
  QSpinBox* maxTargets_ = nullptr;
  QCheckBox* normals_ = nullptr;
  QCheckBox* handles_ = nullptr;
  QComboBox* skin_ = nullptr;         // 0: morph targets; 4 or 8: a skin with that many influences
  QComboBox* correctives_ = nullptr;  // Correctives, with a skin
  QLabel* estimate_ = nullptr;
  QLabel* result_ = nullptr;
  QProgressBar* progress_ = nullptr;
  QPushButton* exportButton_ = nullptr;
  QPushButton* cancelButton_ = nullptr;
  QPushButton* closeButton_ = nullptr;
};

}  // namespace posemls::ui
