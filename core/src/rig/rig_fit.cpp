// fitRig: a template laid into a mesh by the mesh's structure (rig_fit.h). The steps:
// analyse the shape; give each limb chain of the template the extremity of its role and
// side (markers first); map the template's body onto the mesh's (its junctions: where
// the legs meet the body, where the arms and the head do); lay each limb chain along its
// branch at the template's proportions; centre the body's joints in the cross-sections;
// take the radii from the cross-sections; check.

#include "posemls/rig/rig_fit.h"

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <limits>

#include "posemls/base/errors.h"
#include "posemls/mesh/geometry.h"
#include "posemls/rig/rig_ops.h"
#include "rig/fit_internal.h"

namespace posemls {

namespace {

using Vec3 = Eigen::Vector3f;

/// The joints of a chain in order: the first handle's head, then every handle's tail (a
/// point handle: its position).
std::vector<Vec3> chainJoints(const Rig& rig, const std::vector<int>& chain) {
  std::vector<Vec3> joints{rig.handles[std::size_t(chain.front())].head};
  for (int h : chain) joints.push_back(rig.handles[std::size_t(h)].tail);
  return joints;
}

/// Each joint's share of the chain's length from its start (0 ... 1).
std::vector<float> jointFractions(const std::vector<Vec3>& joints) {
  std::vector<float> out(joints.size(), 0.0f);
  for (std::size_t i = 1; i < joints.size(); ++i) out[i] = out[i - 1] + (joints[i] - joints[i - 1]).norm();
  const float total = out.back();
  for (float& f : out) f = total > 0.0f ? f / total : 0.0f;
  if (total <= 0.0f)
    for (std::size_t i = 0; i < out.size(); ++i) out[i] = out.size() > 1 ? float(i) / float(out.size() - 1) : 0.0f;
  return out;
}

/// A polyline measured by arc length.
class Polyline {
 public:
  explicit Polyline(std::vector<Vec3> points) : points_(std::move(points)), arc_(points_.size(), 0.0f) {
    for (std::size_t i = 1; i < points_.size(); ++i) arc_[i] = arc_[i - 1] + (points_[i] - points_[i - 1]).norm();
  }
  float length() const { return arc_.empty() ? 0.0f : arc_.back(); }
  Vec3 at(float s) const {
    if (points_.size() == 1 || s <= 0.0f) return points_.front();
    for (std::size_t i = 1; i < points_.size(); ++i)
      if (s <= arc_[i]) {
        const float span = arc_[i] - arc_[i - 1];
        return span > 0.0f ? Vec3(points_[i - 1] + (s - arc_[i - 1]) / span * (points_[i] - points_[i - 1])) : points_[i];
      }
    return points_.back();
  }
  /// The arc length of the point of the polyline nearest `p`.
  float project(const Vec3& p) const {
    float best = 0.0f, nearest = std::numeric_limits<float>::infinity();
    for (std::size_t i = 1; i < points_.size(); ++i) {
      const float t = segmentParameter(p, points_[i - 1], points_[i]);
      const Vec3 q = points_[i - 1] + t * (points_[i] - points_[i - 1]);
      if ((p - q).norm() < nearest) nearest = (p - q).norm(), best = arc_[i - 1] + t * (arc_[i] - arc_[i - 1]);
    }
    return best;
  }

 private:
  std::vector<Vec3> points_;
  std::vector<float> arc_;
};

/// The template's frame onto the mesh's: the template is Y up, +Z forward, +X left.
Eigen::Matrix3f frameRotation(const CharacterFrame& frame) {
  Eigen::Matrix3f r;
  r.col(0) = frame.left;
  r.col(1) = frame.up;
  r.col(2) = frame.forward;
  return r;
}

/// The user's up axis over the structure's: forward kept as far as it can be.
CharacterFrame frameWithUp(CharacterFrame frame, const Vec3& up) {
  Vec3 forward = frame.forward - frame.forward.dot(up) * up;
  if (forward.norm() < 1e-3f) forward = frame.up - frame.up.dot(up) * up;
  if (forward.norm() < 1e-3f) forward = up.unitOrthogonal();
  frame.up = up;
  frame.forward = forward.normalized();
  frame.left = up.cross(frame.forward).normalized();
  return frame;
}

/// The marker fixing the tip of the chain ending in handle `handle`, or null.
const Vec3* tipMarker(const FitMarkers& markers, const std::string& handle) {
  for (const MarkerMeaning& m : kMarkers)
    if (m.tip && m.handle == handle)
      if (const auto it = markers.points.find(std::string(m.marker)); it != markers.points.end()) return &it->second;
  return nullptr;
}

/// Limb chains to extremities: a tip marker picks the extremity nearest it; otherwise the
/// extremity of the chain's role and side (a centred one when that side has none).
std::vector<int> assignExtremities(const Rig& templ, const std::vector<ChainReport>& chains, const ShapeAnalysis& shape,
                                   const FitMarkers& markers) {
  const bool quadruped = fit_detail::isQuadruped(shape);
  std::vector<int> assigned(chains.size(), -1);
  std::vector<char> taken(shape.extremities.size(), 0);
  const auto nearest = [&](const Vec3& p) {
    int best = -1;
    for (std::size_t i = 0; i < shape.extremities.size(); ++i)
      if (!taken[i] &&
          (best < 0 || (shape.extremities[i].position - p).norm() < (shape.extremities[std::size_t(best)].position - p).norm()))
        best = int(i);
    return best >= 0 && (shape.extremities[std::size_t(best)].position - p).norm() < 0.15f * shape.height ? best : -1;
  };
  for (std::size_t c = 0; c < chains.size(); ++c)
    if (const Vec3* marker = tipMarker(markers, templ.handles[std::size_t(chains[c].handles.back())].name))
      if (const int e = nearest(*marker); e >= 0) assigned[c] = e, taken[std::size_t(e)] = 1;
  for (int pass = 0; pass < 2; ++pass)  // exact sides first, then a centred extremity
    for (std::size_t c = 0; c < chains.size(); ++c) {
      if (assigned[c] >= 0) continue;
      for (std::size_t i = 0; i < shape.extremities.size(); ++i) {
        const Extremity& e = shape.extremities[i];
        if (taken[i] || !fit_detail::roleFits(chains[c].role, e, quadruped)) continue;
        const bool sideFits = chains[c].side == 0 || e.side == chains[c].side || (pass == 1 && e.side == 0);
        if (!sideFits) continue;
        assigned[c] = int(i), taken[i] = 1;
        break;
      }
    }
  return assigned;
}

bool isLimb(ChainRole role) {
  return role == ChainRole::Head || role == ChainRole::Tail || role == ChainRole::Arm || role == ChainRole::Leg;
}

/// Where the template's body meets its limbs, and the mesh's: the mean start of the legs
/// (hind junction) and of the arms and head (front junction), on the symmetry plane.
struct Junctions {
  Vec3 hind = Vec3::Zero(), front = Vec3::Zero();
  bool hasHind = false, hasFront = false;
};

Vec3 ontoPlane(const Vec3& p, const Vec3& normal, const Vec3& point) { return p - normal.dot(p - point) * normal; }

Junctions templateJunctions(const Rig& templ, const std::vector<ChainReport>& chains) {
  Junctions j;
  Vec3 hind = Vec3::Zero(), front = Vec3::Zero();
  int legs = 0, fronts = 0;
  const Vec3 n = templ.symmetry.normal, point = templ.symmetry.offset * n;
  for (const ChainReport& c : chains) {
    const Vec3 start = ontoPlane(templ.handles[std::size_t(c.handles.front())].head, n, point);
    if (c.role == ChainRole::Leg) hind += start, ++legs;
    if (c.role == ChainRole::Arm || c.role == ChainRole::Head) front += start, ++fronts;
  }
  if (legs) j.hind = hind / float(legs), j.hasHind = true;
  if (fronts) j.front = front / float(fronts), j.hasFront = true;
  return j;
}

/// The middle of the body through `p` along `axis`: halfway between the surface the two
/// rays from `p` meet first; from a point outside (under a belly, between the legs), the
/// middle of the first stretch of the body the ray along `axis` crosses; p itself when
/// neither finds one.
Vec3 middleAlong(const TriangleGrid& grid, const Vec3& p, const Vec3& axis) {
  if (!grid.contains(p)) {
    const auto passage = firstPassage(grid, p, axis);
    return passage ? passage->middle() : p;
  }
  const float reach = 2.0f * grid.bounds().diagonal();
  const auto a = grid.firstHit(p, axis, reach), b = grid.firstHit(p, -axis, reach);
  return a && b ? Vec3(p + 0.5f * (a->t - b->t) * axis) : p;
}

/// Moves `p` toward `towards` until it is inside the mesh (a dozen halvings), when it is not.
Vec3 pullInside(const TriangleGrid& grid, Vec3 p, const Vec3& towards) {
  if (grid.contains(p) || !grid.contains(towards)) return p;
  Vec3 in = towards, out = p;
  for (int i = 0; i < 12; ++i) {
    const Vec3 mid = 0.5f * (in + out);
    (grid.contains(mid) ? in : out) = mid;
  }
  return in;
}

/// Where a limb's axis enters the body: its root ring's centre, on along the limb's axis by
/// the ring's radius.
Vec3 insideRoot(const Extremity& e) {
  Vec3 root = e.branch.back().centre;
  if (e.branch.size() < 2) return root;
  const Vec3 inward = root - e.branch[e.branch.size() - 2].centre;
  return inward.norm() > 0.0f ? Vec3(root + e.branch.back().radius * inward.normalized()) : root;
}

/// The mesh's junctions: each limb's root (its branch's last ring) on the symmetry plane,
/// averaged per junction, then moved inside and centred across the body's axis (hind to
/// front): a biped's along forward (its torso stands up), a quadruped's along up (from the
/// belly into the haunch). Centring along the axis itself would put a biped's hips
/// halfway up its torso.
Junctions meshJunctions(const std::vector<ChainReport>& chains, const std::vector<int>& assigned, const ShapeAnalysis& shape,
                        const CharacterFrame& frame, const TriangleGrid& grid) {
  Junctions j;
  Vec3 hind = Vec3::Zero(), front = Vec3::Zero();
  int legs = 0, fronts = 0;
  for (std::size_t c = 0; c < chains.size(); ++c) {
    if (assigned[c] < 0) continue;
    const Extremity& e = shape.extremities[std::size_t(assigned[c])];
    if (e.branch.empty()) continue;
    // A hip lies inside the body above where the leg leaves it (a penguin's stubs start
    // at its belly's underside).
    const Vec3 root =
        ontoPlane(chains[c].role == ChainRole::Leg ? insideRoot(e) : e.branch.back().centre, frame.left, frame.planePoint);
    if (chains[c].role == ChainRole::Leg) hind += root, ++legs;
    if (chains[c].role == ChainRole::Arm || chains[c].role == ChainRole::Head) front += root, ++fronts;
  }
  if (legs) j.hind = hind / float(legs), j.hasHind = true;
  if (fronts) j.front = front / float(fronts), j.hasFront = true;
  Vec3 across = frame.up;
  if (j.hasHind && j.hasFront && (j.front - j.hind).norm() > 1e-3f * shape.height) {
    const Vec3 a = frame.left.cross(j.front - j.hind);
    if (a.norm() > 1e-6f) across = a.normalized();
  }
  const Vec3 inside = grid.contains(shape.centre) ? shape.centre : ontoPlane(shape.centre, frame.left, frame.planePoint);
  const auto centred = [&](const Vec3& root) { return middleAlong(grid, pullInside(grid, root, inside), across); };
  if (j.hasHind) j.hind = centred(j.hind);
  if (j.hasFront) j.front = centred(j.front);
  return j;
}

/// The template's body onto the mesh's: the frame's rotation, bent about the side axis
/// so that the body's axis (hind to front junction) lies along the mesh's, scaled to its
/// length (else to the height), the hind junctions (else the centres) on each other.
struct BodyMap {
  float scale = 1.0f;
  Eigen::Matrix3f rotation = Eigen::Matrix3f::Identity();
  Vec3 translation = Vec3::Zero();
  Vec3 operator()(const Vec3& p) const { return scale * (rotation * p) + translation; }
};

BodyMap bodyMap(const Rig& templ, const Junctions& t, const Junctions& m, const ShapeAnalysis& shape,
                const CharacterFrame& frame) {
  BodyMap map;
  map.rotation = frameRotation(frame);
  float low = std::numeric_limits<float>::infinity(), high = -low;
  Vec3 centre = Vec3::Zero();
  for (const RigHandle& h : templ.handles) {
    low = std::min({low, h.head.y() - h.radius, h.tail.y() - h.radius});
    high = std::max({high, h.head.y() + h.radius, h.tail.y() + h.radius});
    centre += 0.5f * (h.head + h.tail);
  }
  centre /= float(std::max<std::size_t>(templ.handles.size(), 1));
  map.scale = high > low && shape.height > 0.0f ? shape.height / (high - low) : 1.0f;
  Vec3 anchorTemplate = centre, anchorMesh = shape.centre;
  if (t.hasHind && t.hasFront && m.hasHind && m.hasFront) {
    const Vec3 axisT = map.rotation * (t.front - t.hind), axisM = m.front - m.hind;
    if (axisT.norm() > 1e-6f && axisM.norm() > 1e-3f * shape.height) {
      map.scale = axisM.norm() / axisT.norm();
      map.rotation = Eigen::Quaternionf::FromTwoVectors(axisT, axisM).toRotationMatrix() * map.rotation;
    }
  }
  if (t.hasHind && m.hasHind) anchorTemplate = t.hind, anchorMesh = m.hind;
  else if (t.hasFront && m.hasFront)
    anchorTemplate = t.front, anchorMesh = m.front;
  map.translation = anchorMesh - map.scale * (map.rotation * anchorTemplate);
  return map;
}

/// The joint markers that fix joints of `chain`: joint index (0 the chain's start) ->
/// position.
std::vector<std::pair<std::size_t, Vec3>> jointMarkers(const Rig& templ, const std::vector<int>& chain,
                                                       const FitMarkers& markers) {
  std::vector<std::pair<std::size_t, Vec3>> out;
  for (const MarkerMeaning& m : kMarkers) {
    if (m.tip) continue;
    const auto it = markers.points.find(std::string(m.marker));
    if (it == markers.points.end()) continue;
    for (std::size_t k = 0; k < chain.size(); ++k)
      if (templ.handles[std::size_t(chain[k])].name == m.handle) out.emplace_back(m.tail ? k + 1 : k, it->second);
  }
  return out;
}

/// Lays `joints` along `curve` at the template's `fractions`, the fixed joints where
/// their markers are and the others spread between them as in the template.
std::vector<Vec3> layAlong(const Polyline& curve, const std::vector<float>& fractions,
                           std::vector<std::pair<std::size_t, Vec3>> fixed) {
  const std::size_t n = fractions.size();
  fixed.emplace_back(0, curve.at(0.0f));
  fixed.emplace_back(n - 1, curve.at(curve.length()));
  std::sort(fixed.begin(), fixed.end(), [](const auto& a, const auto& b) { return a.first < b.first; });
  fixed.erase(std::unique(fixed.begin(), fixed.end(), [](const auto& a, const auto& b) { return a.first == b.first; }),
              fixed.end());
  std::vector<Vec3> out(n);
  for (std::size_t f = 0; f + 1 < fixed.size(); ++f) {
    const auto& [a, pa] = fixed[f];
    const auto& [b, pb] = fixed[f + 1];
    const float sa = a == 0 ? 0.0f : curve.project(pa), sb = b == n - 1 ? curve.length() : curve.project(pb);
    for (std::size_t i = a; i <= b; ++i) {
      const float share = fractions[b] > fractions[a] ? (fractions[i] - fractions[a]) / (fractions[b] - fractions[a]) : 0.0f;
      out[i] = curve.at(sa + share * (sb - sa));
    }
    out[a] = pa;
    out[b] = pb;
  }
  return out;
}

/// The branch's centreline from the limb's start `start` to a few percent of the branch
/// short of the tip (3%; or to `tip`, where a marker puts it): the curve a limb chain is laid
/// along. The branch (tip first) is walked from the ring after the one nearest `start`.
Polyline limbCurve(const Extremity& e, const Vec3& start, const Vec3* tip) {
  std::vector<Vec3> points{start};
  if (e.branch.empty()) {
    points.push_back(tip ? *tip : e.position);
    return Polyline(std::move(points));
  }
  std::size_t from = 0;
  for (std::size_t i = 1; i < e.branch.size(); ++i)
    if ((e.branch[i].centre - start).norm() < (e.branch[from].centre - start).norm()) from = i;
  // The last ring kept: the one nearest the tip marker, else the first 3% of the branch in.
  std::size_t last = 0;
  if (tip) {
    for (std::size_t i = 1; i < e.branch.size(); ++i)
      if ((e.branch[i].centre - *tip).norm() < (e.branch[last].centre - *tip).norm()) last = i;
  } else {
    while (last + 1 < e.branch.size() && e.branch[last].distance < 0.03f * e.length()) ++last;
  }
  for (std::size_t i = from; i-- > last;) points.push_back(e.branch[i].centre);
  if (points.size() == 1) points.push_back(e.branch[last].centre);
  if (tip) points.push_back(*tip);
  return Polyline(std::move(points));
}

bool hasRole(const ShapeAnalysis& shape, ExtremityRole role) {
  return std::any_of(shape.extremities.begin(), shape.extremities.end(), [&](const Extremity& e) { return e.role == role; });
}

/// From `start` along `direction` to a tenth short of the surface (or to `tip`, a marker):
/// where a head chain goes when the mesh shows no head of its own (a penguin's, a head
/// between two ears).
Polyline toTheSurface(const TriangleGrid& grid, const Vec3& start, const Vec3& direction, const Vec3* tip) {
  if (tip) return Polyline({start, *tip});
  if (direction.norm() <= 0.0f) return Polyline({start});
  const Vec3 d = direction.normalized();
  const auto hit = grid.firstHit(start, d, 2.0f * grid.bounds().diagonal());
  return Polyline({start, hit ? Vec3(start + 0.9f * hit->t * d) : start});
}

/// Points of the segment a-b (five) outside the mesh.
int outsidePoints(const TriangleGrid& grid, const Vec3& a, const Vec3& b) {
  int outside = 0;
  for (int k = 0; k <= 4; ++k) outside += !grid.contains(a + (float(k) / 4.0f) * (b - a));
  return outside;
}

/// Chooses where along `curve` the chain's joints go: each free joint at its template
/// place or up to 30% of the curve either way (the end only back toward the root), the
/// combination whose bones leave the mesh least, then nearest the template's places. A
/// straight bone across a bent limb (a hock, an elbow, a tail hanging from the rump) cuts
/// its corner; another place along the curve does not. Marked joints stay, and joint 0
/// unless `slideStart` (a tail's root may move out along it, off the rump's corner).
std::vector<Vec3> keepBonesInside(const TriangleGrid& grid, const Polyline& curve, std::vector<Vec3> joints,
                                  const std::vector<std::pair<std::size_t, Vec3>>& fixed, bool slideStart = false) {
  struct Candidate {
    Vec3 p;
    float arc, shift;
  };
  const std::size_t n = joints.size();
  const float length = curve.length();
  if (n < 2 || length <= 0.0f) return joints;
  std::vector<std::vector<Candidate>> candidates(n);
  for (std::size_t i = 0; i < n; ++i) {
    const float s0 = curve.project(joints[i]);
    const bool pinned =
        (i == 0 && !slideStart) || std::any_of(fixed.begin(), fixed.end(), [&](const auto& f) { return f.first == i; });
    if (pinned) {
      candidates[i].push_back({joints[i], s0, 0.0f});
      continue;
    }
    const bool end = i + 1 == n;
    for (int k = end || i == 0 ? 0 : -6; k <= 6; ++k) {  // the end only back, a sliding start only out
      const float shift = end ? -0.025f * float(k) : 0.05f * float(k);
      const float s = std::clamp(s0 + shift * length, 0.0f, length);
      candidates[i].push_back({k == 0 ? joints[i] : curve.at(s), s, std::abs(shift)});
    }
  }
  // Dynamic programming over consecutive pairs: a bone's cost is its points outside.
  const float kInfinity = std::numeric_limits<float>::infinity();
  std::vector<std::vector<float>> cost(n);
  std::vector<std::vector<int>> from(n);
  cost[0].assign(candidates[0].size(), 0.0f);
  for (std::size_t i = 1; i < n; ++i) {
    cost[i].assign(candidates[i].size(), kInfinity);
    from[i].assign(candidates[i].size(), 0);
    for (std::size_t c = 0; c < candidates[i].size(); ++c)
      for (std::size_t b = 0; b < candidates[i - 1].size(); ++b) {
        const Candidate &prev = candidates[i - 1][b], &here = candidates[i][c];
        if (!(cost[i - 1][b] < kInfinity) || (candidates[i].size() > 1 && here.arc <= prev.arc)) continue;
        const float total = cost[i - 1][b] + float(outsidePoints(grid, prev.p, here.p)) + 0.1f * here.shift;
        if (total < cost[i][c]) cost[i][c] = total, from[i][c] = int(b);
      }
  }
  int chosen = int(std::min_element(cost[n - 1].begin(), cost[n - 1].end()) - cost[n - 1].begin());
  if (!(cost[n - 1][std::size_t(chosen)] < kInfinity)) return joints;
  for (std::size_t i = n; i-- > 0;) {
    joints[i] = candidates[i][std::size_t(chosen)].p;
    if (i > 0) chosen = from[i][std::size_t(chosen)];
  }
  return joints;
}

/// The ring radius of `e`'s branch nearest `p`.
float ringRadiusNear(const Extremity& e, const Vec3& p) {
  float best = 0.0f, nearest = std::numeric_limits<float>::infinity();
  for (const BranchSample& s : e.branch)
    if ((s.centre - p).norm() < nearest) nearest = (s.centre - p).norm(), best = s.radius;
  return best;
}

void setHandle(RigHandle& h, const Vec3& head, const Vec3& tail) {
  h.head = head;
  h.tail = h.type == HandleType::Point ? head : tail;
}

}  // namespace

SymmetryPlane symmetryPlaneOf(const CharacterFrame& frame) { return {frame.left, frame.left.dot(frame.planePoint)}; }

FitResult fitRig(const Rig& templateRig, const Mesh& mesh, const FitOptions& options) {
  validateRig(templateRig, "template '" + templateRig.name + "'");
  if (templateRig.handles.empty()) throw RigError("template '" + templateRig.name + "': has no handles to fit");
  if (!(options.radiusFraction > 0.0f) || !std::isfinite(options.radiusFraction))
    throw RigError("fitting rig '" + templateRig.name + "': the radius fraction must be a positive number");
  FitResult result;
  const ShapeAnalysis shape = analyseShape(mesh, options.shape);
  result.shapeProblem = shape.problem;
  result.frame = options.up ? frameWithUp(shape.frame, upVector(*options.up)) : shape.frame;
  const CharacterFrame& frame = result.frame;
  const TriangleGrid grid(mesh);
  const std::vector<ChainReport> chains = rigChains(templateRig);
  const std::vector<int> assigned = shape.problem.empty() ? assignExtremities(templateRig, chains, shape, options.markers)
                                                          : std::vector<int>(chains.size(), -1);

  // The body: mapped by the junctions, a groin marker moving the hind one.
  Junctions meshJ = meshJunctions(chains, assigned, shape, frame, grid);
  if (const auto groin = options.markers.points.find("groin"); groin != options.markers.points.end())
    meshJ.hind = ontoPlane(groin->second, frame.left, frame.planePoint), meshJ.hasHind = true;
  const BodyMap map = bodyMap(templateRig, templateJunctions(templateRig, chains), meshJ, shape, frame);
  Rig& rig = result.rig = templateRig;
  for (RigHandle& h : rig.handles) setHandle(h, map(h.head), map(h.tail));
  for (RigHandle& h : rig.handles) h.radius = std::max(templateRig.handles.size() ? h.radius * map.scale : h.radius, 1e-6f);
  rig.symmetry = symmetryPlaneOf(frame);

  // A head the mesh does not set off from its body: straight up to the top.
  const bool headless = shape.problem.empty() && !hasRole(shape, ExtremityRole::Head);
  for (std::size_t c = 0; c < chains.size(); ++c) {
    const ChainReport& chain = chains[c];
    if (chain.role != ChainRole::Head || assigned[c] >= 0 || !headless) continue;
    RigHandle &first = rig.handles[std::size_t(chain.handles.front())], &last = rig.handles[std::size_t(chain.handles.back())];
    const Vec3 start = pullInside(grid, first.head, shape.centre);
    const Vec3* tip = tipMarker(options.markers, last.name);
    const Polyline curve = toTheSurface(grid, start, last.tail - first.head, tip);
    if (curve.length() <= 0.0f) continue;
    const auto fixed = jointMarkers(templateRig, chain.handles, options.markers);
    const std::vector<Vec3> joints = layAlong(curve, jointFractions(chainJoints(templateRig, chain.handles)), fixed);
    for (std::size_t k = 0; k < chain.handles.size(); ++k) {
      RigHandle& h = rig.handles[std::size_t(chain.handles[k])];
      setHandle(h, joints[k], joints[k + 1]);
      const float section = sectionRadius(grid, 0.5f * (h.head + h.tail), (h.tail - h.head).normalized(), shape.height, 0.0f);
      if (section > 0.0f) h.radius = options.radiusFraction * section;
    }
  }

  // The limbs: along their branches.
  for (std::size_t c = 0; c < chains.size(); ++c) {
    const ChainReport& chain = chains[c];
    if (!isLimb(chain.role) || assigned[c] < 0) continue;
    const Extremity& e = shape.extremities[std::size_t(assigned[c])];
    const std::vector<float> fractions = jointFractions(chainJoints(templateRig, chain.handles));
    // Where the body map put the chain's start, inside the body (toward the limb's root);
    // a tail's at its own root, just inside the rump (the map's hips may be far from it).
    const Vec3 mapped = rig.handles[std::size_t(chain.handles.front())].head;
    const Vec3 start = chain.role == ChainRole::Tail && e.branch.size() >= 2
                           ? pullInside(grid, insideRoot(e), mapped)
                           : pullInside(grid, mapped, e.branch.empty() ? shape.centre : e.branch.back().centre);
    const Vec3* tip = tipMarker(options.markers, rig.handles[std::size_t(chain.handles.back())].name);
    const Polyline curve = limbCurve(e, start, tip);
    if (curve.length() <= 0.0f) continue;
    const auto fixed = jointMarkers(templateRig, chain.handles, options.markers);
    const std::vector<Vec3> joints =
        keepBonesInside(grid, curve, layAlong(curve, fractions, fixed), fixed, chain.role == ChainRole::Tail);
    for (std::size_t k = 0; k < chain.handles.size(); ++k) {
      RigHandle& h = rig.handles[std::size_t(chain.handles[k])];
      setHandle(h, joints[k], joints[k + 1]);
      const float ring = ringRadiusNear(e, 0.5f * (h.head + h.tail));
      if (ring > 0.0f) h.radius = options.radiusFraction * ring;
    }
  }
  // A handle hanging off a limb (a finger, a heel point) follows its parent's head.
  for (const ChainReport& chain : chains) {
    const int parent = rig.handles[std::size_t(chain.handles.front())].parent;
    if (isLimb(chain.role) || parent < 0) continue;
    const RigHandle& was = templateRig.handles[std::size_t(parent)];
    const RigHandle& now = rig.handles[std::size_t(parent)];
    if (map(was.head).isApprox(now.head) && map(was.tail).isApprox(now.tail)) continue;  // the parent kept the body map
    const Vec3 shift = now.tail - map(was.tail);
    for (int h : chain.handles)
      setHandle(rig.handles[std::size_t(h)], rig.handles[std::size_t(h)].head + shift, rig.handles[std::size_t(h)].tail + shift);
  }
  // The body's joints: centred in their cross-sections, inside the mesh, radii from them.
  const Vec3 centre = grid.contains(shape.centre) ? shape.centre : boundingBox(mesh.positions).center();
  for (std::size_t c = 0; c < chains.size(); ++c) {
    if (isLimb(chains[c].role) && assigned[c] >= 0) continue;
    for (int index : chains[c].handles) {
      RigHandle& h = rig.handles[std::size_t(index)];
      const Vec3 axis = (h.tail - h.head).norm() > 0.0f ? Vec3((h.tail - h.head).normalized()) : frame.up;
      const float reach = 0.6f * std::max(shape.height, 1e-6f);
      Vec3 head = pullInside(grid, h.head, centre), tail = pullInside(grid, h.tail, centre);
      // Across the bone in the symmetry plane: a biped's upright spine centred front to
      // back, a quadruped's level one belly to back.
      const Vec3 crossing = frame.left.cross(axis);
      const Vec3 across = crossing.norm() > 0.3f ? Vec3(crossing.normalized()) : frame.up;
      for (Vec3* p : {&head, &tail}) *p = middleAlong(grid, middleAlong(grid, *p, frame.left), across);
      // A glued head moves with its parent's tail.
      if (h.parent >= 0 && templateRig.handles[std::size_t(index)].head.isApprox(templateRig.handles[std::size_t(h.parent)].tail))
        head = rig.handles[std::size_t(h.parent)].tail;
      setHandle(h, head, tail);
      const float section = sectionRadius(grid, 0.5f * (h.head + h.tail), axis, reach, 0.0f);
      if (section > 0.0f) h.radius = options.radiusFraction * section;
    }
  }
  validateRig(rig, "fitted rig '" + rig.name + "'");

  // The check, and what is left over.
  result.chains = checkRigChains(rig, shape, grid);
  std::vector<char> used(shape.extremities.size(), 0);
  for (std::size_t c = 0; c < chains.size(); ++c) {
    if (assigned[c] >= 0) {
      used[std::size_t(assigned[c])] = 1;
    } else if (isLimb(chains[c].role) && shape.problem.empty() && !(headless && chains[c].role == ChainRole::Head)) {
      ChainReport& report = result.chains[c];
      report.status = ChainStatus::Failed;
      report.problems.insert(report.problems.begin(),
                             std::string("no limb found for it: the mesh has no free ") + chainRoleName(chains[c].role) +
                                 " extremity" + (chains[c].side ? (chains[c].side > 0 ? " on the left" : " on the right") : ""));
      result.unmatched.push_back("chain '" + chains[c].name + "' (" + chainRoleName(chains[c].role) + ") found no limb");
    }
  }
  for (std::size_t i = 0; i < shape.extremities.size(); ++i)
    if (!used[i] && shape.extremities[i].role != ExtremityRole::Other) {
      const Vec3& p = shape.extremities[i].position;
      char where[96];
      std::snprintf(where, sizeof where, " at (%.3g, %.3g, %.3g)", double(p.x()), double(p.y()), double(p.z()));
      result.unmatched.push_back("the mesh's " + fit_detail::describe(shape.extremities[i]) + where +
                                 " has no chain in the template");
    }
  return result;
}

}  // namespace posemls
