#pragma once
// The session's safety net: the open project autosaved to a recovery file (every few
// minutes while it has unsaved changes, and before every export), and at start-up the
// recovery files a crashed session left offered back.

#include <QObject>
#include <functional>

#include "common/error_reporter.h"
#include "dialogs/recovery.h"

class QMainWindow;

namespace posemls::ui {

class Document;

class SessionRecovery : public QObject {
  Q_OBJECT

 public:
  /// Asked at start-up about a recovery file; true recovers it.
  using RecoveryQuestion = std::function<bool(const RecoveryCandidate& candidate)>;

  /// Autosaves `document` into `recovery` (tests pass a scratch folder); failures show in
  /// `window`'s status bar.
  SessionRecovery(QMainWindow& window, Document& document, ErrorReporter reportError, RecoveryStore recovery = RecoveryStore());

  const RecoveryStore& recovery() const { return recovery_; }
  Autosaver& autosaver() { return *autosaver_; }

  /// At start-up: for each recovery file a crashed session left, asks `question`; a yes
  /// copies it beside the project it stands for ("NAME (recovered).posemls"; into the
  /// recovery folder for an unsaved one) and opens that; the recovery file is removed
  /// either way. Returns true if a project was recovered.
  bool offerRecovery(const RecoveryQuestion& question);
  /// Removes this session's recovery file: call on a clean exit.
  void endSession();

 public slots:
  /// Writes the recovery file now.
  void autosaveNow();

 private:
  Document& document_;
  ErrorReporter reportError_;
  RecoveryStore recovery_;
  Autosaver* autosaver_ = nullptr;
};

}  // namespace posemls::ui
