#include "posemls/mls/rigidity_report.h"

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>

#include "posemls/base/errors.h"
#include "posemls/mesh/geometry.h"
#include "posemls/mls/deformation_metrics.h"

namespace posemls {

namespace {

constexpr double kDegrees = 180.0 / M_PI;

// The handle with the largest weight at each vertex.
std::vector<int> owners(const HandleWeights& weights) {
  std::vector<int> owner(weights.vertexCount, 0);
  std::vector<float> best(weights.vertexCount, -1.0f);
  for (std::size_t h = 0; h < weights.handleCount; ++h) {
    const float* w = weights.weightsOf(h);
    for (std::size_t v = 0; v < weights.vertexCount; ++v)
      if (w[v] > best[v]) best[v] = w[v], owner[v] = int(h);
  }
  return owner;
}

double percentile(std::vector<double> values, double q) {
  if (values.empty()) return 0.0;
  const auto k = std::size_t(std::clamp(q * double(values.size() - 1), 0.0, double(values.size() - 1)));
  std::nth_element(values.begin(), values.begin() + std::ptrdiff_t(k), values.end());
  return values[k];
}

double mean(const std::vector<double>& values) {
  double sum = 0.0;
  for (double x : values) sum += x;
  return values.empty() ? 0.0 : sum / double(values.size());
}

// The rotation a triangle's weights ask for: its three vertices' weights blend their
// handles' posed rotations (the mean matrix, made a rotation). A part that lags its bone
// is measured by its follow; against this blend, only a triangle that turned over counts
// as flipped (against the owner's rotation, a lagging hand counted too: docs/DEFORMATION.md).
Eigen::Matrix3f blendedRotation(const HandleWeights& weights, const std::vector<Eigen::Matrix3f>& rotations, const Triangle& t) {
  Eigen::Matrix3f blend = Eigen::Matrix3f::Zero();
  for (std::size_t h = 0; h < weights.handleCount; ++h) {
    const float* w = weights.weightsOf(h);
    blend += (w[t[0]] + w[t[1]] + w[t[2]]) * rotations[h];
  }
  return nearestRotation(blend);
}

double angleOf(const Eigen::Matrix3f& rotation) { return Eigen::AngleAxisd(rotation.cast<double>()).angle() * kDegrees; }

// The part of handle `h`: follow, the best rigid fit of its vertices, its own edges.
PartRigidity measurePart(const Mesh& rest, const std::vector<Eigen::Vector3f>& deformed, const std::vector<int>& owner,
                         const Eigen::Affine3f& X, int h, const std::vector<double>& ownEdgeChange,
                         const std::vector<double>& midEdgeChange) {
  PartRigidity part;
  part.index = h;
  const Eigen::Matrix3f boneRotation = nearestRotation(X.linear());
  part.boneAngleDegrees = angleOf(boneRotation);
  double lag = 0.0, travel = 0.0;
  Eigen::Vector3d restCentre = Eigen::Vector3d::Zero(), posedCentre = Eigen::Vector3d::Zero();
  for (std::size_t v = 0; v < rest.positions.size(); ++v) {
    if (owner[v] != h) continue;
    const Eigen::Vector3f target = X * rest.positions[v];
    lag += (deformed[v] - target).norm();
    travel += (target - rest.positions[v]).norm();
    restCentre += rest.positions[v].cast<double>();
    posedCentre += deformed[v].cast<double>();
    ++part.vertices;
  }
  if (part.vertices == 0) return part;
  part.follow = travel > 0.0 ? 1.0 - lag / travel : 1.0;
  restCentre /= double(part.vertices);
  posedCentre /= double(part.vertices);
  Eigen::Matrix3d covariance = Eigen::Matrix3d::Zero();
  for (std::size_t v = 0; v < rest.positions.size(); ++v)
    if (owner[v] == h)
      covariance += (deformed[v].cast<double>() - posedCentre) * (rest.positions[v].cast<double>() - restCentre).transpose();
  const Eigen::Matrix3f fitted = nearestRotation(covariance.cast<float>());
  part.fittedAngleDegrees = angleOf(fitted);
  part.angleErrorDegrees = angleOf(fitted * boneRotation.transpose());
  part.edgeChangeMean = mean(ownEdgeChange);
  part.edgeChangeP95 = percentile(ownEdgeChange, 0.95);
  part.midEdgeChangeP95 = percentile(midEdgeChange, 0.95);
  return part;
}

}  // namespace

double RigidityReport::meanFollow() const {
  double sum = 0.0;
  for (const auto& p : parts) sum += p.follow;
  return parts.empty() ? 1.0 : sum / double(parts.size());
}

double RigidityReport::worstFollow() const {
  double worst = 1.0;
  for (const auto& p : parts) worst = std::min(worst, p.follow);
  return worst;
}

std::vector<std::size_t> flippedTriangles(const Mesh& rest, const std::vector<Eigen::Vector3f>& deformed,
                                          const std::vector<Eigen::Affine3f>& globals, const HandleWeights& weights) {
  std::vector<Eigen::Matrix3f> rotations;
  for (const Eigen::Affine3f& g : globals) rotations.push_back(nearestRotation(g.linear()));
  std::vector<std::size_t> flipped;
  for (std::size_t i = 0; i < rest.triangles.size(); ++i) {
    const Triangle& t = rest.triangles[i];
    const Eigen::Vector3f normal =
        (rest.positions[t[1]] - rest.positions[t[0]]).cross(rest.positions[t[2]] - rest.positions[t[0]]);
    if (!(normal.squaredNorm() > 0.0f)) continue;
    const Eigen::Vector3f posed = (deformed[t[1]] - deformed[t[0]]).cross(deformed[t[2]] - deformed[t[0]]);
    if (!(posed.dot(blendedRotation(weights, rotations, t) * normal) > 0.0f)) flipped.push_back(i);
  }
  return flipped;
}

RigidityReport rigidityReport(const Mesh& rest, const std::vector<Eigen::Vector3f>& deformed, std::span<const Handle> handles,
                              const std::vector<Eigen::Affine3f>& globals, const HandleWeights& weights) {
  const std::size_t n = rest.positions.size();
  if (deformed.size() != n || weights.vertexCount != n || weights.handleCount != handles.size() ||
      globals.size() != handles.size())
    throw SolveError("rigidity report: the deformed mesh, the weights and the rig do not match the rest mesh");
  const std::vector<int> owner = owners(weights);

  RigidityReport report;
  std::vector<double> change;
  std::vector<std::vector<double>> ownChange(handles.size()), midChange(handles.size());
  auto inMiddle = [&](int h, std::uint32_t v) {
    const float* lambda = weights.lambdasOf(std::size_t(h));
    return !lambda || (lambda[v] >= 0.25f && lambda[v] <= 0.75f);
  };
  for (const auto& [a, b] : uniqueEdges(rest.triangles)) {
    const double l = (rest.positions[a] - rest.positions[b]).norm();
    if (!(l > 0.0)) continue;
    change.push_back(std::fabs((deformed[a] - deformed[b]).norm() - l) / l);
    if (owner[a] != owner[b]) continue;
    ownChange[std::size_t(owner[a])].push_back(change.back());
    if (inMiddle(owner[a], a) && inMiddle(owner[a], b)) midChange[std::size_t(owner[a])].push_back(change.back());
  }
  report.edges = change.size();
  report.edgeChangeMean = mean(change);
  report.edgeChangeP95 = percentile(change, 0.95);
  report.edgeChangeP99 = percentile(change, 0.99);
  report.edgeChangeMax = change.empty() ? 0.0 : *std::max_element(change.begin(), change.end());

  for (const Triangle& t : rest.triangles)
    if ((rest.positions[t[1]] - rest.positions[t[0]]).cross(rest.positions[t[2]] - rest.positions[t[0]]).squaredNorm() > 0.0f)
      ++report.triangles;
  report.flippedTriangles = flippedTriangles(rest, deformed, globals, weights).size();

  for (std::size_t h = 0; h < handles.size(); ++h) {
    const Eigen::Affine3f& X = globals[h];
    if (X.matrix().isApprox(Eigen::Matrix4f::Identity(), 1e-6f)) continue;
    PartRigidity part = measurePart(rest, deformed, owner, X, int(h), ownChange[h], midChange[h]);
    if (part.vertices == 0) continue;
    part.handle = handles[h].name;
    report.parts.push_back(std::move(part));
  }
  return report;
}

}  // namespace posemls
