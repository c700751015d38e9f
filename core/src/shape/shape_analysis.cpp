#include "posemls/shape/shape_analysis.h"

#include <Eigen/Eigenvalues>
#include <algorithm>
#include <cmath>
#include <string>

#include "posemls/base/enum_names.h"
#include "shape/shape_internal.h"

namespace posemls {

namespace {
constexpr EnumName<ExtremityRole> kRoleNames[] = {{ExtremityRole::Other, "other"}, {ExtremityRole::Head, "head"},
                                                  {ExtremityRole::Tail, "tail"},   {ExtremityRole::Foot, "foot"},
                                                  {ExtremityRole::Hand, "hand"}};
/// The spread of `points` (where `keep`) across its thinnest principal direction over the
/// spread along its largest: 0 for a flat sheet.
float thinness(const std::vector<Eigen::Vector3f>& points, const std::vector<char>& keep) {
  Eigen::Vector3d mean = Eigen::Vector3d::Zero();
  double count = 0.0;
  for (std::size_t i = 0; i < points.size(); ++i)
    if (keep[i]) mean += points[i].cast<double>(), count += 1.0;
  if (count < 4.0) return 0.0f;
  mean /= count;
  Eigen::Matrix3d covariance = Eigen::Matrix3d::Zero();
  for (std::size_t i = 0; i < points.size(); ++i)
    if (keep[i]) covariance += (points[i].cast<double>() - mean) * (points[i].cast<double>() - mean).transpose();
  const Eigen::Vector3d spread = Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d>(covariance).eigenvalues().cwiseMax(0.0).cwiseSqrt();
  return spread.z() > 0.0 ? float(spread.x() / spread.z()) : 0.0f;
}

}  // namespace

const char* extremityRoleName(ExtremityRole role) { return enumName(kRoleNames, role); }

float Extremity::thickness() const {
  float widest = 0.0f;
  for (const BranchSample& s : branch)
    if (s.distance <= length() / 3.0f) widest = std::max(widest, s.radius);
  return widest;
}

int ShapeAnalysis::find(ExtremityRole role, int side, bool front) const {
  for (std::size_t i = 0; i < extremities.size(); ++i) {
    const Extremity& e = extremities[i];
    if (e.role != role) continue;
    if ((role == ExtremityRole::Foot || role == ExtremityRole::Hand) && e.side != side) continue;
    if (role == ExtremityRole::Foot && e.front != front) continue;
    return int(i);
  }
  return -1;
}

ShapeAnalysis analyseShape(const Mesh& mesh, const ShapeOptions& options, const ProgressCallback& progress) {
  ShapeAnalysis shape;
  reportProgress(progress, 0.0);
  shape.graph = buildShapeGraph(mesh, options.graph);
  reportProgress(progress, 0.1);
  shape.inBody = shape_detail::mainComponent(shape.graph);
  const std::size_t bodyNodes = std::size_t(std::count(shape.inBody.begin(), shape.inBody.end(), 1));
  if (bodyNodes < 16) {
    shape.problem = "no limbs found: the shape has " + std::to_string(bodyNodes) + " surface cells, too few to have any";
    return shape;
  }
  shape.agd = shape_detail::averageGeodesicDistance(shape.graph, shape.inBody, options.agdSources, shape.diameter, progress);
  if (const float flatness = thinness(shape.graph.positions, shape.inBody); flatness < 0.02f) {
    shape.problem = "no limbs found: the shape is flat (its thinnest extent is " + std::to_string(int(std::lround(100.0f * flatness))) +
                    "% of its largest), a sheet with no inside for bones";
    return shape;
  }
  std::uint32_t centre = 0;
  for (std::uint32_t i = 0; i < shape.graph.nodeCount(); ++i)
    if (shape.inBody[i] && (!shape.inBody[centre] || shape.agd[i] < shape.agd[centre])) centre = i;
  shape.centre = shape.graph.positions[centre];
  shape.extremities = shape_detail::findExtremities(shape, centre, options);
  reportProgress(progress, 0.8);
  shape_detail::orientShape(shape, mesh);
  if (shape.extremities.size() < 2) {
    shape.problem = "no limbs found: the shape has " + std::to_string(shape.extremities.size()) +
                    " extremit" + (shape.extremities.size() == 1 ? "y" : "ies") + " (a ball, a block or a sheet has none)";
  }
  reportProgress(progress, 1.0);
  return shape;
}

}  // namespace posemls
