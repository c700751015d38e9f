#include "posemls/shape/shape_analysis.h"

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
