#pragma once
// The display proxy: while the user interacts (a gizmo drag, a modal G/R/S, playback) the
// view deforms and draws a decimated stand-in of the mesh instead of every vertex. Its
// vertices are a subset of the rest vertices (OpenMesh's Decimater collapses half-edges,
// see posemls/mesh/decimate.h), so the deformer evaluates exactly those vertices with
// their own weights: the proxy's points lie on the full result. Built on a worker thread
// after the mesh changes; nothing but the view ever reads it (files, exports and
// screenshots use the full mesh).

#include <QObject>
#include <memory>
#include <vector>

#include "posemls/mesh/decimate.h"
#include "posemls/mesh/vertex_normals.h"
#include "posemls/mls/deformer.h"
#include "posemls/rig/pose.h"

namespace posemls::ui {

class BackgroundTask;

class DisplayProxy : public QObject {
  Q_OBJECT

 public:
  /// Meshes above this many vertices get a proxy when the size is automatic: on a GPU,
  /// and on a software renderer, which draws a 43k-58k mesh in about 40 ms
  /// (posemls_bench_window: playback 23 fps on a 30 fps clip with the full mesh).
  static constexpr int kAutoAboveVertices = 200000;
  static constexpr int kAutoAboveSoftwareVertices = 30000;
  /// The automatic proxy size, in vertices: on a GPU, and on a software renderer (Mesa's
  /// llvmpipe), where drawing is most of a drag's frame (posemls_bench_window, 692k
  /// vertices: p95 latency 81 ms with 30,000, 51-62 ms with 8,000-15,000).
  static constexpr int kAutoTargetVertices = 30000;
  static constexpr int kAutoTargetSoftwareVertices = 10000;
  /// Whether the views draw on a software renderer (set once at start, before any proxy
  /// is built: app/gui/main.cpp); chooses the automatic size above.
  static void setSoftwareRenderer(bool software);
  /// The automatic size and threshold for the renderer set.
  static int autoTargetVertices();
  static int autoAboveVertices();

  explicit DisplayProxy(QObject* parent = nullptr);
  ~DisplayProxy() override;

  /// The proxy size in vertices: -1 automatic (autoTargetVertices() above
  /// autoAboveVertices(), else none), 0 never, otherwise that many (meshes up to twice it
  /// get none). Takes effect at the next rebuild().
  int targetSetting() const { return setting_; }
  void setTargetSetting(int vertices);
  /// The size the setting gives a mesh of `vertexCount` vertices (0: no proxy).
  static std::size_t targetFor(int setting, std::size_t vertexCount);

  /// Starts building the proxy of `rest` (abandoning any older build); none if the setting
  /// gives it none. The worker keeps `rest` alive: the caller may replace its own mesh.
  void rebuild(std::shared_ptr<const Mesh> rest);
  /// True once the proxy of the current mesh is built.
  bool ready() const { return proxy_ != nullptr; }
  bool building() const;
  const DecimatedMesh& mesh() const { return *proxy_; }
  /// The proxy's deformer from `full` (its vertices' weights, gathered once per deformer;
  /// full's per-frame settings).
  const Deformer& deformerFor(const std::shared_ptr<Deformer>& full);
  /// Deforms the proxy by the solved pose of `rig` through `full` (core's deformPose), then
  /// its normals; returns the normals' share of the time in milliseconds.
  double deform(const std::shared_ptr<Deformer>& full, const Rig& rig, const Pose& solved);
  /// At rest (no deformer, or while the rig is edited).
  void showRest();
  const std::vector<Eigen::Vector3f>& positions() const { return positions_; }
  const std::vector<Eigen::Vector3f>& normals() const { return normals_; }
  /// Bumped on every new proxy mesh, so a view knows to upload its topology again.
  int generation() const { return generation_; }

 signals:
  /// A new proxy is ready (or the old one was dropped).
  void changed();

 private:
  int setting_ = -1;
  std::shared_ptr<const DecimatedMesh> proxy_;
  VertexNormals normalIndex_;
  std::unique_ptr<Deformer> deformer_;
  std::weak_ptr<Deformer> deformerSource_;
  std::vector<Eigen::Vector3f> positions_;
  std::vector<Eigen::Vector3f> normals_;
  int generation_ = 0;
  BackgroundTask* task_;
};

}  // namespace posemls::ui
