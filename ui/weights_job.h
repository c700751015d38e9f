#pragma once
// Builds a Deformer (its MLS weights, the expensive part) on a worker thread, with
// progress and cancellation. Starting a new build cancels the running one; only the
// latest build's result is delivered, on the thread that owns the job.

#include <QObject>
#include <QPointer>
#include <QString>
#include <atomic>
#include <functional>
#include <memory>
#include <vector>

#include "posemls/deformer.h"

class QThread;

namespace posemls::ui {

class WeightsJob : public QObject {
  Q_OBJECT

 public:
  /// Receives the finished deformer of the latest build.
  using ReadyHandler = std::function<void(std::shared_ptr<Deformer> deformer)>;
  /// Receives the failure of the latest build (core's message; "cancelled" when cancelled).
  using FailedHandler = std::function<void(const QString& message, bool cancelled)>;

  explicit WeightsJob(ReadyHandler ready, FailedHandler failed, QObject* parent = nullptr);
  /// Cancels the running build and waits for every worker to stop.
  ~WeightsJob() override;

  /// Starts building a Deformer over copies of the inputs; a running build is cancelled
  /// and its result dropped.
  void start(Mesh rest, Rig rig, DeformOptions options);
  /// Cancels the running build (the failed handler hears "cancelled").
  void cancel();
  /// Whether a build whose result is still wanted is running.
  bool running() const { return current_ != nullptr; }

 signals:
  /// The latest build's progress in [0, 1] (at most about a hundred per build).
  void progress(double fraction);

 private:
  struct Run {
    std::atomic<bool> cancel{false};
  };
  void finish(const std::shared_ptr<Run>& run, std::shared_ptr<Deformer> deformer, const QString& error, bool cancelled);

  ReadyHandler ready_;
  FailedHandler failed_;
  std::shared_ptr<Run> current_;
  std::vector<QPointer<QThread>> threads_;
};

}  // namespace posemls::ui
