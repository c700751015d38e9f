#pragma once
// An orbit camera: yaw and pitch about a target point at a distance, with the maths a
// viewport needs (view and projection matrices, orbit, pan, zoom towards a point, frame
// a box). Pure Eigen, no GL and no Qt, so it is tested without a window.

#include <Eigen/Core>
#include <optional>
#include <string_view>

#include "posemls/mesh/mesh.h"

namespace posemls::ui {

/// The named views of `posemls --screenshot --view` and the View menu.
enum class ViewPreset {
  Front,         ///< looking at the +Z face (the figure's front) along -Z
  Side,          ///< looking at the +X side along -X
  ThreeQuarter,  ///< 35 degrees round from the front towards +X, a little from above
};

/// The preset named `name` ("front", "side", "three-quarter"); nullopt for any other.
std::optional<ViewPreset> viewPresetFromName(std::string_view name);

/// A Y-up perspective orbit camera. Angles are in radians, lengths in scene units.
/// Yaw 0 looks along -Z (eye on +Z); positive yaw moves the eye towards +X.
/// Pitch is the eye's elevation above the target, kept inside (-89, 89) degrees.
class OrbitCamera {
 public:
  /// Vertical field of view (radians).
  float fovY() const { return fovY_; }
  Eigen::Vector3f target() const { return target_; }
  float distance() const { return distance_; }
  float yaw() const { return yaw_; }
  float pitch() const { return pitch_; }

  /// The eye position: target + distance * (unit vector towards the eye).
  Eigen::Vector3f eye() const;
  /// Unit vectors of the camera frame in world space (right-handed: right x up = -forward).
  Eigen::Vector3f forward() const;
  Eigen::Vector3f right() const;
  Eigen::Vector3f up() const;

  /// World to eye matrix (a rigid motion), OpenGL convention (the eye looks along -Z).
  Eigen::Matrix4f viewMatrix() const;
  /// OpenGL perspective matrix for `aspect` = width / height (> 0), clip depth [-1, 1].
  /// Near and far follow the distance and the scene radius so the scene and its ground
  /// grid (up to kGroundExtent scene radii round it) are never clipped.
  Eigen::Matrix4f projectionMatrix(float aspect) const;
  float nearPlane() const;
  float farPlane() const;

  /// Sets the target and distance directly (distance is clamped to a positive minimum).
  void setTarget(const Eigen::Vector3f& target) { target_ = target; }
  void setDistance(float distance);
  /// Sets the angles; pitch is clamped to (-89, 89) degrees, yaw wrapped to (-pi, pi].
  void setAngles(float yaw, float pitch);

  /// Turns the eye round the target by the given angle increments; the distance is kept.
  void orbit(float deltaYaw, float deltaPitch);
  /// Moves target and eye together within the view plane by a pixel offset, so that a
  /// point at the target's depth follows the cursor. `viewportHeight` in pixels (> 0).
  void pan(float dxPixels, float dyPixels, float viewportHeight);
  /// Multiplies the distance by `factor` (< 1 moves closer) keeping the point under
  /// `ndc` (normalized device coordinates in [-1, 1], y up) on the target's depth plane
  /// fixed on screen; ndc (0, 0) zooms straight at the target.
  void zoom(float factor, const Eigen::Vector2f& ndc, float aspect);

  /// Aims at the box's centre and moves back until the box's bounding sphere fits in
  /// the view for `aspect`, with a margin; angles are kept. Remembers the box's radius
  /// for the clip planes. An empty box (min > max) leaves the camera unchanged.
  void frame(const BoundingBox& box, float aspect);
  /// Sets the angles of `preset` for a character facing `forward` (level, in the working
  /// frame): Front looks at its face, Side at its left (the distance and target are kept;
  /// call frame after).
  void setView(ViewPreset preset, const Eigen::Vector3f& forward = Eigen::Vector3f::UnitZ());

  /// The radius of the scene the clip planes are sized for (set by frame()).
  float sceneRadius() const { return sceneRadius_; }
  void setSceneRadius(float radius);

  /// How far round the scene the ground grid reaches, in scene radii.
  static constexpr float kGroundExtent = 8.0f;

 private:
  Eigen::Vector3f target_ = Eigen::Vector3f::Zero();
  float distance_ = 3.0f;
  float yaw_ = 0.0f;
  float pitch_ = 0.0f;
  float fovY_ = 0.6981317f;  // 40 degrees: a moderate "portrait lens" look
  float sceneRadius_ = 1.0f;
};

}  // namespace posemls::ui
