#pragma once
// Between the screen and the scene: the ray under a pixel, a point's pixel, and the size
// of a pixel at a depth. Widget pixels have y down, the origin top-left. Pure Eigen.

#include <Eigen/Core>
#include <optional>

#include "viewport/camera.h"

namespace posemls::ui {

/// A ray origin + t * direction, direction unit length.
struct Ray {
  Eigen::Vector3f origin = Eigen::Vector3f::Zero();
  Eigen::Vector3f direction = -Eigen::Vector3f::UnitZ();

  Eigen::Vector3f at(float t) const { return origin + t * direction; }
};

/// The ray from the eye through widget pixel `pixel` of a `viewport`-sized view (both > 0).
Ray viewRay(const OrbitCamera& camera, const Eigen::Vector2f& pixel, const Eigen::Vector2f& viewport);

/// Where `point` appears, in widget pixels; nullopt when it is behind the eye.
std::optional<Eigen::Vector2f> projectToPixel(const OrbitCamera& camera, const Eigen::Vector3f& point,
                                              const Eigen::Vector2f& viewport);

/// The world length one pixel covers at `point`'s depth in a view `viewportHeight` high.
float worldPerPixel(const OrbitCamera& camera, const Eigen::Vector3f& point, float viewportHeight);

}  // namespace posemls::ui
