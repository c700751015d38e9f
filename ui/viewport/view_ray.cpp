#include "viewport/view_ray.h"

#include <algorithm>
#include <cmath>

namespace posemls::ui {

Ray viewRay(const OrbitCamera& camera, const Eigen::Vector2f& pixel, const Eigen::Vector2f& viewport) {
  const float aspect = viewport.x() / std::max(viewport.y(), 1.0f);
  const float ndcX = 2.0f * pixel.x() / std::max(viewport.x(), 1.0f) - 1.0f;
  const float ndcY = 1.0f - 2.0f * pixel.y() / std::max(viewport.y(), 1.0f);
  const float tanHalf = std::tan(0.5f * camera.fovY());
  const Eigen::Vector3f direction =
      (camera.forward() + ndcX * tanHalf * aspect * camera.right() + ndcY * tanHalf * camera.up()).normalized();
  return {camera.eye(), direction};
}

std::optional<Eigen::Vector2f> projectToPixel(const OrbitCamera& camera, const Eigen::Vector3f& point,
                                              const Eigen::Vector2f& viewport) {
  const Eigen::Vector3f d = point - camera.eye();
  const float depth = d.dot(camera.forward());
  if (depth <= 1e-6f) return std::nullopt;
  const float aspect = viewport.x() / std::max(viewport.y(), 1.0f);
  const float tanHalf = std::tan(0.5f * camera.fovY());
  const float ndcX = d.dot(camera.right()) / (depth * tanHalf * aspect);
  const float ndcY = d.dot(camera.up()) / (depth * tanHalf);
  return Eigen::Vector2f(0.5f * (ndcX + 1.0f) * viewport.x(), 0.5f * (1.0f - ndcY) * viewport.y());
}

float worldPerPixel(const OrbitCamera& camera, const Eigen::Vector3f& point, float viewportHeight) {
  const float depth = std::max((point - camera.eye()).dot(camera.forward()), camera.nearPlane());
  return 2.0f * depth * std::tan(0.5f * camera.fovY()) / std::max(viewportHeight, 1.0f);
}

}  // namespace posemls::ui
