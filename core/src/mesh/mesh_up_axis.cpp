// The up-axis guess: one pass for the bounding box of the face centroids, one for the
// area in the bottom and top slices along each axis (both shared among the threads).

#include "posemls/mesh/mesh_up_axis.h"
#include "posemls/base/enum_names.h"

#include <omp.h>
#include <Eigen/Geometry>
#include <algorithm>
#include <cctype>
#include <cmath>
#include <vector>

namespace posemls {

namespace {
constexpr EnumName<UpAxis> kUpAxisNames[] = {{UpAxis::PosX, "+x"}, {UpAxis::NegX, "-x"}, {UpAxis::PosY, "+y"},
                                             {UpAxis::NegY, "-y"}, {UpAxis::PosZ, "+z"}, {UpAxis::NegZ, "-z"}};
}  // namespace

const char* upAxisName(UpAxis axis) { return enumName(kUpAxisNames, axis); }

std::optional<UpAxis> parseUpAxis(const std::string& text) {
  std::string t;
  for (char c : text) t.push_back(static_cast<char>(std::tolower(static_cast<unsigned char>(c))));
  if (t.size() == 1) t = "+" + t;  // "y" is "+y"
  return enumFromName(kUpAxisNames, t);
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

namespace {

/// The bounding box of the face centroids (faces with a bad index or a non-finite corner skipped).
Eigen::AlignedBox3d centroidBox(const Mesh& mesh) {
  const std::size_t n = mesh.positions.size();
  const std::int64_t faces = std::int64_t(mesh.triangles.size());
  std::vector<Eigen::AlignedBox3d> perThread(static_cast<std::size_t>(omp_get_max_threads()));
#pragma omp parallel if (faces > 100000)
  {
    Eigen::AlignedBox3d box;  // local: the per-thread slots share cache lines
#pragma omp for schedule(static) nowait
    for (std::int64_t f = 0; f < faces; ++f) {
      const Triangle& t = mesh.triangles[std::size_t(f)];
      if (t[0] >= n || t[1] >= n || t[2] >= n) continue;
      const Eigen::Vector3d c = (mesh.positions[t[0]] + mesh.positions[t[1]] + mesh.positions[t[2]]).cast<double>() / 3.0;
      if (c.allFinite()) box.extend(c);
    }
    perThread[std::size_t(omp_get_thread_num())] = box;
  }
  Eigen::AlignedBox3d box;
  for (const auto& b : perThread) box.extend(b);
  return box;
}

/// Per direction (UpAxis order): the area in its bottom slice, and the part of it facing along the axis.
struct SliceAreas {
  std::array<double, 6> inSlice{}, facing{};
  double total = 0.0;
};

SliceAreas sliceAreas(const Mesh& mesh, const Eigen::AlignedBox3d& box) {
  const std::size_t n = mesh.positions.size();
  const std::int64_t faces = std::int64_t(mesh.triangles.size());
  const Eigen::Vector3d lo = box.min(), hi = box.max(), slice = 0.03 * (hi - lo);
  // Per thread, summed in thread order: the same scores every run.
  std::vector<SliceAreas> perThread(static_cast<std::size_t>(omp_get_max_threads()));
#pragma omp parallel if (faces > 100000)
  {
    SliceAreas sums;  // local: the per-thread slots share cache lines
#pragma omp for schedule(static) nowait
    for (std::int64_t f = 0; f < faces; ++f) {
      const Triangle& t = mesh.triangles[std::size_t(f)];
      if (t[0] >= n || t[1] >= n || t[2] >= n) continue;
      const Eigen::Vector3d a = mesh.positions[t[0]].cast<double>(), b = mesh.positions[t[1]].cast<double>(),
                            c = mesh.positions[t[2]].cast<double>();
      const Eigen::Vector3d cross = (b - a).cross(c - a);
      const double area = 0.5 * cross.norm();
      if (!(area > 0.0) || !std::isfinite(area)) continue;
      sums.total += area;
      const Eigen::Vector3d centroid = (a + b + c) / 3.0;
      for (int axis = 0; axis < 3; ++axis) {
        const double facing = std::abs(cross[axis]) > 0.8 * 2.0 * area ? area : 0.0;  // winding does not matter
        if (centroid[axis] - lo[axis] <= slice[axis]) sums.inSlice[2 * axis] += area, sums.facing[2 * axis] += facing;
        if (hi[axis] - centroid[axis] <= slice[axis]) sums.inSlice[2 * axis + 1] += area, sums.facing[2 * axis + 1] += facing;
      }
    }
    perThread[std::size_t(omp_get_thread_num())] = sums;
  }
  SliceAreas sums;
  for (const SliceAreas& s : perThread) {
    sums.total += s.total;
    for (int i = 0; i < 6; ++i) sums.inSlice[i] += s.inSlice[i], sums.facing[i] += s.facing[i];
  }
  return sums;
}

}  // namespace

UpAxisGuess flatSideUpAxis(const Mesh& mesh) {
  UpAxisGuess guess;
  const Eigen::AlignedBox3d box = centroidBox(mesh);
  if (box.isEmpty()) return guess;
  const Eigen::Vector3d lo = box.min(), hi = box.max();
  const SliceAreas sums = sliceAreas(mesh, box);
  const auto& inSlice = sums.inSlice;
  const auto& facing = sums.facing;
  const double total = sums.total;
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
