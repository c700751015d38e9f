#pragma once
// Crash recovery: the open project is written to a recovery file every few minutes and
// on every export; a clean exit removes it. A recovery file left by a process that is no
// longer running is what a crash leaves behind, and the next start offers it back.
//
// Each process writes its own file, "<folder>/recovery-<pid>.posemls", with the mesh
// referenced by absolute path, and a sidecar "recovery-<pid>.json" saying which project
// file it stands for and when it was written. Both are written atomically (core's
// saveProject / writeFileAtomically), so an interrupted autosave leaves the previous
// recovery file intact.

#include <QDateTime>
#include <QObject>
#include <QString>
#include <QTimer>
#include <functional>
#include <optional>

#include "posemls/project/project.h"

namespace posemls::ui {

/// A recovery file found at start-up.
struct RecoveryCandidate {
  QString recoveryPath;  ///< the .posemls to open
  QString originalPath;  ///< the project file it stands for; empty for an unsaved project
  QDateTime savedAt;
  qint64 pid = 0;  ///< the process that wrote it (no longer running)
};

class RecoveryStore {
 public:
  /// Files live in `folder` (created when first written); empty: the application's data
  /// location + "/recovery".
  explicit RecoveryStore(QString folder = {}, qint64 pid = 0);

  QString folder() const { return folder_; }
  /// This process's recovery file.
  QString recoveryPath() const;

  /// Writes `project` as this process's recovery file. `projectPath` is the project's own
  /// file (empty if unsaved), against which a relative mesh path is resolved and stored
  /// absolute; `meshPath`, when given, is the mesh's absolute path. Throws posemls::Error
  /// if the write fails (the previous recovery file is kept).
  void write(const Project& project, const QString& projectPath, const QString& meshPath = {}) const;
  /// Removes this process's recovery files (a clean exit, or after saving).
  void discard() const;

  /// Recovery files whose process is gone, newest first (never this process's own).
  std::vector<RecoveryCandidate> orphans() const;
  /// Removes a candidate's files (declined, or recovered and saved elsewhere).
  static void remove(const RecoveryCandidate& candidate);

 private:
  QString sidecarPath(qint64 pid) const;
  QString folder_;
  qint64 pid_;
};

/// Calls `save` every `interval` while the document has unsaved changes (the caller's
/// `isModified`), and on demand. Errors from `save` go to `onError`, never further.
class Autosaver : public QObject {
  Q_OBJECT

 public:
  Autosaver(std::function<void()> save, std::function<bool()> isModified, QObject* parent = nullptr);

  void setInterval(std::chrono::milliseconds interval) { timer_.setInterval(interval); }
  std::chrono::milliseconds interval() const { return timer_.intervalAsDuration(); }
  /// Receives the message of a failed autosave.
  void setErrorHandler(std::function<void(const QString&)> onError) { onError_ = std::move(onError); }
  /// How many autosaves have been written.
  int saves() const { return saves_; }

 public slots:
  /// Writes the recovery file now (also when unmodified: e.g. before an export).
  void saveNow();

 private:
  void tick();

  QTimer timer_;
  std::function<void()> save_;
  std::function<bool()> isModified_;
  std::function<void(const QString&)> onError_;
  int saves_ = 0;
};

}  // namespace posemls::ui
