#pragma once
// Builds a Deformer (its MLS weights, the expensive part) on a worker thread, with
// progress and cancellation: a BackgroundTask whose latest request wins. Starting a new
// build abandons the running one; only the latest build's result is delivered, on the
// thread that owns the job.

#include <QObject>
#include <QString>
#include <functional>
#include <memory>

#include "posemls/mls/deformer.h"

namespace posemls::ui {

class BackgroundTask;

class WeightsJob : public QObject {
  Q_OBJECT

 public:
  /// Receives the finished deformer of the latest build.
  using ReadyHandler = std::function<void(std::shared_ptr<Deformer> deformer)>;
  /// Receives the failure of the latest build (core's message; "cancelled" when cancelled).
  using FailedHandler = std::function<void(const QString& message, bool cancelled)>;

  explicit WeightsJob(ReadyHandler ready, FailedHandler failed, QObject* parent = nullptr);

  /// Starts building a Deformer over copies of the inputs; a running build is abandoned
  /// and its result dropped.
  void start(Mesh rest, Rig rig, DeformOptions options);
  /// Cancels the running build (the failed handler hears "cancelled" at once).
  void cancel();
  /// Whether a build whose result is still wanted is running.
  bool running() const;

 signals:
  /// The latest build's progress in [0, 1] (at most about a hundred per build).
  void progress(double fraction);

 private:
  ReadyHandler ready_;
  FailedHandler failed_;
  BackgroundTask* task_;
};

}  // namespace posemls::ui
