#pragma once
// The graph editor's curves, without a window: the selected handles' channels as curves of
// one number over frames (location x/y/z, rotation as Euler angles in degrees in a chosen
// order, scale along/across), their keys and Bezier handles, and the edits a drag makes
// (a key moved, a handle's slope set), computed with core on a copy of the clip.
//
// Rotation keys. Core interpolates rotations as a quaternion spline (no gimbal lock, the
// short way) whose handles are angular velocities. The editor shows the spline sampled as
// continuous angles (anglesFromRotation near the previous sample) and a key's handles as
// the angle curves' slopes at the key: the angular velocity mapped through the Jacobian of
// the angles. Dragging an angle key sets that angle and converts the three back to a
// quaternion; dragging an angle handle sets that angle's slope, keeps the other two, and
// converts back to the angular velocity that gives them. So what the animator drags is
// exactly the slope the curve leaves the key with, and the in-between stays the rotation
// spline (which never flips, unlike three independent angle curves).

#include <Eigen/Core>
#include <optional>
#include <string>
#include <vector>

#include "posemls/animation/animation.h"
#include "posemls/rig/rotation_angles.h"

namespace posemls::ui {

/// One key of a curve, in display units (degrees for rotations).
struct GraphKey {
  KeyId id;  ///< the core key (a rotation key is shared by three curves)
  double frame = 0.0;
  double value = 0.0;
  double slopeIn = 0.0;  ///< display units per frame
  double slopeOut = 0.0;
  double spanIn = 1.0;   ///< frames from the key to its in handle (a third of the interval)
  double spanOut = 1.0;  ///< frames to its out handle
  KeyHandleType handles = KeyHandleType::AutoClamped;
  Interpolation interpolation = Interpolation::Bezier;

  /// The in (side < 0) or out (side > 0) handle's point (frame, value).
  Eigen::Vector2d handlePoint(int side) const;
};

/// One channel component of one handle's track over frames.
struct GraphCurve {
  std::string handle;
  Channel channel = Channel::Translation;
  int component = 0;                     ///< x/y/z; along/across for scale
  std::vector<Eigen::Vector2d> samples;  ///< (frame, value) from the first key to the last
  std::vector<GraphKey> keys;

  /// "arm: location X", "arm: rotation Z (deg)", "arm: scale across".
  std::string label() const;
};

/// What a point of the graph is: a key of a curve, or one of its handles.
struct GraphPoint {
  KeyId key;
  int component = 0;
  int side = 0;  ///< 0 the key, -1 its in handle, +1 its out handle

  friend bool operator==(const GraphPoint&, const GraphPoint&) = default;
  /// Whether this point is on `curve`.
  bool on(const GraphCurve& curve) const;
};

/// Which channels are shown.
struct GraphChannels {
  bool location = true, rotation = true, scale = true;
  bool contains(Channel channel) const;
};

/// The curves of the tracks named in `handles` (every track when empty), in track, channel,
/// component order; rotations as angles in `order`.
std::vector<GraphCurve> buildGraphCurves(const Clip& clip, const std::vector<std::string>& handles, RotationOrder order,
                                         GraphChannels channels = {});

/// The curve and key index of `point` in `curves`, or nullopt.
std::optional<std::pair<std::size_t, std::size_t>> findGraphKey(const std::vector<GraphCurve>& curves, const GraphPoint& point);

/// The clip with the selected keys (`keys`: points with side 0) moved by `frameOffset`
/// frames and their values by `valueOffset` display units (rotation keys: each selected
/// angle, then back to a quaternion). Throws ProjectError as core's edits do.
Clip withKeysMoved(const Clip& clip, const std::vector<GraphCurve>& curves, const std::vector<GraphPoint>& keys,
                   double frameOffset, double valueOffset, RotationOrder order);

/// The clip with the handle `handle` (side -1 or +1) of its key set to `slope` display
/// units per frame (the other side follows unless the key is Free). Returns nullopt when a
/// rotation's angles are degenerate there (gimbal lock: no angular velocity gives it).
std::optional<Clip> withHandleSlope(const Clip& clip, const std::vector<GraphCurve>& curves, const GraphPoint& handle,
                                    double slope, RotationOrder order);

/// The frame and value range of the curves ((min frame, min value), (max frame, max
/// value)); of only the given points when `only` is non-empty (keys and their handles).
/// nullopt when there is nothing.
std::optional<std::pair<Eigen::Vector2d, Eigen::Vector2d>> graphBounds(const std::vector<GraphCurve>& curves,
                                                                       const std::vector<GraphPoint>& only = {});

}  // namespace posemls::ui
