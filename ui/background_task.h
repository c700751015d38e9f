#pragma once
// Long work (a bake, an export) on a worker thread, with progress and cancellation, so the
// window never freezes. One piece of work at a time; its end is reported on the thread
// that owns the task (the GUI thread).

#include <QObject>
#include <QPointer>
#include <QString>
#include <atomic>
#include <functional>
#include <memory>

#include "posemls/progress.h"

class QThread;

namespace posemls::ui {

class BackgroundTask : public QObject {
  Q_OBJECT

 public:
  /// The work: runs on the worker thread; reports through the callback (which returns
  /// false once cancelled: throw posemls::Cancelled then); throws to fail.
  using Work = std::function<void(const ProgressCallback& progress)>;
  /// Called on the owner's thread when the work ends: `error` empty on success.
  using Done = std::function<void(const QString& error, bool cancelled)>;

  explicit BackgroundTask(QObject* parent = nullptr);
  /// Cancels the running work and waits for its thread.
  ~BackgroundTask() override;

  /// Starts `work`. Returns false (and does nothing) while other work runs.
  bool start(Work work, Done done);
  /// Asks the running work to stop; its Done hears cancelled = true.
  void cancel();
  bool running() const { return run_ != nullptr; }

 signals:
  /// Progress in [0, 1], at most about a hundred times per run.
  void progressed(double fraction);

 private:
  struct Run {
    std::atomic<bool> cancel{false};
  };
  void finish(const std::shared_ptr<Run>& run, const QString& error, bool cancelled);

  std::shared_ptr<Run> run_;
  Done done_;
  QPointer<QThread> thread_;
};

}  // namespace posemls::ui
