#include "flip_analysis.h"

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>

#include "posemls/mls/rigidity_report.h"

namespace posemls::bench {

namespace {

Eigen::Vector3f areaNormal(const std::vector<Eigen::Vector3f>& p, const Triangle& t) {
  return (p[t[1]] - p[t[0]]).cross(p[t[2]] - p[t[0]]);
}

// The rotation taking the triangle's rest frame (first edge, normal) to its posed one.
double ownRotationDegrees(const Mesh& rest, const std::vector<Eigen::Vector3f>& deformed, const Triangle& t) {
  auto frame = [&](const std::vector<Eigen::Vector3f>& p) {
    Eigen::Matrix3f f;
    f.col(0) = (p[t[1]] - p[t[0]]).normalized();
    f.col(2) = areaNormal(p, t).normalized();
    f.col(1) = f.col(2).cross(f.col(0));
    return f;
  };
  const Eigen::Matrix3f turn = frame(deformed) * frame(rest.positions).transpose();
  return Eigen::AngleAxisd(turn.cast<double>()).angle() * 180.0 / M_PI;
}

}  // namespace

FlipAnalysis analyseFlips(const Mesh& rest, const std::vector<Eigen::Vector3f>& deformed, const Rig& rig, const Pose& pose,
                          const HandleWeights& weights) {
  const std::size_t n = rest.positions.size();
  std::vector<int> owner(n, 0);
  std::vector<float> largest(n, -1.0f);
  for (std::size_t h = 0; h < weights.handleCount; ++h)
    for (std::size_t v = 0; v < n; ++v)
      if (weights.weightsOf(h)[v] > largest[v]) largest[v] = weights.weightsOf(h)[v], owner[v] = int(h);
  // Each vertex's sum of its triangles' posed area normals: a triangle's neighbours are
  // the other triangles at its three corners.
  std::vector<Eigen::Vector3f> around(n, Eigen::Vector3f::Zero());
  for (const Triangle& t : rest.triangles) {
    const Eigen::Vector3f f = areaNormal(deformed, t);
    for (int k = 0; k < 3; ++k) around[t[k]] += f;
  }
  const std::vector<Eigen::Affine3f> globals = globalTransforms(rig, pose);
  FlipAnalysis a;
  std::vector<double> areaRatios;
  for (const Triangle& t : rest.triangles) {
    const Eigen::Vector3f restNormal = areaNormal(rest.positions, t);
    const int bone = owner[t[0]];
    if (restNormal.squaredNorm() > 0.0f &&
        !(areaNormal(deformed, t).dot(nearestRotation(globals[std::size_t(bone)].linear()) * restNormal) > 0.0f))
      ++a.againstOwner;
  }
  for (std::size_t i : flippedTriangles(rest, deformed, globals, weights)) {
    const Triangle& t = rest.triangles[i];
    const Eigen::Vector3f restNormal = areaNormal(rest.positions, t), posed = areaNormal(deformed, t);
    const int bone = owner[t[0]];
    ++a.flipped;
    ++a.byOwner[rig.handles[std::size_t(bone)].name];
    if (owner[t[1]] != bone || owner[t[2]] != bone) ++a.acrossOwners;
    if (posed.dot(around[t[0]] + around[t[1]] + around[t[2]] - 3.0f * posed) < 0.0f) ++a.againstNeighbours;
    const double degrees = posed.squaredNorm() > 0.0f ? ownRotationDegrees(rest, deformed, t) : 180.0;
    ++a.turned[std::min(3, int(degrees / 45.0))];
    areaRatios.push_back(double(posed.norm() / restNormal.norm()));
  }
  if (!areaRatios.empty()) {
    std::nth_element(areaRatios.begin(), areaRatios.begin() + std::ptrdiff_t(areaRatios.size() / 2), areaRatios.end());
    a.medianAreaRatio = areaRatios[areaRatios.size() / 2];
  }
  return a;
}

}  // namespace posemls::bench
