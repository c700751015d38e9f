// Step 1 of fitRig: aligning the template to the mesh. The template's frame and extent,
// candidate frames from the mesh's principal and coordinate axes, scoring and choosing one.

#include "rig/rig_fit_internal.h"

#include <Eigen/Eigenvalues>
#include <algorithm>
#include <array>
#include <cmath>
#include <vector>

#include "posemls/base/errors.h"

namespace posemls::fit_detail {

namespace {

/// Points along the template's handles that should lie inside its mesh: 5 along each bone.
std::vector<Vec3> templateSamples(const Rig& rig) {
  std::vector<Vec3> out;
  for (const RigHandle& h : rig.handles) {
    if (h.type == HandleType::Point) {
      out.push_back(h.head);
      continue;
    }
    for (int i = 0; i <= 4; ++i) out.push_back(h.head + (float(i) / 4.0f) * (h.tail - h.head));
  }
  return out;
}

}  // namespace

Mat3 templateFrame(const Rig& rig) {
  const Vec3 side = rig.symmetry.normal.normalized();
  Vec3 up = Vec3::UnitY() - Vec3::UnitY().dot(side) * side;
  if (up.norm() < 0.1f) up = Vec3::UnitZ() - Vec3::UnitZ().dot(side) * side;
  up.normalize();
  Mat3 frame;
  frame.col(0) = side;
  frame.col(1) = up;
  frame.col(2) = side.cross(up);
  return frame;
}

void templateExtent(const Rig& rig, const Mat3& frame, float radiusFraction, Vec3& lo, Vec3& hi) {
  lo = Vec3::Constant(kInf);
  hi = Vec3::Constant(-kInf);
  for (const RigHandle& h : rig.handles) {
    const Vec3 centre = frame.transpose() * (0.5f * (h.head + h.tail));
    const float c = h.halfLength();
    const Vec3 axis = c > 0.0f ? Vec3(frame.transpose() * (h.tail - h.head).normalized()) : Vec3::Zero();
    const float r = h.radius / radiusFraction, l = std::sqrt(c * c + r * r);
    for (int k = 0; k < 3; ++k) {
      const float a = axis[k];
      const float half = std::sqrt(l * l * a * a + r * r * (1.0f - a * a));
      lo[k] = std::min(lo[k], centre[k] - half);
      hi[k] = std::max(hi[k], centre[k] + half);
    }
  }
}

Alignment chooseAlignment(const Rig& rig, const Mesh& mesh, const TriangleGrid& grid, const FitOptions& options,
                          const std::string& where) {
  // Area-weighted moments of the surface (each triangle's corners get a third of its area).
  std::vector<char> used(mesh.positions.size(), 0);
  double area = 0.0;
  Eigen::Vector3d sum = Eigen::Vector3d::Zero();
  Eigen::Matrix3d second = Eigen::Matrix3d::Zero();
  for (const Triangle& t : mesh.triangles) {
    const Eigen::Vector3d a = mesh.positions[t[0]].cast<double>(), b = mesh.positions[t[1]].cast<double>(),
                          c = mesh.positions[t[2]].cast<double>();
    const double w = 0.5 * (b - a).cross(c - a).norm() / 3.0;
    for (const Eigen::Vector3d* q : {&a, &b, &c}) {
      sum += w * *q;
      second += w * *q * q->transpose();
    }
    area += 3.0 * w;
    for (std::uint32_t v : t) used[v] = 1;
  }
  if (!(area > 0.0)) throw RigError(where + ": the mesh's triangles have no area");
  const Eigen::Vector3d mean = sum / area;
  const Eigen::Matrix3d covariance = second / area - mean * mean.transpose();
  std::vector<Vec3> points;
  for (std::size_t v = 0; v < used.size(); ++v)
    if (used[v]) points.push_back(mesh.positions[v]);

  // Candidate frames for the mesh: columns side, up, forward in mesh coordinates.
  std::vector<Mat3> candidates;
  const auto add = [&](const Vec3& side, const Vec3& up) {
    Mat3 r;
    r.col(0) = side.normalized();
    r.col(1) = up.normalized();
    r.col(2) = r.col(0).cross(r.col(1));
    for (const Mat3& c : candidates)
      if ((c - r).cwiseAbs().maxCoeff() < 1e-4f) return;
    candidates.push_back(r);
  };
  {
    // Headings about +Y from the horizontal principal axes.
    Eigen::Matrix2d horizontal;
    horizontal << covariance(0, 0), covariance(0, 2), covariance(2, 0), covariance(2, 2);
    const Eigen::SelfAdjointEigenSolver<Eigen::Matrix2d> eig(horizontal);
    for (int i = 0; i < 2; ++i) {
      const Vec3 h(float(eig.eigenvectors()(0, i)), 0.0f, float(eig.eigenvectors()(1, i)));
      add(h, Vec3::UnitY());
      add(-h, Vec3::UnitY());
    }
  }
  if (options.orientation == FitOrientation::Auto) {
    // The principal axes, and the coordinate axes (meshes are often authored Z-up or
    // axis-aligned, where the principal axes of a posed character are a little off).
    const Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> eig(covariance);
    for (const Mat3& axes : {Mat3(eig.eigenvectors().cast<float>()), Mat3(Mat3::Identity())})
      for (int i = 0; i < 3; ++i)
        for (int j = 0; j < 3; ++j) {
          if (i == j) continue;
          for (float si : {1.0f, -1.0f})
            for (float sj : {1.0f, -1.0f}) add(si * axes.col(i), sj * axes.col(j));
        }
  }

  const Mat3 frame = templateFrame(rig);
  Vec3 tLo, tHi;
  templateExtent(rig, frame, options.radiusFraction, tLo, tHi);
  const float templateHeight = tHi.y() - tLo.y();
  if (!(templateHeight > 0.0f)) throw RigError(where + ": the template has no height");
  const std::vector<Vec3> samples = templateSamples(rig);
  // The template's middle across and along: its samples weighted by bone thickness (r^2),
  // to match the mesh's area centroid, which the torso dominates too.
  Vec3 tAnchor = Vec3::Zero();
  {
    float total = 0.0f;
    std::size_t next = 0;
    for (const RigHandle& h : rig.handles) {
      const int n = h.type == HandleType::Point ? 1 : 5;
      const float w = h.radius * h.radius;
      for (int i = 0; i < n; ++i, ++next) tAnchor += w * (frame.transpose() * samples[next]), total += w;
    }
    tAnchor /= total;
    tAnchor.y() = tLo.y();
  }
  std::vector<Vec3> coverSamples;
  const std::size_t stride = std::max<std::size_t>(1, points.size() / 600);
  for (std::size_t i = 0; i < points.size(); i += stride) coverSamples.push_back(points[i]);

  const auto evaluate = [&](Alignment& a) {
    int in = 0;
    for (const Vec3& s : samples)
      if (grid.contains(a.scale * (a.rotation * s) + a.translation)) ++in;
    a.inside = samples.empty() ? 0.0f : float(in) / float(samples.size());
    // The converse: how much of the mesh the placed template reaches. A vertex is covered
    // within 3 radii of a bone (the surface is about 1.7 radii out for the 0.6 fraction).
    std::vector<std::array<Vec3, 2>> bones;
    std::vector<float> radii;
    for (const RigHandle& h : rig.handles) {
      bones.push_back({a.scale * (a.rotation * h.head) + a.translation, a.scale * (a.rotation * h.tail) + a.translation});
      radii.push_back(a.scale * h.radius);
    }
    int covered = 0;
    for (const Vec3& v : coverSamples) {
      for (std::size_t b = 0; b < bones.size(); ++b)
        if (distanceToSegment(v, bones[b][0], bones[b][1]) <= 3.0f * radii[b]) {
          ++covered;
          break;
        }
    }
    a.covered = coverSamples.empty() ? 0.0f : float(covered) / float(coverSamples.size());
  };

  std::vector<Alignment> scored;
  for (std::size_t c = 0; c < candidates.size(); ++c) {
    const Mat3& r = candidates[c];
    Vec3 lo = Vec3::Constant(kInf), hi = Vec3::Constant(-kInf);
    for (const Vec3& p : points) {
      const Vec3 y = r.transpose() * p;
      lo = lo.cwiseMin(y);
      hi = hi.cwiseMax(y);
    }
    const float height = hi.y() - lo.y();
    if (!(height > 0.0f)) continue;
    Alignment a;
    a.scale = height / templateHeight;
    Vec3 mAnchor = r.transpose() * mean.cast<float>();
    mAnchor.y() = lo.y();
    a.rotation = r * frame.transpose();
    a.translation = r * (mAnchor - a.scale * tAnchor);
    a.heading = c < 4;  // added first, above
    a.up = r.col(1).dot(Vec3::UnitY());
    a.forward = r.col(2).dot(Vec3::UnitZ());
    evaluate(a);
    scored.push_back(a);
  }
  if (scored.empty()) throw RigError(where + ": the mesh is flat along every candidate up axis");
  // Slide the most promising candidates along the forward axis (coarse, then fine) to where
  // the template sits best: a tail or a snout pulls the mesh's centroid off the torso.
  // Across, the centroid stays: a symmetric character's is on its plane of symmetry.
  for (Alignment& a : scored) {
    const Mat3 r = a.rotation * frame;
    const float height = a.scale * templateHeight;
    for (float step : {0.06f, 0.02f, 0.007f}) {
      const Alignment centre = a;
      for (int k = -2; k <= 2; ++k) {
        if (k == 0) continue;
        Alignment moved = centre;
        moved.translation += step * height * float(k) * r.col(2);
        evaluate(moved);
        if (moved.score() > a.score() + 1e-6f) a = moved;
      }
    }
  }
  // The up: the one nearest +Y among the candidates scoring within the tolerance of the
  // best. With that up: the best, unless one facing +Z rather than -Z scores within 5%
  // (a symmetric character scores about the same both ways).
  float best = 0.0f;
  for (const Alignment& a : scored) best = std::max(best, a.score());
  const float floor = (1.0f - options.orientationTolerance) * best;
  float bestUp = -kInf;
  for (const Alignment& a : scored)
    if (a.score() >= floor) bestUp = std::max(bestUp, a.up);
  // Exactly +Y when a candidate has it (a Y-up mesh keeps Y up), else within ~6 degrees.
  const float upSlack = bestUp > 0.99999f ? 1e-5f : 0.005f;
  const auto sameUp = [&](const Alignment& a) { return a.up >= bestUp - upSlack; };
  const Alignment* chosen = nullptr;
  for (const Alignment& a : scored)
    if (sameUp(a) && (!chosen || a.score() > chosen->score())) chosen = &a;
  const Alignment* top = chosen;
  for (const Alignment& a : scored)
    if (sameUp(a) && a.score() >= 0.95f * top->score() && a.forward > chosen->forward + 0.5f) chosen = &a;
  // And the template's own frame exactly (a mesh authored Y-up facing +Z) over a heading a
  // few degrees off it from the principal axes, when it scores nearly as well.
  const Alignment* exact = nullptr;
  for (const Alignment& a : scored)
    if (sameUp(a) && a.forward > 0.99999f && a.score() >= 0.95f * top->score() && (!exact || a.score() > exact->score()))
      exact = &a;
  if (exact && chosen->forward > 0.5f) chosen = exact;
  return *chosen;
}

}  // namespace posemls::fit_detail
