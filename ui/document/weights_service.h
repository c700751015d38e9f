#pragma once
// The document's weights: the Deformer of the current rest mesh, rig and weight options,
// rebuilt on a worker (WeightsJob) when an edit changes what the weights depend on. Core
// decides whether cached weights still hold (Deformer::weightsHoldFor: the handles'
// shapes and falloffs, the weight options); an edit that keeps them (a rename, an IK
// chain, the transform mode, a colour) only updates the per-frame settings in place.

#include <QObject>
#include <QString>
#include <memory>
#include <vector>

#include "document/weights_job.h"
#include "posemls/mesh/mesh.h"
#include "posemls/mls/deformer.h"
#include "posemls/rig/rig.h"

namespace posemls::ui {

class WeightsService : public QObject {
  Q_OBJECT

 public:
  explicit WeightsService(QObject* parent = nullptr);

  /// The deformer, when its weights hold for what update() was last given; else nullptr
  /// (an empty rig, or new weights still being computed).
  const Deformer* current() const { return current_ ? deformer_.get() : nullptr; }
  /// The same deformer, shared (the display proxy gathers its own weights from it).
  const std::shared_ptr<Deformer>& shared() const { return deformer_; }

  /// The weights of `rest`, `rig` and `options` are wanted: a deformer whose weights hold
  /// takes the options' per-frame settings and is current at once; otherwise a build
  /// starts on the worker (unless one for the same inputs runs) and `first` is deformed
  /// there when it ends. An empty rig wants none.
  void update(const Mesh& rest, const Rig& rig, const DeformOptions& options, FirstFrameRequest first = {});
  /// The deformer is current when its weights hold for `rig` and `options`, without
  /// starting a build (a joint drag's preview: the weights follow when it is committed).
  void refresh(const Rig& rig, const DeformOptions& options);
  /// Whether update() would keep the current deformer for `rig` and `options`.
  bool holdsFor(const Rig& rig, const DeformOptions& options) const;
  /// Takes a deformer built elsewhere (by the scene's reader), for `rig` and `options`.
  void install(std::shared_ptr<Deformer> deformer, const Rig& rig, const DeformOptions& options);
  /// Forgets the deformer (the rest mesh changed) and stops any build.
  void clear();

  /// Whether a build whose result is still wanted runs on the worker.
  bool computing() const;
  /// Stops the build; the mesh keeps its shape until the next change.
  void cancel();
  /// Handle `handle`'s normalised weight per vertex (#V, in [0, 1]), or empty without
  /// current weights.
  std::vector<float> influence(int handle) const;

 signals:
  void started();
  void progress(double fraction);
  /// A build ended: `ok` false when it failed or was cancelled (`message` says which).
  void finished(bool ok, const QString& message);
  /// A new deformer is current; `built` carries the first frame the worker deformed.
  void ready(BuiltDeformer& built);

 private:
  void accept(BuiltDeformer built);
  void failed(const QString& message, bool cancelled);

  std::shared_ptr<Deformer> deformer_;
  bool current_ = false;
  bool requested_ = false;                ///< a build for `requestedHandles_` runs
  std::vector<Handle> requestedHandles_;  ///< what the running build computes
  WeightOptions requestedOptions_;
  DeformOptions frameOptions_;  ///< the last update's per-frame settings
  WeightsJob* job_;
};

}  // namespace posemls::ui
