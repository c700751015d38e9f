#pragma once
// Builds a Deformer (its MLS weights, the expensive part) on a worker thread, with
// progress and cancellation: a BackgroundTask whose latest request wins. Starting a new
// build abandons the running one; only the latest build's result is delivered, on the
// thread that owns the job. The worker also deforms the pose shown when the build began
// (and its normals), so that the arrival at a million vertices costs the GUI thread no
// deformation when the pose has not changed meanwhile (issue 15: the 20-70 ms stall).

#include <QObject>
#include <QString>
#include <functional>
#include <memory>
#include <optional>
#include <vector>

#include "posemls/mesh/vertex_normals.h"
#include "posemls/mls/deformer.h"
#include "posemls/rig/pose.h"
#include "posemls/rig/rig.h"

namespace posemls::ui {

class BackgroundTask;

/// The pose to deform as soon as the weights are built (through the pose path:
/// deformPose), and the normals' index to use.
struct FirstFrameRequest {
  std::optional<Rig> rig;                            ///< nullopt: nothing to deform
  Pose solved;                                       ///< a solved pose of `rig`
  std::vector<Eigen::Affine3f> globals;              ///< globalTransforms(rig, solved): what the frame shows
  std::shared_ptr<const VertexNormals> normalIndex;  ///< the rest mesh's
};

/// A finished build: the deformer and, if requested, the first frame it deformed.
struct BuiltDeformer {
  std::shared_ptr<Deformer> deformer;
  std::vector<Eigen::Affine3f> globals;  ///< the handles' transforms `positions` show (empty: none deformed)
  std::vector<Eigen::Vector3f> positions, normals;
  double deformMs = 0, normalsMs = 0;
};

class WeightsJob : public QObject {
  Q_OBJECT

 public:
  /// Receives the finished build of the latest request.
  using ReadyHandler = std::function<void(BuiltDeformer built)>;
  /// Receives the failure of the latest build (core's message; "cancelled" when cancelled).
  using FailedHandler = std::function<void(const QString& message, bool cancelled)>;

  explicit WeightsJob(ReadyHandler ready, FailedHandler failed, QObject* parent = nullptr);

  /// Starts building a Deformer over copies of the inputs, then deforming `first`; a
  /// running build is abandoned and its result dropped.
  void start(Mesh rest, std::vector<Handle> handles, DeformOptions options, FirstFrameRequest first = {});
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
