#pragma once
// The onion skin's posed meshes: the mesh posed by the active clip at a few frames before
// and after the current one, computed when first drawn and kept in a small cache that
// edits empty (the viewport calls invalidate() on pose, rig, clip, option, weight and
// mesh changes; moving to another frame keeps what it can).
//
// What a ghost is made of comes from a GhostSource: the topology to draw and a function
// posing it. Today that is the full mesh and the document's deformer; an interaction
// proxy (a decimated display mesh with its own deformer) plugs in as another source
// through setSource(), and the cache and the drawing stay as they are.

#include <Eigen/Core>
#include <cstddef>
#include <functional>
#include <map>
#include <vector>

#include "posemls/mesh/mesh.h"
#include "posemls/rig/pose.h"

namespace posemls::ui {

/// What ghosts are drawn from: a topology and the positions of its vertices for a pose.
struct GhostSource {
  std::vector<Triangle> triangles;
  std::function<std::vector<Eigen::Vector3f>(const Pose&)> pose;  ///< empty: no ghosts (no deformer yet)
};

/// A ghost's posed positions and their normals (the source's topology).
struct GhostShape {
  std::vector<Eigen::Vector3f> positions;
  std::vector<Eigen::Vector3f> normals;
};

class OnionSkinCache {
 public:
  /// The frames to show round `current`: current - k step and current + k step for k = 1
  /// to `count`, those inside [first, last], before ones first (nearest first), then after.
  static std::vector<double> ghostFrames(double current, int count, int step, double first, double last);

  /// Replaces what ghosts are made of (and empties the cache).
  void setSource(GhostSource source);
  const GhostSource& source() const { return source_; }
  /// Forgets every ghost (an edit changed what the frames look like).
  void invalidate();
  /// The ghost at `frame`: cached, or posed now from `sample(frame)` through the source.
  /// Null when the source cannot pose (no deformer yet).
  const GhostShape* at(double frame, const std::function<Pose(double)>& sample);
  /// The ghost cached at `frame`, or nullptr (not drawn yet, or emptied by an edit).
  const GhostShape* cached(double frame) const;
  /// Drops the ghosts of frames not in `frames` (keeps the cache small).
  void keepOnly(const std::vector<double>& frames);

  std::size_t size() const { return cache_.size(); }
  /// How many ghosts were posed since construction (each cache miss).
  int posedCount() const { return posed_; }

 private:
  GhostSource source_;
  std::map<double, GhostShape> cache_;
  int posed_ = 0;
};

}  // namespace posemls::ui
