// The up-axis guess: one pass for the bounding box of the face centroids, one for the
// area in the bottom and top slices along each axis.

#include "posemls/mesh/mesh_up_axis.h"

#include <Eigen/Geometry>
#include <algorithm>
#include <cctype>
#include <cmath>

namespace posemls {

const char* upAxisName(UpAxis axis) {
  static const char* const names[] = {"+x", "-x", "+y", "-y", "+z", "-z"};
  return names[static_cast<int>(axis)];
}

std::optional<UpAxis> parseUpAxis(const std::string& text) {
  std::string t;
  for (char c : text) t.push_back(static_cast<char>(std::tolower(static_cast<unsigned char>(c))));
  if (t.size() == 1) t = "+" + t;
  for (int i = 0; i < 6; ++i)
    if (t == upAxisName(static_cast<UpAxis>(i))) return static_cast<UpAxis>(i);
  return std::nullopt;
}

Eigen::Vector3f upVector(UpAxis axis) {
  const int i = static_cast<int>(axis);
  Eigen::Vector3f v = Eigen::Vector3f::Zero();
  v[i / 2] = i % 2 == 0 ? 1.0f : -1.0f;
  return v;
}

Eigen::Matrix3f rotationToYUp(UpAxis axis) {
  const float quarter = static_cast<float>(M_PI / 2);
  switch (axis) {
    case UpAxis::PosY: return Eigen::Matrix3f::Identity();
    case UpAxis::NegY: return Eigen::AngleAxisf(2 * quarter, Eigen::Vector3f::UnitX()).toRotationMatrix();
    case UpAxis::PosZ: return Eigen::AngleAxisf(-quarter, Eigen::Vector3f::UnitX()).toRotationMatrix();
    case UpAxis::NegZ: return Eigen::AngleAxisf(quarter, Eigen::Vector3f::UnitX()).toRotationMatrix();
    case UpAxis::PosX: return Eigen::AngleAxisf(quarter, Eigen::Vector3f::UnitZ()).toRotationMatrix();
    case UpAxis::NegX: return Eigen::AngleAxisf(-quarter, Eigen::Vector3f::UnitZ()).toRotationMatrix();
  }
  return Eigen::Matrix3f::Identity();
}

UpAxisGuess detectUpAxis(const Mesh& mesh) {
  UpAxisGuess guess;
  const std::size_t n = mesh.positions.size();
  Eigen::Vector3d lo = Eigen::Vector3d::Constant(INFINITY), hi = Eigen::Vector3d::Constant(-INFINITY);
  for (const Triangle& t : mesh.triangles) {
    if (t[0] >= n || t[1] >= n || t[2] >= n) continue;
    const Eigen::Vector3d c = (mesh.positions[t[0]] + mesh.positions[t[1]] + mesh.positions[t[2]]).cast<double>() / 3.0;
    if (!c.allFinite()) continue;
    lo = lo.cwiseMin(c);
    hi = hi.cwiseMax(c);
  }
  if (!(lo.x() <= hi.x())) return guess;
  const Eigen::Vector3d slice = 0.03 * (hi - lo);
  // Per direction (UpAxis order): area in its bottom slice, and the part of it facing along the axis.
  std::array<double, 6> inSlice{}, facing{};
  double total = 0.0;
  for (const Triangle& t : mesh.triangles) {
    if (t[0] >= n || t[1] >= n || t[2] >= n) continue;
    const Eigen::Vector3d a = mesh.positions[t[0]].cast<double>(), b = mesh.positions[t[1]].cast<double>(),
                          c = mesh.positions[t[2]].cast<double>();
    const Eigen::Vector3d cross = (b - a).cross(c - a);
    const double area = 0.5 * cross.norm();
    if (!(area > 0.0) || !std::isfinite(area)) continue;
    total += area;
    const Eigen::Vector3d centroid = (a + b + c) / 3.0;
    for (int axis = 0; axis < 3; ++axis) {
      const bool flat = std::abs(cross[axis]) > 0.8 * 2.0 * area;  // winding does not matter
      if (centroid[axis] - lo[axis] <= slice[axis]) inSlice[2 * axis] += area, facing[2 * axis] += flat ? area : 0.0;
      if (hi[axis] - centroid[axis] <= slice[axis]) inSlice[2 * axis + 1] += area, facing[2 * axis + 1] += flat ? area : 0.0;
    }
  }
  if (!(total > 0.0)) return guess;
  for (int i = 0; i < 6; ++i) {
    // A direction whose extent is nil (a flat sheet lying in that plane) has no bottom.
    guess.scores[i] = hi[i / 2] - lo[i / 2] > 0.0 ? static_cast<float>((facing[i] + 0.5 * inSlice[i]) / total) : 0.0f;
  }
  const int y = static_cast<int>(UpAxis::PosY);
  int best = y;
  for (int i = 0; i < 6; ++i)
    if (guess.scores[i] > 1.1f * guess.scores[y] && guess.scores[i] > guess.scores[best]) best = i;
  float runnerUp = 0.0f;
  for (int i = 0; i < 6; ++i)
    if (i != best) runnerUp = std::max(runnerUp, guess.scores[i]);
  guess.axis = static_cast<UpAxis>(best);
  guess.confidence = guess.scores[best] > 0.0f ? std::max(0.0f, (guess.scores[best] - runnerUp) / guess.scores[best]) : 0.0f;
  return guess;
}

}  // namespace posemls
