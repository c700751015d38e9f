#include "dialogs/export_dialog.h"

#include <QCheckBox>
#include <QComboBox>
#include <QDoubleSpinBox>
#include <QFileDialog>
#include <QFileInfo>
#include <QFormLayout>
#include <QHBoxLayout>
#include <QLabel>
#include <QLineEdit>
#include <QLocale>
#include <QProgressBar>
#include <QPushButton>
#include <QSettings>
#include <QSpinBox>
#include <QToolButton>
#include <QVBoxLayout>

#include "common/background_task.h"
#include "common/eigen_qt.h"
#include "posemls/animation/bake.h"

namespace posemls::ui {

namespace {

const QString kPathKey = QStringLiteral("export/path");
const QString kEncodingKey = QStringLiteral("export/targets");
const QString kMaxErrorKey = QStringLiteral("export/maxError");
const QString kFrameStepKey = QStringLiteral("export/frameStep");
const QString kMaxTargetsKey = QStringLiteral("export/maxTargets");
const QString kNormalsKey = QStringLiteral("export/normals");
const QString kHandlesKey = QStringLiteral("export/handles");
const QString kSkinKey = QStringLiteral("export/skinInfluences");  // 0: no skin
const QString kCorrectivesKey = QStringLiteral("export/correctives");

QString bytesText(double bytes) { return QLocale().formattedDataSize(qint64(bytes)); }

}  // namespace

ExportDialog::ExportDialog(const Mesh& rest, const Deformer& deformer, Rig rig, std::vector<Clip> clips,
                           const QString& suggestedPath, QWidget* parent)
    : QDialog(parent),
      rest_(rest),
      deformer_(std::make_shared<const Deformer>(deformer)),
      rig_(std::move(rig)),
      clips_(std::move(clips)),
      task_(new BackgroundTask(this)) {
  setObjectName(QStringLiteral("exportDialog"));
  setWindowTitle(tr("Export glTF"));
  buildControls();
  setPath(suggestedPath);
  readSettings();
  updateEstimate();
  setRunning(false);
  connect(task_, &BackgroundTask::progressed, this, [this](double f) { progress_->setValue(int(f * 1000.0)); });
}

ExportDialog::~ExportDialog() = default;

void ExportDialog::buildControls() {
  pathEdit_ = new QLineEdit(this);
  pathEdit_->setObjectName(QStringLiteral("exportPath"));
  auto* browse = new QToolButton(this);
  browse->setText(tr("..."));
  connect(browse, &QToolButton::clicked, this, &ExportDialog::chooseFile);
  auto* pathRow = new QHBoxLayout;
  pathRow->addWidget(pathEdit_);
  pathRow->addWidget(browse);

  encoding_ = new QComboBox(this);
  encoding_->addItem(tr("Compressed (a small basis of targets)"), int(TargetEncoding::Compressed));
  encoding_->addItem(tr("Per frame (one target per frame, exact)"), int(TargetEncoding::PerFrame));
  maxError_ = new QDoubleSpinBox(this);
  maxError_->setDecimals(6);
  maxError_->setRange(1e-6, 0.1);
  maxError_->setSingleStep(1e-4);
  maxError_->setValue(1e-3);
  maxError_->setToolTip(tr("Largest vertex error of the compressed targets, as a fraction of the mesh's size"));
  frameStep_ = new QSpinBox(this);
  frameStep_->setRange(1, 1000);
  maxTargets_ = new QSpinBox(this);
  maxTargets_->setRange(0, 100000);
  maxTargets_->setValue(256);
  maxTargets_->setSpecialValueText(tr("no limit"));
  maxTargets_->setToolTip(tr("three.js and many mobile GPUs fail beyond 256 morph targets"));
  normals_ = new QCheckBox(tr("Normals in the targets"), this);
  normals_->setChecked(true);
  handles_ = new QCheckBox(tr("Handles as animated empty nodes"), this);
  skin_ = new QComboBox(this);
  skin_->setObjectName(QStringLiteral("exportSkin"));
  skin_->addItem(tr("None (morph targets)"), 0);
  skin_->addItem(tr("4 influences (three.js, game engines)"), 4);
  skin_->addItem(tr("8 influences (Blender)"), 8);
  skin_->setToolTip(tr("The rig as a glTF skeleton, with skinning weights fitted to the animation"));
  correctives_ = new QComboBox(this);
  correctives_->setObjectName(QStringLiteral("exportCorrectives"));
  correctives_->addItem(tr("None"), int(Correctives::None));
  correctives_->addItem(tr("Compressed targets (within max error)"), int(Correctives::Compressed));
  correctives_->setToolTip(tr("Morph targets for what skinning misses, so that every frame is within the max error"));
  estimate_ = new QLabel(this);
  estimate_->setObjectName(QStringLiteral("exportEstimate"));
  result_ = new QLabel(this);
  result_->setObjectName(QStringLiteral("exportResult"));
  result_->setWordWrap(true);
  result_->setTextInteractionFlags(Qt::TextSelectableByMouse);
  progress_ = new QProgressBar(this);
  progress_->setRange(0, 1000);

  auto* form = new QFormLayout;
  form->addRow(tr("File (.glb or .gltf):"), pathRow);
  form->addRow(tr("Targets:"), encoding_);
  form->addRow(tr("Max error:"), maxError_);
  form->addRow(tr("Frame step:"), frameStep_);
  form->addRow(tr("Max targets:"), maxTargets_);
  form->addRow(QString(), normals_);
  form->addRow(QString(), handles_);
  form->addRow(tr("Skin:"), skin_);
  form->addRow(tr("Correctives:"), correctives_);
  form->addRow(tr("Estimated size:"), estimate_);

  exportButton_ = new QPushButton(tr("Export"), this);
  exportButton_->setDefault(true);
  cancelButton_ = new QPushButton(tr("Cancel Export"), this);
  closeButton_ = new QPushButton(tr("Close"), this);
  auto* buttons = new QHBoxLayout;
  buttons->addStretch();
  buttons->addWidget(exportButton_);
  buttons->addWidget(cancelButton_);
  buttons->addWidget(closeButton_);
  connect(exportButton_, &QPushButton::clicked, this, &ExportDialog::startExport);
  connect(cancelButton_, &QPushButton::clicked, this, &ExportDialog::cancelExport);
  connect(closeButton_, &QPushButton::clicked, this, &ExportDialog::reject);

  auto* layout = new QVBoxLayout(this);
  layout->addLayout(form);
  layout->addWidget(progress_);
  layout->addWidget(result_);
  layout->addLayout(buttons);

  const auto changed = [this] { updateEstimate(); };
  connect(encoding_, &QComboBox::currentIndexChanged, this, changed);
  connect(frameStep_, &QSpinBox::valueChanged, this, changed);
  connect(maxTargets_, &QSpinBox::valueChanged, this, changed);
  connect(normals_, &QCheckBox::toggled, this, changed);
  connect(correctives_, &QComboBox::currentIndexChanged, this, changed);
  connect(skin_, &QComboBox::currentIndexChanged, this, [this] {
    updateEnabled();
    updateEstimate();
  });
}

void ExportDialog::updateEnabled() {
  const bool running = task_->running(), skinned = skin_->currentData().toInt() > 0;
  for (QWidget* w : std::initializer_list<QWidget*>{pathEdit_, maxError_, frameStep_, maxTargets_, normals_, skin_})
    w->setEnabled(!running);
  // A skin replaces the whole-mesh targets, and its handles are the joints.
  encoding_->setEnabled(!running && !skinned);
  handles_->setEnabled(!running && !skinned);
  correctives_->setEnabled(!running && skinned);
}

QString ExportDialog::path() const { return pathEdit_->text(); }
void ExportDialog::setPath(const QString& path) { pathEdit_->setText(path); }

GltfExportOptions ExportDialog::options() const {
  GltfExportOptions options;
  options.targets = TargetEncoding(encoding_->currentData().toInt());
  options.maxError = maxError_->value();
  options.frameStep = frameStep_->value();
  options.maxTargets = std::size_t(maxTargets_->value());
  options.normals = normals_->isChecked();
  options.handles = handles_->isChecked();
  options.skin.enabled = skin_->currentData().toInt() > 0;
  if (options.skin.enabled) options.skin.influences = skin_->currentData().toInt();
  options.skin.correctives = Correctives(correctives_->currentData().toInt());
  options.meshName = QFileInfo(path()).completeBaseName().toStdString();
  return options;
}

void ExportDialog::setOptions(const GltfExportOptions& options) {
  encoding_->setCurrentIndex(encoding_->findData(int(options.targets)));
  maxError_->setValue(options.maxError);
  frameStep_->setValue(options.frameStep);
  maxTargets_->setValue(int(options.maxTargets));
  normals_->setChecked(options.normals);
  handles_->setChecked(options.handles);
  skin_->setCurrentIndex(std::max(0, skin_->findData(options.skin.enabled ? options.skin.influences : 0)));
  correctives_->setCurrentIndex(correctives_->findData(int(options.skin.correctives)));
  updateEnabled();
  updateEstimate();
}

QString ExportDialog::sizeEstimate() const { return estimate_->text(); }

void ExportDialog::updateEstimate() {
  // Base: positions and normals (12 bytes each) and indices; a target: 12 bytes a vertex
  // for positions, as many again for normals; weights are small beside them.
  const double vertices = double(rest_.vertexCount());
  const double base =
      vertices * (rest_.triangles.empty() ? 12.0 : 24.0) + double(rest_.triangles.size()) * 3.0 * (vertices <= 65535 ? 2.0 : 4.0);
  const double perTarget = vertices * (normals_->isChecked() && !rest_.triangles.empty() ? 24.0 : 12.0);
  std::size_t frames = 0;
  try {
    for (const Clip& clip : clips_) frames += bakeFrames(clip, frameStep_->value()).size();
  } catch (const std::exception&) {}
  const std::size_t limit = std::size_t(maxTargets_->value());
  if (const int influences = skin_->currentData().toInt(); influences > 0) {
    // A skin: 20 bytes a vertex per 4 influences (byte joints, float weights); correctives
    // are position-only targets.
    const double skin = base + vertices * 20.0 * double(influences / 4);
    estimate_->setText(Correctives(correctives_->currentData().toInt()) == Correctives::None
                           ? tr("%1 (%2 frames of joint animation)").arg(bytesText(skin)).arg(frames)
                           : tr("%1 + %2 per corrective target (%3 frames; the number of targets is found when fitting)")
                                 .arg(bytesText(skin))
                                 .arg(bytesText(vertices * 12.0))
                                 .arg(frames));
  } else if (TargetEncoding(encoding_->currentData().toInt()) == TargetEncoding::PerFrame) {
    const std::size_t targets = limit ? std::min(frames, limit) : frames;
    estimate_->setText(tr("%1 (%2 frames, %3 targets%4)")
                           .arg(bytesText(base + perTarget * double(targets)))
                           .arg(frames)
                           .arg(targets)
                           .arg(limit && frames > limit ? tr(": the frame step will be raised to fit the limit") : QString()));
  } else {
    estimate_->setText(tr("%1 + %2 per target (%3 frames; the number of targets is found when baking)")
                           .arg(bytesText(base))
                           .arg(bytesText(perTarget))
                           .arg(frames));
  }
}

void ExportDialog::chooseFile() {
  const QString chosen =
      QFileDialog::getSaveFileName(this, tr("Export glTF"), path(), tr("glTF binary (*.glb);;glTF with a .bin (*.gltf)"));
  if (!chosen.isEmpty()) setPath(chosen);
}

bool ExportDialog::exporting() const { return task_->running(); }

void ExportDialog::setRunning(bool running) {
  exportButton_->setEnabled(!running);
  cancelButton_->setEnabled(running);
  closeButton_->setEnabled(!running);
  updateEnabled();
  if (running) progress_->setValue(0);
}

void ExportDialog::startExport() {
  if (task_->running()) return;
  const QString target = path();
  const GltfExportOptions chosen = options();
  writeSettings();
  report_.reset();
  error_.clear();
  result_->setText(tr("Baking %1...").arg(QFileInfo(target).fileName()));
  auto report = std::make_shared<ExportReport>();
  running_ = report;
  setRunning(true);
  // The worker holds its own copies: the dialog may close, the window may pose meanwhile.
  task_->start(
      [rest = rest_, deformer = deformer_, rig = rig_, clips = clips_, file = toPath(target), chosen,
       report](const ProgressCallback& progress) {
        std::vector<const Clip*> pointers;
        for (const Clip& clip : clips) pointers.push_back(&clip);
        *report = exportGltf(rest, *deformer, rig, pointers, file, chosen, progress);
      },
      [this](const QString& error, bool cancelled) { finishExport(error, cancelled); });
}

void ExportDialog::cancelExport() { task_->cancel(); }

void ExportDialog::finishExport(const QString& error, bool cancelled) {
  setRunning(false);
  if (cancelled || !error.isEmpty()) {
    error_ = cancelled ? tr("Export cancelled; no file was written.") : error;
    result_->setText(error_);
    progress_->setValue(0);
    emit exportFailed(error_);
    return;
  }
  report_ = *running_;
  const ExportReport& r = *report_;
  QString text = tr("Wrote %1: %2 animation(s), %3 frames, %4 targets, largest error %5 (%6 of the size), %7 in %8 s.")
                     .arg(QFileInfo(path()).fileName())
                     .arg(r.animations)
                     .arg(r.frames)
                     .arg(r.targets)
                     .arg(r.maxError, 0, 'g', 3)
                     .arg(r.diagonal > 0 ? r.maxError / r.diagonal : 0.0, 0, 'g', 3)
                     .arg(bytesText(double(r.bytes)))
                     .arg(r.bakeSeconds + r.encodeSeconds + r.writeSeconds, 0, 'f', 2);
  if (r.joints > 0) text += QLatin1Char('\n') + skinResultText(r);
  for (const auto& warning : r.warnings) text += QLatin1Char('\n') + tr("Note: ") + QString::fromStdString(warning);
  result_->setText(text);
  progress_->setValue(1000);
  emit exported(r);
}

QString ExportDialog::skinResultText(const ExportReport& r) const {
  return tr("Skin: %1 joints, %2 influences, fitted in %3 s; RMS error %4 (%5 of the size).")
      .arg(r.joints)
      .arg(r.influences)
      .arg(r.fitSeconds, 0, 'f', 2)
      .arg(r.rmsError, 0, 'g', 3)
      .arg(r.diagonal > 0 ? r.rmsError / r.diagonal : 0.0, 0, 'g', 3);
}

void ExportDialog::reject() {
  if (task_->running()) return;  // cancel first: closing must not lose track of the bake
  QDialog::reject();
}

void ExportDialog::readSettings() {
  QSettings settings;
  const QFileInfo remembered(settings.value(kPathKey).toString());
  if (settings.contains(kPathKey) && QFileInfo(remembered.absolutePath()).isWritable()) {
    // Keep the remembered folder (while it can still be written) and format, with the
    // scene's suggested name.
    const QFileInfo suggested(path());
    setPath(remembered.absolutePath() + QLatin1Char('/') + suggested.completeBaseName() + QLatin1Char('.') + remembered.suffix());
  }
  GltfExportOptions o;
  o.targets = TargetEncoding(settings.value(kEncodingKey, int(o.targets)).toInt());
  o.maxError = settings.value(kMaxErrorKey, o.maxError).toDouble();
  o.frameStep = settings.value(kFrameStepKey, o.frameStep).toInt();
  o.maxTargets = std::size_t(settings.value(kMaxTargetsKey, qulonglong(o.maxTargets)).toULongLong());
  o.normals = settings.value(kNormalsKey, o.normals).toBool();
  o.handles = settings.value(kHandlesKey, o.handles).toBool();
  const int influences = settings.value(kSkinKey, 0).toInt();
  o.skin.enabled = influences == 4 || influences == 8;
  if (o.skin.enabled) o.skin.influences = influences;
  o.skin.correctives =
      settings.value(kCorrectivesKey, 0).toInt() == int(Correctives::Compressed) ? Correctives::Compressed : Correctives::None;
  setOptions(o);
}

void ExportDialog::writeSettings() const {
  QSettings settings;
  const GltfExportOptions o = options();
  settings.setValue(kPathKey, path());
  settings.setValue(kEncodingKey, int(o.targets));
  settings.setValue(kMaxErrorKey, o.maxError);
  settings.setValue(kFrameStepKey, o.frameStep);
  settings.setValue(kMaxTargetsKey, qulonglong(o.maxTargets));
  settings.setValue(kNormalsKey, o.normals);
  settings.setValue(kHandlesKey, o.handles);
  settings.setValue(kSkinKey, o.skin.enabled ? o.skin.influences : 0);
  settings.setValue(kCorrectivesKey, int(o.skin.correctives));
}

}  // namespace posemls::ui
