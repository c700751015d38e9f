#pragma once
// Long work (weights, a bake, an export) on a worker thread, with progress and
// cancellation, so the window never freezes. Its end is reported on the thread that owns
// the task (the GUI thread). Either one piece of work at a time (start: an export), or the
// latest request wins (restart: weights after each rig edit, the older runs abandoned).

#include <QObject>
#include <QPointer>
#include <QString>
#include <QThread>
#include <atomic>
#include <functional>
#include <memory>
#include <vector>

#include "posemls/base/progress.h"

namespace posemls::ui {

class BackgroundTask : public QObject {
  Q_OBJECT

 public:
  /// The work: runs on the worker thread; reports through the callback (which returns
  /// false once cancelled: throw posemls::Cancelled then); throws to fail.
  using Work = std::function<void(const ProgressCallback& progress)>;
  /// Called on the owner's thread when the work ends: `error` empty on success.
  using Done = std::function<void(const QString& error, bool cancelled)>;

  explicit BackgroundTask(QObject* parent = nullptr, QThread::Priority priority = QThread::InheritPriority);
  /// Cancels the running work and waits for every worker thread.
  ~BackgroundTask() override;

  /// Starts `work`. Returns false (and does nothing) while other work runs.
  bool start(Work work, Done done);
  /// Starts `work` whether or not other work runs: the running work is abandoned (asked
  /// to stop; its Done is never called and its progress no longer reported).
  void restart(Work work, Done done);
  /// Asks the running work to stop; its Done hears cancelled = true.
  void cancel();
  /// Abandons the running work at once: running() is false on return, its Done is never called.
  void abandon();
  bool running() const { return run_ != nullptr; }

 signals:
  /// Progress in [0, 1], at most about a hundred times per run.
  void progressed(double fraction);

 private:
  struct Run {
    std::atomic<bool> cancel{false};
    QPointer<QThread> thread;  ///< touched on the owner's thread only
  };
  void launch(Work work, Done done);
  void finish(const std::shared_ptr<Run>& run, const QString& error, bool cancelled);

  QThread::Priority priority_;
  std::shared_ptr<Run> run_;  ///< the work whose end is wanted; null when none
  Done done_;
  std::vector<QPointer<QThread>> threads_;  ///< the current run's and abandoned runs' threads
};

}  // namespace posemls::ui
