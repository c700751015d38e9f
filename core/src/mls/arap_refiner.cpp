#include "posemls/mls/arap_refiner.h"

#include <Eigen/SparseCholesky>
#include <cmath>

#include "cotan_laplacian.h"
#include "posemls/base/errors.h"
#include "posemls/mesh/geometry.h"

namespace posemls {

struct ArapRefiner::State {
  std::vector<Eigen::Vector3d> rest;
  std::vector<detail::CotanEdge> edges;  // weights clamped to >= 0: ARAP's local step needs them so
  std::vector<double> pull;              // per vertex: pull m_i / l^2
  Eigen::SimplicialLDLT<Eigen::SparseMatrix<double>> solver;
};

ArapRefiner::ArapRefiner(const Mesh& rest, float pull, std::span<const float> pullScale) : state_(std::make_unique<State>()) {
  if (!(pull > 0.0f) || !std::isfinite(pull)) throw SolveError("arap: the pull must be a finite number > 0");
  if (!pullScale.empty() && pullScale.size() != rest.positions.size())
    throw SolveError("arap: the pull's scale has another vertex count than the mesh");
  for (float f : pullScale)
    if (!(f > 0.0f) || !std::isfinite(f)) throw SolveError("arap: each vertex's pull scale must be a finite number > 0");
  State& s = *state_;
  const std::size_t n = rest.positions.size();
  for (const Eigen::Vector3f& p : rest.positions) s.rest.push_back(p.cast<double>());
  detail::CotanLaplacian laplacian = detail::cotanLaplacian(rest);
  double edgeLength = 0.0;
  for (detail::CotanEdge& e : laplacian.edges) {
    e.weight = std::max(e.weight, 0.0);
    edgeLength += (s.rest[e.i] - s.rest[e.j]).norm();
  }
  edgeLength = laplacian.edges.empty() ? 1.0 : edgeLength / double(laplacian.edges.size());
  double meanArea = 0.0;
  for (double a : laplacian.areas) meanArea += a;
  meanArea = n ? meanArea / double(n) : 1.0;
  s.edges = laplacian.edges;
  Eigen::SparseMatrix<double> system = laplacian.stiffness();
  s.pull.resize(n);
  for (std::size_t v = 0; v < n; ++v) {
    // A vertex no face uses has no area: the pull alone holds it where MLS put it.
    const double area = laplacian.areas[v] > 0.0 ? laplacian.areas[v] : meanArea;
    s.pull[v] = double(pull) * (pullScale.empty() ? 1.0 : double(pullScale[v])) * area / (edgeLength * edgeLength);
    system.coeffRef(Eigen::Index(v), Eigen::Index(v)) += s.pull[v];
  }
  system.makeCompressed();
  s.solver.compute(system);
  if (s.solver.info() != Eigen::Success) throw SolveError("arap: the refinement system could not be factorised");
}

ArapRefiner::~ArapRefiner() = default;
ArapRefiner::ArapRefiner(ArapRefiner&&) noexcept = default;
ArapRefiner& ArapRefiner::operator=(ArapRefiner&&) noexcept = default;

void ArapRefiner::refine(std::span<Eigen::Vector3f> positions, int iterations) const {
  const State& s = *state_;
  const std::size_t n = s.rest.size();
  if (positions.size() != n) throw SolveError("arap: the positions do not match the rest mesh");
  Eigen::MatrixXd target(Eigen::Index(n), 3), x(Eigen::Index(n), 3);
  for (std::size_t v = 0; v < n; ++v) target.row(Eigen::Index(v)) = positions[v].cast<double>().transpose();
  x = target;
  std::vector<Eigen::Matrix3d> covariance(n), rotation(n);
  for (int it = 0; it < iterations; ++it) {
    // Local: each vertex's best rotation of its rest one-ring onto the current one.
    std::fill(covariance.begin(), covariance.end(), Eigen::Matrix3d::Zero());
    for (const detail::CotanEdge& e : s.edges) {
      const Eigen::Vector3d now = (x.row(Eigen::Index(e.i)) - x.row(Eigen::Index(e.j))).transpose();
      const Eigen::Matrix3d c = e.weight * now * (s.rest[e.i] - s.rest[e.j]).transpose();
      covariance[e.i] += c;
      covariance[e.j] += c;
    }
    const auto count = static_cast<std::ptrdiff_t>(n);
#pragma omp parallel for schedule(static)
    for (std::ptrdiff_t v = 0; v < count; ++v)
      rotation[std::size_t(v)] = nearestRotation(Eigen::Matrix3f(covariance[std::size_t(v)].cast<float>())).cast<double>();
    // Global: the positions those rotations and the pull agree on.
    Eigen::MatrixXd rhs(Eigen::Index(n), 3);
    for (std::size_t v = 0; v < n; ++v) rhs.row(Eigen::Index(v)) = s.pull[v] * target.row(Eigen::Index(v));
    for (const detail::CotanEdge& e : s.edges) {
      const Eigen::Vector3d b = 0.5 * e.weight * (rotation[e.i] + rotation[e.j]) * (s.rest[e.i] - s.rest[e.j]);
      rhs.row(Eigen::Index(e.i)) += b.transpose();
      rhs.row(Eigen::Index(e.j)) -= b.transpose();
    }
    x = s.solver.solve(rhs);
  }
  for (std::size_t v = 0; v < n; ++v) positions[v] = x.row(Eigen::Index(v)).transpose().cast<float>();
}

}  // namespace posemls
