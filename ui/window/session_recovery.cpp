#include "window/session_recovery.h"

#include <QFile>
#include <QFileInfo>
#include <QMainWindow>
#include <QStatusBar>
#include <QUndoStack>
#include <exception>

#include "document/document.h"
#include "posemls/base/errors.h"

namespace posemls::ui {

SessionRecovery::SessionRecovery(QMainWindow& window, Document& document, ErrorReporter reportError, RecoveryStore recovery)
    : QObject(&window), document_(document), reportError_(std::move(reportError)), recovery_(std::move(recovery)) {
  setObjectName(QStringLiteral("sessionRecovery"));
  autosaver_ = new Autosaver(
      [this] {
        if (document_.project()) recovery_.write(*document_.project(), document_.filePath(), document_.meshPath());
      },
      [this] { return !document_.undoStack()->isClean(); }, this);
  autosaver_->setErrorHandler(
      [&window](const QString& message) { window.statusBar()->showMessage(tr("Autosave failed: %1").arg(message), 10000); });
}

void SessionRecovery::autosaveNow() { autosaver_->saveNow(); }

bool SessionRecovery::offerRecovery(const RecoveryQuestion& question) {
  bool recovered = false;
  for (const RecoveryCandidate& candidate : recovery_.orphans()) {
    if (recovered) continue;  // one document at a time: the others wait for the next start
    if (question(candidate)) {
      // Beside the project it stands for, so the mesh path and Save behave as before the crash.
      const QFileInfo original(candidate.originalPath);
      const QString folder = candidate.originalPath.isEmpty() ? recovery_.folder() : original.absolutePath();
      const QString stem = candidate.originalPath.isEmpty() ? tr("untitled") : original.completeBaseName();
      QString target = folder + QLatin1Char('/') + tr("%1 (recovered).posemls").arg(stem);
      for (int n = 2; QFileInfo::exists(target); ++n)
        target = folder + QLatin1Char('/') + tr("%1 (recovered %2).posemls").arg(stem).arg(n);
      try {
        if (!QFile::copy(candidate.recoveryPath, target)) throw Error("cannot write '" + target.toStdString() + "'");
        document_.open(target);
        recovered = true;
      } catch (const std::exception& e) {
        reportError_(tr("Cannot recover the session"), QString::fromStdString(e.what()));
        continue;  // keep the recovery file for another try
      }
    }
    RecoveryStore::remove(candidate);  // recovered, or declined
  }
  return recovered;
}

void SessionRecovery::endSession() { recovery_.discard(); }

}  // namespace posemls::ui
