#pragma once
// What the view shows of the document's scene: the posed positions and normals of the
// rest mesh, the handles' global transforms as drawn, and while the user interacts (a
// drag, a modal transform, playback) the display proxy instead of every vertex. The
// document says what to show (show(): the rig, its solved pose, the deformer); this
// object deforms through core's pose path (deformPose), keeps the last scene shown, and
// deforms the full mesh on first use after the proxy was shown, so that positions() is
// always the full mesh and nothing saved or exported ever sees the proxy.

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <QObject>
#include <QString>
#include <memory>
#include <optional>
#include <vector>

#include "posemls/mesh/mesh.h"
#include "posemls/mesh/vertex_normals.h"
#include "posemls/mls/deformer.h"
#include "posemls/rig/pose.h"
#include "posemls/rig/rig.h"

namespace posemls::ui {

class DisplayProxy;
struct BuiltDeformer;
struct DisplayBuffers;

class DisplayState : public QObject {
  Q_OBJECT

 public:
  explicit DisplayState(QObject* parent = nullptr);
  ~DisplayState() override;

  /// The rest mesh is `rest` (kept by the caller, alive as long as it is shown): normals'
  /// index and proxy anew. `display` holds its buffers when made already (by the reader).
  void setRestMesh(const Mesh& rest, DisplayBuffers display);

  /// Shows `rig` at rest (editing the rig, no rig or no pose): identity globals.
  void showRest(const Rig& rig);
  /// Shows `rig` posed by `solved` (IK solved), deformed by `deformer`; without one the
  /// positions stay as they are until the weights arrive. A failed deformation shows the
  /// rest mesh and emits failed().
  void showPose(const Rig& rig, const Pose& solved, std::shared_ptr<Deformer> deformer);
  /// Shows the first frame the weights' worker deformed when it is `rig` posed by `solved`
  /// (false otherwise, or while interacting: the caller shows the pose anew).
  bool showPrecomputed(const Rig& rig, const Pose& solved, std::shared_ptr<Deformer> deformer, BuiltDeformer& built);
  /// Replaces the displayed positions (same count as the rest mesh), recomputes the
  /// normals and emits positionsChanged(). Throws posemls::Error if the count differs.
  void setDisplayedPositions(const std::vector<Eigen::Vector3f>& positions);

  /// The posed positions of every rest vertex and their unit normals (#V each): always
  /// the full mesh (deformed on first use after the proxy was shown).
  const std::vector<Eigen::Vector3f>& positions() const;
  const std::vector<Eigen::Vector3f>& normals() const;
  /// Global transforms of the handles as drawn: the pose's, or identities at rest.
  const std::vector<Eigen::Affine3f>& globals() const { return globals_; }
  /// The positions of the proxy (`proxy`, when it is built) or of the full mesh posed by
  /// the solved `pose` of `rig` through the deformer last shown, for the onion skin's
  /// ghosts; the rest positions without one.
  std::vector<Eigen::Vector3f> posedPositions(const Rig& rig, const Pose& pose, bool proxy) const;
  /// The rest mesh's vertex-to-triangle index (the weights' worker computes normals with it).
  const std::shared_ptr<const VertexNormals>& normalIndex() const { return normalIndex_; }

  /// A drag, a modal transform or playback starts (calls nest); until the matching
  /// endInteraction() the view may draw the display proxy instead of the full mesh.
  void beginInteraction();
  /// The interaction ended: the full mesh is deformed and shown again.
  void endInteraction();
  bool interacting() const { return interactions_ > 0; }
  /// True while the view should draw displayProxy() rather than the full mesh.
  bool showingProxy() const { return showingProxy_; }
  const DisplayProxy& displayProxy() const { return *proxy_; }
  /// The proxy size (DisplayProxy::setTargetSetting: -1 automatic, 0 off); rebuilds it.
  void setProxySetting(int vertices);
  int proxySetting() const;

  /// What the last display update cost (for the status bar and the pipeline benchmark).
  struct UpdateTimings {
    double deformMs = 0.0;     ///< the MLS deformation (0 at rest)
    double normalsMs = 0.0;    ///< the vertex normals
    std::size_t vertices = 0;  ///< how many vertices were updated (the proxy's, or all)
  };
  const UpdateTimings& lastUpdateTimings() const { return timings_; }

 signals:
  /// The displayed positions moved; the topology is the same.
  void positionsChanged();
  /// The mesh was deformed, taking `milliseconds`.
  void deformed(double milliseconds);
  /// A deformation failed (core's message); the rest mesh is shown.
  void failed(const QString& message);

 private:
  /// The scene last shown: what an interaction's end, a new proxy and positions() deform.
  struct Shown {
    Rig rig;
    std::optional<Pose> solved;          ///< nullopt: at rest
    std::shared_ptr<Deformer> deformer;  ///< null: the weights are on their way
  };
  void render();
  bool renderProxy();
  void ensureFullPositions() const;

  const Mesh* rest_ = nullptr;
  Shown shown_;
  mutable std::vector<Eigen::Vector3f> positions_;  // mutable: deformed on first use after the proxy was shown
  mutable std::vector<Eigen::Vector3f> normals_;
  mutable bool fullStale_ = false;  ///< positions_ lag the pose (the proxy was shown)
  /// the rest mesh's vertex-to-triangle index, for parallel normals (shared with the weights' worker)
  std::shared_ptr<const VertexNormals> normalIndex_ = std::make_shared<const VertexNormals>();
  DisplayProxy* proxy_;
  int interactions_ = 0;
  bool showingProxy_ = false;
  UpdateTimings timings_;
  std::vector<Eigen::Affine3f> globals_;
};

}  // namespace posemls::ui
