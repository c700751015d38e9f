#include "posemls/rig_fit.h"

#include <Eigen/Eigenvalues>
#include <Eigen/Geometry>
#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <numbers>

#include "posemls/errors.h"
#include "posemls/mesh_queries.h"

namespace posemls {

namespace {

using Vec3 = Eigen::Vector3f;
using Mat3 = Eigen::Matrix3f;
constexpr float kInf = std::numeric_limits<float>::infinity();

/// Two unit vectors perpendicular to `axis` and to each other.
void perpendicularBasis(const Vec3& axis, Vec3& u, Vec3& v) {
  const Vec3 helper = std::abs(axis.x()) < 0.8f ? Vec3::UnitX() : Vec3::UnitY();
  u = axis.cross(helper).normalized();
  v = axis.cross(u).normalized();
}

/// What rays cast around a point in the plane perpendicular to an axis found.
struct Section {
  Vec3 shift = Vec3::Zero();  ///< least-squares move to the middle of the closed chords
  int closedPairs = 0;        ///< opposite ray pairs that both left the surface within reach (and were used)
  int openPairs = 0;          ///< pairs with a ray that ran past reach
  float meanHalfChord = 0.0f; ///< mean (a + b) / 2 over the closed pairs
};

/// Ray casts against the mesh for the fit: cross-sections, finding a limb's direction,
/// bringing a point inside.
class Snapper {
 public:
  Snapper(const TriangleGrid& grid, const FitOptions& options) : grid_(grid), options_(options) {}

  bool inside(const Vec3& p) const { return grid_.contains(p); }

  /// Distance from an inside point along `dir` to where the ray leaves, or infinity past `reach`.
  float exitDistance(const Vec3& p, const Vec3& dir, float reach) const {
    const auto hit = grid_.firstHit(p, dir, reach);
    return hit ? hit->t : kInf;
  }

  /// Casts raysPerSection rays around `axis` at `p` (opposite pairs). The shift moves p
  /// to the middle of the closed chords in the least-squares sense, using only chords at
  /// most twice as long as the shortest: where a limb meets the torso the long chords
  /// run into the torso and would drag the joint there.
  Section section(const Vec3& p, const Vec3& axis, float reach) const {
    Vec3 u, v;
    perpendicularBasis(axis, u, v);
    const int half = std::max(2, options_.raysPerSection / 2);
    struct Pair {
      Eigen::Vector2f d;
      float a, b;
    };
    std::vector<Pair> pairs;
    float shortest = kInf;
    Section s;
    for (int k = 0; k < half; ++k) {
      const float angle = float(std::numbers::pi) * float(k) / float(half);
      const Eigen::Vector2f d2(std::cos(angle), std::sin(angle));
      const Vec3 d = d2.x() * u + d2.y() * v;
      const float a = exitDistance(p, d, reach), b = exitDistance(p, -d, reach);
      if (!std::isfinite(a) || !std::isfinite(b)) {
        ++s.openPairs;
        continue;
      }
      pairs.push_back({d2, a, b});
      shortest = std::min(shortest, a + b);
    }
    if (pairs.empty()) return s;
    Eigen::Matrix2f normal = Eigen::Matrix2f::Zero();
    Eigen::Vector2f rhs = Eigen::Vector2f::Zero();
    float chordSum = 0.0f;
    for (const Pair& pair : pairs) {
      chordSum += 0.5f * (pair.a + pair.b);
      if (pair.a + pair.b > 2.0f * shortest) continue;
      ++s.closedPairs;
      normal += pair.d * pair.d.transpose();
      rhs += 0.5f * (pair.a - pair.b) * pair.d;
    }
    s.meanHalfChord = chordSum / float(pairs.size());
    // A little regularisation: with chords in one direction only, move along it alone.
    normal += 1e-3f * float(s.closedPairs) * Eigen::Matrix2f::Identity();
    const Eigen::Vector2f x = normal.ldlt().solve(rhs);
    s.shift = x.x() * u + x.y() * v;
    return s;
  }

  /// Moves an inside point to the middle of its cross-section perpendicular to `axis`,
  /// by at most `maxShift` in all. A section with a ray running past `reach` is not a
  /// limb's (it opens into the torso, or along another limb) and leaves the point alone.
  Vec3 centre(Vec3 p, const Vec3& axis, float reach, int iterations, float maxShift) const {
    const Vec3 start = p;
    for (int it = 0; it < iterations; ++it) {
      if (!inside(p)) break;
      const Section s = section(p, axis, reach);
      if (s.closedPairs == 0 || s.openPairs > 0) break;
      Vec3 q = p + s.shift;
      if ((q - start).norm() > maxShift) q = start + maxShift * (q - start).normalized();
      if (!inside(q)) q = p + 0.5f * s.shift;
      if (!inside(q)) break;
      p = q;
      if (s.shift.norm() < 1e-4f * reach) break;
    }
    return p;
  }

  /// Moves an outside point to the middle of the nearest stretch of the mesh that rays
  /// from it cross (rays around `axis` and along it), else just inside the nearest
  /// surface point. Returns whether `p` ends inside.
  bool bringInside(Vec3& p, const Vec3& axis, float far, float radius) const {
    if (inside(p)) return true;
    Vec3 u, v;
    perpendicularBasis(axis, u, v);
    std::vector<Vec3> dirs = {axis, -axis};
    const int rays = std::max(4, options_.raysPerSection);
    for (int k = 0; k < rays; ++k) {
      const float angle = 2.0f * float(std::numbers::pi) * float(k) / float(rays);
      dirs.push_back(std::cos(angle) * u + std::sin(angle) * v);
    }
    float bestEntry = kInf;
    Vec3 best = p;
    for (const Vec3& d : dirs) {
      const std::vector<RayHit> hits = grid_.hits(p, d, far);
      if (hits.size() < 2 || hits[0].t >= bestEntry) continue;
      const Vec3 mid = p + 0.5f * (hits[0].t + hits[1].t) * d;
      if (!inside(mid)) continue;
      bestEntry = hits[0].t;
      best = mid;
    }
    if (std::isfinite(bestEntry)) {
      p = best;
      return true;
    }
    float distance = 0.0f;
    const Vec3 q = grid_.closestPoint(p, &distance);
    if (distance > 0.0f) {
      const Vec3 in = (q - p) / distance;
      for (float k : {0.5f, 0.25f, 0.1f, 0.03f}) {
        const Vec3 candidate = q + k * radius * in;
        if (inside(candidate)) {
          p = candidate;
          return true;
        }
      }
    }
    return false;
  }

  /// Mean half chord (a + b) / 2 over the `pairs` opposite ray pairs around `axis` at `p`
  /// that both leave the surface within `reach` (`reach` if none do), and in `open` the
  /// share of the 2 * pairs rays that do not.
  float halfChord(const Vec3& p, const Vec3& axis, float reach, int pairs, float& open) const {
    Vec3 u, v;
    perpendicularBasis(axis, u, v);
    float sum = 0.0f;
    int closed = 0, openRays = 0;
    for (int k = 0; k < pairs; ++k) {
      const float angle = float(std::numbers::pi) * float(k) / float(pairs);
      const Vec3 d = std::cos(angle) * u + std::sin(angle) * v;
      const float a = exitDistance(p, d, reach), b = exitDistance(p, -d, reach);
      openRays += int(!std::isfinite(a)) + int(!std::isfinite(b));
      if (std::isfinite(a) && std::isfinite(b)) sum += 0.5f * (a + b), ++closed;
    }
    open = float(openRays) / float(2 * pairs);
    return closed > 0 ? sum / float(closed) : reach;
  }

  /// The direction from an inside `head` along which a bone of `length` and expected
  /// cross-section radius `expected` fits best. Directions within 60 degrees of `guess`
  /// are sampled about 5 degrees apart; among those whose ray stays inside for `length +
  /// margin` ("free"), the one with the least cost wins: its angle from the guess (1 at
  /// 60 degrees) plus |log(half chord at the bone's middle / expected)| plus twice the
  /// share of rays there that run past `reach`, so a limb of about the right thickness
  /// beats a way into (or along the side of) the torso. If none is free, the one
  /// whose ray runs farthest. `run` gets the free distance along it (<= length + margin).
  Vec3 findDirection(const Vec3& head, const Vec3& guess, float length, float margin, float expected, float reach,
                     float& run, float* costOut = nullptr) const {
    const float need = length + margin;
    Vec3 u, v;
    perpendicularBasis(guess, u, v);
    constexpr float kStep = 5.0f * float(std::numbers::pi) / 180.0f;
    constexpr int kRings = 12;  // to 60 degrees
    float bestCost = kInf, bestRun = -1.0f, longestRun = -1.0f;
    Vec3 best = guess, longest = guess;
    for (int ring = 0; ring <= kRings; ++ring) {
      const float theta = float(ring) * kStep;
      const int around = ring == 0 ? 1 : std::max(6, int(std::ceil(2.0f * float(std::numbers::pi) * std::sin(theta) / kStep)));
      for (int k = 0; k < around; ++k) {
        const float phi = 2.0f * float(std::numbers::pi) * (float(k) + 0.5f * float(ring % 2)) / float(around);
        const Vec3 d = (std::cos(theta) * guess + std::sin(theta) * (std::cos(phi) * u + std::sin(phi) * v)).normalized();
        const float r = std::min(exitDistance(head, d, need), need);
        if (r > longestRun + 1e-6f * need) longestRun = r, longest = d;
        if (r < need) continue;
        float open = 0.0f;
        const float chord = std::max(halfChord(head + 0.5f * length * d, d, reach, 4, open), 1e-6f * reach);
        const float cost = float(ring) / float(kRings) + std::abs(std::log(chord / expected)) + 2.0f * open;
        if (cost < bestCost) bestCost = cost, best = d, bestRun = r;
      }
    }
    if (bestRun >= 0.0f) {
      run = bestRun;
      if (costOut) *costOut = bestCost;
      return best;
    }
    run = longestRun;
    if (costOut) *costOut = 3.0f + 2.0f * (1.0f - std::max(0.0f, longestRun) / need);  // blocked: worse than any free way
    return longest;
  }

 private:
  const TriangleGrid& grid_;
  const FitOptions& options_;
};

/// The template's frame: side (the symmetry normal), up (+Y made perpendicular to it)
/// and forward (side x up, +Z for the default plane), as the columns of a rotation.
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

/// Bounding box, in frame coordinates, of the body the template expects: each handle's
/// ellipsoid (or sphere) confocal with it whose minor semi-axis is its expected
/// cross-section radius, radius / radiusFraction.
void templateExtent(const Rig& rig, const Mat3& frame, float radiusFraction, Vec3& lo, Vec3& hi) {
  lo = Vec3::Constant(kInf);
  hi = Vec3::Constant(-kInf);
  for (const Handle& h : rig.handles) {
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

/// Points along the template's handles that should lie inside its mesh: 5 along each bone.
std::vector<Vec3> templateSamples(const Rig& rig) {
  std::vector<Vec3> out;
  for (const Handle& h : rig.handles) {
    if (h.type == HandleType::Point) {
      out.push_back(h.head);
      continue;
    }
    for (int i = 0; i <= 4; ++i) out.push_back(h.head + (float(i) / 4.0f) * (h.tail - h.head));
  }
  return out;
}

struct Alignment {
  Mat3 rotation = Mat3::Identity();  ///< template to mesh
  float scale = 1.0f;
  Vec3 translation = Vec3::Zero();
  float inside = 0.0f;   ///< share of the template's sample points inside the mesh
  float covered = 0.0f;  ///< share of the mesh's sample vertices near a template bone
  float up = 0.0f;       ///< the template's up in the mesh, dotted with +Y
  float forward = 0.0f;  ///< the template's forward in the mesh, dotted with +Z
  bool heading = false;  ///< one of the 4 headings about +Y
  /// Geometric mean: a template shrunk into the torso is all inside but covers nothing.
  float score() const { return std::sqrt(inside * covered); }
};

/// Distance from p to the segment a b.
float segmentDistance(const Vec3& p, const Vec3& a, const Vec3& b) {
  const Vec3 ab = b - a;
  const float l2 = ab.squaredNorm();
  const float t = l2 > 0.0f ? std::clamp((p - a).dot(ab) / l2, 0.0f, 1.0f) : 0.0f;
  return (p - a - t * ab).norm();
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
    for (const Handle& h : rig.handles) {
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
    for (const Handle& h : rig.handles) {
      bones.push_back({a.scale * (a.rotation * h.head) + a.translation, a.scale * (a.rotation * h.tail) + a.translation});
      radii.push_back(a.scale * h.radius);
    }
    int covered = 0;
    for (const Vec3& v : coverSamples) {
      for (std::size_t b = 0; b < bones.size(); ++b)
        if (segmentDistance(v, bones[b][0], bones[b][1]) <= 3.0f * radii[b]) {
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

struct Joint {
  Vec3 aligned = Vec3::Zero();  ///< where the alignment put it
  Vec3 position = Vec3::Zero();
  bool placed = false;
  std::vector<int> handles;  ///< handles with this joint as head or tail
  std::string label;         ///< "thigh.L head"
  bool centre = true;        ///< centred in the passes (not a head hanging off its parent)
  Vec3 placedAt = Vec3::Zero();  ///< where the bone placement left it, before the passes
};

/// How a placed handle moved: x -> fittedHead + rotation * (x - alignedHead).
struct Motion {
  Mat3 rotation = Mat3::Identity();
  Vec3 alignedHead = Vec3::Zero();
  Vec3 fittedHead = Vec3::Zero();
  Vec3 apply(const Vec3& x) const { return fittedHead + rotation * (x - alignedHead); }
};

}  // namespace

FitResult fitRig(const Rig& templateRig, const Mesh& mesh, const FitOptions& options) {
  const std::string where = "fitting rig '" + (templateRig.name.empty() ? std::string("template") : templateRig.name) + "'";
  validateRig(templateRig, "rig '" + templateRig.name + "'");
  if (templateRig.handles.empty()) throw RigError(where + ": the template has no handles");
  if (mesh.triangles.empty()) throw RigError(where + ": the mesh has no triangles");
  if (options.raysPerSection < 4 || options.centringIterations < 0 || !(options.sectionReach > 0.0f) ||
      !(options.radiusFraction > 0.0f) || !(options.orientationTolerance >= 0.0f && options.orientationTolerance < 1.0f))
    throw RigError(where + ": an option is out of range (rays >= 4, iterations >= 0, reach and radius fraction > 0, "
                           "tolerance in [0, 1))");
  for (const Vec3& p : mesh.positions)
    if (!p.allFinite()) throw RigError(where + ": the mesh has a NaN or Inf position");

  const TriangleGrid grid(mesh);
  const Snapper snap(grid, options);
  const Alignment alignment = chooseAlignment(templateRig, mesh, grid, options, where);

  FitResult result;
  result.rotation = alignment.rotation;
  result.scale = alignment.scale;
  result.translation = alignment.translation;
  result.alignmentInside = alignment.inside;
  result.alignmentCovered = alignment.covered;

  // The aligned template.
  Rig aligned = templateRig;
  const auto place = [&](const Vec3& x) -> Vec3 { return alignment.scale * (alignment.rotation * x) + alignment.translation; };
  for (Handle& h : aligned.handles) {
    h.head = place(h.head);
    h.tail = h.type == HandleType::Point ? h.head : place(h.tail);
    h.radius *= alignment.scale;
  }
  aligned.symmetry.normal = (alignment.rotation * templateRig.symmetry.normal).normalized();
  aligned.symmetry.offset = aligned.symmetry.normal.dot(place(templateRig.symmetry.offset * templateRig.symmetry.normal));
  const Vec3 up = alignment.rotation * templateFrame(templateRig).col(1);
  const float height = alignment.scale * [&] {
    Vec3 lo, hi;
    templateExtent(templateRig, templateFrame(templateRig), options.radiusFraction, lo, hi);
    return hi.y() - lo.y();
  }();

  // Joints: a head within a hair of its parent's tail is glued to it.
  const int count = static_cast<int>(aligned.handles.size());
  const std::vector<int> order = parentFirstOrder(aligned);
  std::vector<int> headJoint(count, -1), tailJoint(count, -1);
  std::vector<Joint> joints;
  const float glue = 1e-4f * height;
  for (int h : order) {
    const Handle& handle = aligned.handles[h];
    const int parent = handle.parent;
    if (parent >= 0 && (handle.head - aligned.handles[parent].tail).norm() <= glue) {
      headJoint[h] = tailJoint[parent];
    } else {
      headJoint[h] = static_cast<int>(joints.size());
      joints.push_back({handle.head, handle.head, false, {}, handle.name + (handle.type == HandleType::Point ? "" : " head"), true});
    }
    joints[headJoint[h]].handles.push_back(h);
    if (handle.type == HandleType::Point) {
      tailJoint[h] = headJoint[h];
    } else {
      tailJoint[h] = static_cast<int>(joints.size());
      joints.push_back({handle.tail, handle.tail, false, {h}, handle.name + " tail", true});
    }
  }
  const auto reachOf = [&](int h) { return options.sectionReach * aligned.handles[h].radius; };
  // The cross-section radius a bone expects around it (its radius is that fraction of it).
  const auto expectedOf = [&](int h) { return aligned.handles[h].radius / options.radiusFraction; };
  const auto alignedDir = [&](int h) -> Vec3 {
    const Handle& handle = aligned.handles[h];
    const Vec3 d = handle.tail - handle.head;
    return d.norm() > 0.0f ? Vec3(d.normalized()) : up;
  };

  // Snap, parents first.
  std::vector<Motion> motion(count);
  std::vector<Vec3> fittedDir(count, up);
  std::vector<Vec3> fittedHead(count, Vec3::Zero()), fittedTail(count, Vec3::Zero());
  // A head hanging off its parent (a shoulder off the chest) may slide along the parent,
  // from half its length back to a third beyond, to where the bone finds its limb best:
  // a character's proportions differ from the template's (a big head, a short torso).
  const auto slideAttachment = [&](int h, const Vec3& start, const Vec3& guess) -> Vec3 {
    const Handle& handle = aligned.handles[h];
    const int parent = handle.parent;
    const Vec3 along = fittedTail[parent] - fittedHead[parent];
    const float length = (handle.tail - handle.head).norm();
    const float margin = std::min(0.5f * handle.radius, 0.25f * length);
    Vec3 best = start;
    float bestCost = kInf;
    for (float offset : {0.0f, -0.1f, 0.1f, -0.2f, 0.2f, -0.3f, 0.3f, -0.4f, -0.5f}) {
      const Vec3 p = start + offset * along;
      if (!snap.inside(p)) continue;
      float run = 0.0f, cost = 0.0f;
      snap.findDirection(p, guess, length, margin, expectedOf(h), reachOf(h), run, &cost);
      cost += 2.0f * std::abs(offset);
      if (cost < bestCost) bestCost = cost, best = p;
    }
    return best;
  };
  for (int h : order) {
    const Handle& handle = aligned.handles[h];
    const int parent = handle.parent;
    const Motion parentMotion = parent >= 0 ? motion[parent] : Motion{Mat3::Identity(), Vec3::Zero(), Vec3::Zero()};
    const Vec3 guessDir = (parentMotion.rotation * alignedDir(h)).normalized();
    const Vec3 sectionAxis =
        handle.type == HandleType::Point || handle.halfLength() == 0.0f ? (parent >= 0 ? fittedDir[parent] : up) : guessDir;
    Joint& head = joints[headJoint[h]];
    if (!head.placed) {
      // A root is centred in its cross-section; a head hanging off its parent (a hip, a
      // shoulder) keeps its place relative to the parent: centring it would drag it to
      // the middle of the torso it starts in.
      Vec3 p = parent >= 0 ? parentMotion.apply(handle.head) : handle.head;
      snap.bringInside(p, sectionAxis, 0.5f * height, handle.radius);
      // (A root sits in the torso, whose section is wide: it gets twice the reach.)
      if (parent < 0)
        p = snap.centre(p, sectionAxis, 2.0f * reachOf(h), std::max(1, options.centringIterations), expectedOf(h));
      if (parent >= 0 && options.followLimbs && handle.type == HandleType::Ellipsoid && handle.halfLength() > 0.0f)
        p = slideAttachment(h, p, guessDir);
      head.position = p;
      head.placed = true;
      head.centre = parent < 0;
    }
    const Vec3 headPos = joints[headJoint[h]].position;
    if (handle.type == HandleType::Point) {
      fittedHead[h] = fittedTail[h] = headPos;
      motion[h] = {parentMotion.rotation, handle.head, headPos};
      fittedDir[h] = sectionAxis;
      continue;
    }
    const float length = (handle.tail - handle.head).norm();
    const float margin = std::min(0.5f * handle.radius, 0.25f * length);
    Vec3 dir = guessDir;
    float run = length + margin;
    if (options.followLimbs && snap.inside(headPos))
      dir = snap.findDirection(headPos, guessDir, length, margin, expectedOf(h), reachOf(h), run);
    Vec3 tail = headPos + std::clamp(run - margin, 0.0f, length) * dir;
    snap.bringInside(tail, dir, 0.5f * height, handle.radius);
    tail = snap.centre(tail, dir, reachOf(h), std::max(1, options.centringIterations), expectedOf(h));
    joints[tailJoint[h]].position = tail;
    joints[tailJoint[h]].placed = true;
    fittedHead[h] = headPos;
    fittedTail[h] = tail;
    const Vec3 d = tail - headPos;
    // A bone squeezed to under a third of its length says little about where its children point.
    const bool trusted = d.norm() >= 0.3f * length && d.norm() > 1e-6f * height;
    fittedDir[h] = d.norm() > 1e-6f * height ? Vec3(d.normalized()) : guessDir;
    motion[h] = {trusted ? Mat3(Eigen::Quaternionf::FromTwoVectors(alignedDir(h), fittedDir[h]).toRotationMatrix())
                         : parentMotion.rotation,
                 handle.head, headPos};
  }

  for (Joint& joint : joints) joint.placedAt = joint.position;
  // Centring passes over every joint, perpendicular to the bones that meet there.
  const auto currentDir = [&](int h) -> Vec3 {
    const Vec3 d = joints[tailJoint[h]].position - joints[headJoint[h]].position;
    return d.norm() > 1e-6f * height ? Vec3(d.normalized()) : fittedDir[h];
  };
  for (int it = 0; it < options.centringIterations; ++it) {
    for (Joint& joint : joints) {
      if (!joint.centre) continue;
      Vec3 axis = Vec3::Zero();
      float reach = kInf;
      for (int h : joint.handles) {
        const Handle& handle = aligned.handles[h];
        if (handle.type == HandleType::Point)
          axis += handle.parent >= 0 ? currentDir(handle.parent) : up;
        else
          axis += currentDir(h);
        reach = std::min(reach, reachOf(h));
      }
      if (!(axis.norm() > 1e-6f) || !std::isfinite(reach)) continue;
      // In all the passes a joint moves at most one expected cross-section radius.
      const float room = reach / options.sectionReach / options.radiusFraction - (joint.position - joint.placedAt).norm();
      if (room <= 0.0f) continue;
      joint.position = snap.centre(joint.position, axis.normalized(), reach, 1, room);
    }
  }

  // Every joint inside by winding number; one outside gets one more try.
  for (Joint& joint : joints) {
    const auto in = [&](const Vec3& p) { return windingNumber(mesh, p.cast<double>()) > 0.5; };
    if (in(joint.position)) continue;
    Vec3 p = joint.position;
    const int h = joint.handles.front();
    if (snap.bringInside(p, currentDir(h), 0.5f * height, aligned.handles[h].radius) && in(p)) {
      joint.position = p;
      continue;
    }
    result.outside.push_back(joint.label);
  }

  // Write back, and set radii from the cross-sections.
  Rig& fitted = result.rig;
  fitted = aligned;
  for (int h = 0; h < count; ++h) {
    Handle& handle = fitted.handles[h];
    handle.head = joints[headJoint[h]].position;
    handle.tail = handle.type == HandleType::Point ? handle.head : joints[tailJoint[h]].position;
    const Vec3 axis = handle.type == HandleType::Point ? (handle.parent >= 0 ? currentDir(handle.parent) : up) : currentDir(h);
    float sectionRadius = kInf;
    const std::vector<float> at = handle.type == HandleType::Point ? std::vector<float>{0.0f}
                                                                   : std::vector<float>{0.25f, 0.5f, 0.75f};
    for (float f : at) {
      const Vec3 p = handle.head + f * (handle.tail - handle.head);
      if (!snap.inside(p)) continue;
      const Section s = snap.section(p, axis, 1.5f * reachOf(h));
      if (s.closedPairs > 0) sectionRadius = std::min(sectionRadius, s.meanHalfChord);
    }
    if (std::isfinite(sectionRadius) && sectionRadius > 0.0f)
      handle.radius = std::max(options.radiusFraction * sectionRadius, 1e-4f * height);
  }
  validateRig(fitted, where);

  result.joints = static_cast<int>(joints.size());
  for (const Joint& joint : joints)
    if ((joint.position - joint.aligned).norm() > 0.01f * height) ++result.jointsMoved;
  return result;
}

}  // namespace posemls
