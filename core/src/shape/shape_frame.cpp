// A shape's frame from its structure: up from the ground its feet stand on, the side axis
// from its mirror symmetry, forward toward its head (a quadruped's thicker end) or its
// toes (a biped's); then each extremity's role, side and front.

#include <Eigen/Eigenvalues>
#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <numbers>
#include <unordered_map>

#include "shape/shape_internal.h"

namespace posemls::shape_detail {

namespace {

using Vec3 = Eigen::Vector3f;

/// About `count` directions spread evenly over the sphere (a Fibonacci lattice), and the
/// six axes.
std::vector<Vec3> sphereDirections(int count) {
  std::vector<Vec3> out = {Vec3::UnitX(), -Vec3::UnitX(), Vec3::UnitY(), -Vec3::UnitY(), Vec3::UnitZ(), -Vec3::UnitZ()};
  const float golden = float(std::numbers::pi) * (3.0f - std::sqrt(5.0f));
  for (int i = 0; i < count; ++i) {
    const float y = 1.0f - 2.0f * (float(i) + 0.5f) / float(count);
    const float r = std::sqrt(std::max(0.0f, 1.0f - y * y));
    out.emplace_back(r * std::cos(golden * float(i)), y, r * std::sin(golden * float(i)));
  }
  return out;
}

/// Whether `point` lies inside the convex hull of `points` (2D), by at least `margin`.
bool insideHull(std::vector<Eigen::Vector2f> points, const Eigen::Vector2f& point, float margin) {
  if (points.size() < 3) return false;
  std::sort(points.begin(), points.end(), [](const auto& a, const auto& b) { return a.x() < b.x() || (a.x() == b.x() && a.y() < b.y()); });
  const auto cross = [](const Eigen::Vector2f& o, const Eigen::Vector2f& a, const Eigen::Vector2f& b) {
    return (a - o).x() * (b - o).y() - (a - o).y() * (b - o).x();
  };
  std::vector<Eigen::Vector2f> hull(2 * points.size());
  std::size_t k = 0;
  for (const auto& p : points) {  // Andrew's monotone chain
    while (k >= 2 && cross(hull[k - 2], hull[k - 1], p) <= 0.0f) --k;
    hull[k++] = p;
  }
  for (std::size_t i = points.size() - 1, lower = k + 1; i-- > 0;) {
    while (k >= lower && cross(hull[k - 2], hull[k - 1], points[i]) <= 0.0f) --k;
    hull[k++] = points[i];
  }
  hull.resize(k - 1);
  if (hull.size() < 3) return false;
  for (std::size_t i = 0; i < hull.size(); ++i) {
    const Eigen::Vector2f edge = hull[(i + 1) % hull.size()] - hull[i];
    const float length = edge.norm();
    if (!(length > 0.0f)) continue;
    if (cross(hull[i], hull[(i + 1) % hull.size()], point) / length < margin) return false;
  }
  return true;
}

struct Body {
  std::vector<Vec3> points;   ///< the body's nodes
  Vec3 centreOfMass = Vec3::Zero();
  float extent = 0.0f;        ///< the largest extent along any direction tried
  /// Up to 20,000 of the mesh's facets: centroid and normal times area (either winding).
  std::vector<std::pair<Vec3, Vec3>> facets;
  float area = 0.0f;          ///< the sampled facets' area
};

void sampleFacets(const Mesh& mesh, Body& body) {
  const std::size_t stride = std::max<std::size_t>(1, mesh.triangles.size() / 20000);
  for (std::size_t i = 0; i < mesh.triangles.size(); i += stride) {
    const Triangle& t = mesh.triangles[i];
    const Vec3 &a = mesh.positions[t[0]], &b = mesh.positions[t[1]], &c = mesh.positions[t[2]];
    const Vec3 normal = 0.5f * (b - a).cross(c - a);
    if (!normal.allFinite() || !(normal.norm() > 0.0f)) continue;
    body.facets.emplace_back((a + b + c) / 3.0f, normal);
    body.area += normal.norm();
  }
}

Body bodyOf(const ShapeAnalysis& shape) {
  Body body;
  Eigen::Vector3d sum = Eigen::Vector3d::Zero();
  double weight = 0.0;
  for (std::size_t i = 0; i < shape.graph.nodeCount(); ++i) {
    if (!shape.inBody[i]) continue;
    body.points.push_back(shape.graph.positions[i]);
    sum += double(shape.graph.weight[i]) * shape.graph.positions[i].cast<double>();
    weight += shape.graph.weight[i];
  }
  if (weight > 0.0) body.centreOfMass = (sum / weight).cast<float>();
  return body;
}

/// How well `up` stands the shape on its feet: extremities on the ground (up to four),
/// the centre of mass above the support, the shape tall along up, and a little for the
/// file's own axes (a Y-up file reads +Y where the structure leaves it open).
struct Stance {
  float score = 0.0f;
  int groundTips = 0;
  float height = 0.0f;
  bool stable = false;
  float tallness = 0.0f, massHeight = 0.0f, soles = 0.0f;
};

Stance stanceOf(const ShapeAnalysis& shape, const Body& body, const Vec3& up) {
  float low = std::numeric_limits<float>::infinity(), high = -low;
  for (const Vec3& p : body.points) low = std::min(low, up.dot(p)), high = std::max(high, up.dot(p));
  Stance stance;
  stance.height = high - low;
  if (!(stance.height > 0.0f)) return stance;
  // Each foot on the ground counts as much as its leg rises from it: a standing leg
  // straight up, a claw or an ear touching the ground from the side little.
  std::vector<float> legs;
  for (const Extremity& tip : shape.extremities) {
    if (up.dot(tip.position) - low >= 0.06f * stance.height) continue;
    ++stance.groundTips;
    float rise = 0.5f;
    if (tip.branch.size() >= 2) {
      const Vec3 toward = tip.branch.back().centre - tip.position;  // to where the limb meets the body
      if (toward.norm() > 0.0f) rise = std::max(0.0f, up.dot(toward.normalized()));
    }
    legs.push_back(rise);
  }
  std::sort(legs.rbegin(), legs.rend());
  float ground = 0.0f;
  for (std::size_t i = 0; i < legs.size() && i < 4; ++i) ground += legs[i];
  Vec3 u = up.unitOrthogonal(), v = up.cross(u);
  std::vector<Eigen::Vector2f> support;
  for (const Vec3& p : body.points)
    if (up.dot(p) - low < 0.03f * stance.height) support.emplace_back(u.dot(p), v.dot(p));
  const bool stable = insideHull(support, {u.dot(body.centreOfMass), v.dot(body.centreOfMass)}, 0.0f);
  const float tallness = body.extent > 0.0f ? stance.height / body.extent : 0.0f;
  const float massHeight = (up.dot(body.centreOfMass) - low) / stance.height;
  // Soles: facets at the bottom facing the ground (a hand's claws and an ear's tip have few).
  float soles = 0.0f;
  for (const auto& [centre, normal] : body.facets)
    if (up.dot(centre) - low < 0.03f * stance.height && std::abs(up.dot(normal)) > 0.7f * normal.norm()) soles += normal.norm();
  const float soleScore = body.area > 0.0f ? 1.5f * std::min(1.0f, 30.0f * soles / body.area) : 0.0f;
  // Files are drawn along their axes: where the structure leaves two ups open, an axis wins.
  const float axis = up.cwiseAbs().maxCoeff() > std::cos(5.0f * float(std::numbers::pi) / 180.0f) ? 0.5f : 0.0f;
  stance.score =
      ground + (stable ? 0.75f : 0.0f) + tallness + 1.5f * massHeight + soleScore + axis;
  stance.stable = stable, stance.tallness = tallness, stance.massHeight = massHeight, stance.soles = soleScore;
  return stance;
}

/// `up` made exactly perpendicular to the ground its feet stand on: the plane through three
/// or more feet (least squares), the line through two; then a coordinate axis when within
/// 8 degrees of one (a file drawn upright).
Vec3 refineUp(const ShapeAnalysis& shape, const Vec3& up, float height) {
  float low = std::numeric_limits<float>::infinity();
  for (std::size_t i = 0; i < shape.graph.nodeCount(); ++i)
    if (shape.inBody[i]) low = std::min(low, up.dot(shape.graph.positions[i]));
  std::vector<Vec3> feet;
  for (const Extremity& tip : shape.extremities)
    if (up.dot(tip.position) - low < 0.06f * height) feet.push_back(tip.position);
  Vec3 refined = up;
  if (feet.size() >= 3) {
    Vec3 mean = Vec3::Zero();
    for (const Vec3& f : feet) mean += f;
    mean /= float(feet.size());
    Eigen::Matrix3f scatter = Eigen::Matrix3f::Zero();
    for (const Vec3& f : feet) scatter += (f - mean) * (f - mean).transpose();
    const Eigen::SelfAdjointEigenSolver<Eigen::Matrix3f> solver(scatter);
    Vec3 normal = solver.eigenvectors().col(0);
    if (normal.dot(up) < 0.0f) normal = -normal;
    if (normal.dot(up) > std::cos(25.0f * float(std::numbers::pi) / 180.0f)) refined = normal.normalized();
  } else if (feet.size() == 2 && (feet[1] - feet[0]).norm() > 0.0f) {
    const Vec3 e = (feet[1] - feet[0]).normalized();
    const Vec3 candidate = up - up.dot(e) * e;
    if (candidate.norm() > 0.5f) refined = candidate.normalized();
  }
  int axis = 0;
  refined.cwiseAbs().maxCoeff(&axis);
  if (std::abs(refined[axis]) > std::cos(8.0f * float(std::numbers::pi) / 180.0f)) {
    Vec3 snapped = Vec3::Zero();
    snapped[axis] = refined[axis] > 0.0f ? 1.0f : -1.0f;
    return snapped;
  }
  return refined;
}

/// The nearest body node to `p` within two grid cells, as a distance (or `cap`).
class NodeGrid {
 public:
  NodeGrid(const std::vector<Vec3>& points, float cell) : points_(points), cell_(cell) {
    for (std::uint32_t i = 0; i < points.size(); ++i) cells_[key(cellOf(points[i]))].push_back(i);
  }
  float nearest(const Vec3& p, float cap) const {
    const Eigen::Vector3i c = cellOf(p);
    float best = cap;
    for (int dx = -1; dx <= 1; ++dx)
      for (int dy = -1; dy <= 1; ++dy)
        for (int dz = -1; dz <= 1; ++dz) {
          const auto it = cells_.find(key(c + Eigen::Vector3i(dx, dy, dz)));
          if (it == cells_.end()) continue;
          for (std::uint32_t i : it->second) best = std::min(best, (points_[i] - p).norm());
        }
    return best;
  }

 private:
  Eigen::Vector3i cellOf(const Vec3& p) const { return (p / cell_).array().floor().cast<int>(); }
  static std::int64_t key(const Eigen::Vector3i& c) {
    return (std::int64_t(c.x()) * 73856093) ^ (std::int64_t(c.y()) * 19349663) ^ (std::int64_t(c.z()) * 83492791);
  }
  const std::vector<Vec3>& points_;
  float cell_;
  std::unordered_map<std::int64_t, std::vector<std::uint32_t>> cells_;
};

/// How well the extremities pair off across the plane (normal n through `point`): each
/// tip off the plane whose mirror image lands on another tip adds its distance from the
/// plane, one whose image lands on none costs. A T-pose is nearly as symmetric front to
/// back as left to right; only across the sagittal plane do its hands pair off.
float tipPairing(const std::vector<Extremity>& tips, const Vec3& n, const Vec3& point, float height) {
  float score = 0.0f;
  for (const Extremity& tip : tips) {
    const float distance = n.dot(tip.position - point);
    if (std::abs(distance) < 0.05f * height) continue;
    const Vec3 image = tip.position - 2.0f * distance * n;
    float nearest = std::numeric_limits<float>::infinity();
    for (const Extremity& other : tips)
      if (&other != &tip) nearest = std::min(nearest, (other.position - image).norm());
    score += nearest < 0.12f * height ? std::abs(distance) / height : -0.3f;
  }
  return score;
}

/// `point` moved along `n` to the mean middle of the extremities that pair off across the
/// plane (a left and a right foot), so that the plane halves them.
Vec3 planeThroughPairs(const std::vector<Extremity>& tips, const Vec3& n, const Vec3& point, float height) {
  double offset = 0.0;
  int pairs = 0;
  for (const Extremity& tip : tips) {
    const float distance = n.dot(tip.position - point);
    if (std::abs(distance) < 0.05f * height) continue;
    const Vec3 image = tip.position - 2.0f * distance * n;
    for (const Extremity& other : tips)
      if (&other != &tip && (other.position - image).norm() < 0.12f * height) {
        offset += 0.5 * double(n.dot(tip.position + other.position) - 2.0f * n.dot(point));
        ++pairs;
        break;
      }
  }
  return pairs ? Vec3(point + float(offset / pairs) * n) : point;
}

/// The unit normal, perpendicular to `up`, of the plane the body is most nearly mirror
/// symmetric about (through `point`): 36 directions over half a turn, each scored by its
/// extremities' pairing and by how far the reflected nodes land from the body.
Vec3 symmetryNormal(const Body& body, const std::vector<Extremity>& tips, const Vec3& up, float cell, float height,
                    const Vec3& point) {
  const NodeGrid grid(body.points, 2.0f * cell);
  const std::size_t stride = std::max<std::size_t>(1, body.points.size() / 1500);
  const Vec3 u = up.unitOrthogonal(), v = up.cross(u);
  const float cap = 2.0f * cell;
  Vec3 best = u;
  float bestScore = -std::numeric_limits<float>::infinity();
  for (int k = 0; k < 36; ++k) {
    const float angle = float(std::numbers::pi) * float(k) / 36.0f;
    const Vec3 n = std::cos(angle) * u + std::sin(angle) * v;
    const float offset = n.dot(point);
    double sum = 0.0;
    std::size_t count = 0;
    for (std::size_t i = 0; i < body.points.size(); i += stride, ++count) {
      const Vec3& p = body.points[i];
      sum += grid.nearest(p - 2.0f * (n.dot(p) - offset) * n, cap);
    }
    const float error = count ? float(sum / double(count)) / cap : 1.0f;  // 0 mirror-perfect, 1 nothing lands near
    const float score = tipPairing(tips, n, point, height) - 2.0f * error;
    if (score > bestScore) bestScore = score, best = n;
  }
  return best;
}

/// The mean horizontal offset, along `axis`, of each foot's tip from its ankle (the ring
/// about `ankle` up its branch): toes point forward.
float toeDirection(const ShapeAnalysis& shape, const std::vector<int>& feet, const Vec3& axis, float ankle) {
  float sum = 0.0f;
  for (int f : feet) {
    const Extremity& foot = shape.extremities[std::size_t(f)];
    for (const BranchSample& s : foot.branch)
      if (s.distance >= ankle) {
        sum += axis.dot(foot.position - s.centre);
        break;
      }
  }
  return feet.empty() ? 0.0f : sum / float(feet.size());
}

}  // namespace

void orientShape(ShapeAnalysis& shape, const Mesh& mesh) {
  CharacterFrame& frame = shape.frame;
  Body body = bodyOf(shape);
  if (body.points.empty()) return;
  sampleFacets(mesh, body);
  const std::vector<Vec3> directions = sphereDirections(400);
  for (const Vec3& d : directions) {
    float low = std::numeric_limits<float>::infinity(), high = -low;
    for (const Vec3& p : body.points) low = std::min(low, d.dot(p)), high = std::max(high, d.dot(p));
    body.extent = std::max(body.extent, high - low);
  }

  // Up: the best stance among the file's six axes (files are drawn along their axes),
  // unless a direction between them stands clearly better (a mesh turned askew). The
  // confidence is its margin over the best one more than 30 degrees away.
  std::vector<Stance> stances;
  std::size_t best = 0, bestOffAxis = 6;
  for (std::size_t i = 0; i < directions.size(); ++i) {
    stances.push_back(stanceOf(shape, body, directions[i]));
    if (i < 6 && stances[i].score > stances[best].score) best = i;
    if (i >= 6 && (bestOffAxis == 6 || stances[i].score > stances[bestOffAxis].score)) bestOffAxis = i;
  }
  if (bestOffAxis < directions.size() && stances[bestOffAxis].score > stances[best].score + 1.5f) best = bestOffAxis;
  Vec3 up = directions[best];
  float rival = 0.0f;
  for (std::size_t i = 0; i < directions.size(); ++i)
    if (directions[i].dot(up) < std::cos(30.0f * float(std::numbers::pi) / 180.0f)) rival = std::max(rival, stances[i].score);
  up = refineUp(shape, up, stances[best].height);
  const Stance stance = stanceOf(shape, body, up);
  frame.upConfidence = stance.score > 0.0f ? std::clamp((stance.score - rival) / stance.score * 2.0f, 0.0f, 1.0f) : 0.0f;
  if (stance.groundTips < 2) frame.upConfidence *= 0.5f;  // no feet to stand on: a guess
  frame.groundTips = stance.groundTips;
  shape.height = stance.height;
  frame.up = up;

  // The symmetry plane contains up; its normal is the side axis.
  Vec3 point = body.centreOfMass;
  const Vec3 side = symmetryNormal(body, shape.extremities, up, shape.graph.cellSize, shape.height, point);
  point = planeThroughPairs(shape.extremities, side, point, shape.height);
  frame.planePoint = point;
  const Vec3 along = side.cross(up);  // forward up to its sign

  // Which extremities stand on the ground, which lie on the symmetry plane.
  float low = std::numeric_limits<float>::infinity();
  for (const Vec3& p : body.points) low = std::min(low, up.dot(p));
  const float h = shape.height;
  std::vector<int> feet, axial, lateral;
  for (std::size_t i = 0; i < shape.extremities.size(); ++i) {
    const Extremity& tip = shape.extremities[i];
    const float aside = std::abs(side.dot(tip.position - point));
    if (up.dot(tip.position) - low < 0.06f * h) feet.push_back(int(i));
    else if (aside < 0.08f * h) axial.push_back(int(i));
    else if (aside >= 0.1f * h) lateral.push_back(int(i));
  }

  // Forward's sign: toward a quadruped's head (its thicker end), a biped's toes.
  float sign = 0.0f;
  int head = -1;
  if (feet.size() >= 3 && !axial.empty()) {
    for (int a : axial)
      if (head < 0 || shape.extremities[std::size_t(a)].thickness() > shape.extremities[std::size_t(head)].thickness()) head = a;
    const float ahead = along.dot(shape.extremities[std::size_t(head)].position - body.centreOfMass);
    sign = ahead >= 0.0f ? 1.0f : -1.0f;
    float other = 0.0f;
    for (int a : axial)
      if (a != head && along.dot(shape.extremities[std::size_t(a)].position - body.centreOfMass) * ahead < 0.0f)
        other = std::max(other, shape.extremities[std::size_t(a)].thickness());
    const float thick = shape.extremities[std::size_t(head)].thickness();
    frame.forwardConfidence = other > 0.0f ? std::clamp(1.0f - other / thick, 0.0f, 1.0f) : 0.5f;
    // The head's tip is its front one (a horse's nose, not its ears).
    for (int a : axial)
      if (sign * along.dot(shape.extremities[std::size_t(a)].position - shape.extremities[std::size_t(head)].position) > 0.0f &&
          up.dot(shape.extremities[std::size_t(a)].position) - low > 0.3f * h)
        head = a;
  } else if (!feet.empty()) {
    const float toes = toeDirection(shape, feet, along, 0.08f * h);
    sign = toes >= 0.0f ? 1.0f : -1.0f;
    frame.forwardConfidence = std::clamp(std::abs(toes) / (0.04f * h), 0.0f, 1.0f);
  } else {
    sign = 1.0f;
  }
  frame.forward = (sign * along).normalized();
  frame.left = up.cross(frame.forward).normalized();

  // Roles, sides and fronts.
  for (Extremity& tip : shape.extremities) {
    const float s = frame.left.dot(tip.position - point);
    tip.side = s > 0.02f * h ? 1 : s < -0.02f * h ? -1 : 0;
    tip.front = frame.forward.dot(tip.position - body.centreOfMass) > 0.0f;
  }
  for (int f : feet) shape.extremities[std::size_t(f)].role = ExtremityRole::Foot;
  if (feet.size() >= 3) {
    if (head >= 0) shape.extremities[std::size_t(head)].role = ExtremityRole::Head;
    int tail = -1;
    for (int a : axial)
      if (a != head && !shape.extremities[std::size_t(a)].front && (tail < 0 || a < tail)) tail = a;
    if (tail >= 0) shape.extremities[std::size_t(tail)].role = ExtremityRole::Tail;
  } else {
    // A biped: the highest tip on the plane, in the upper part, is the head (none where the
    // head is not set off from the body, or stands between ears); the strongest lateral
    // tip on each side a hand (not a spur at the elbow, which may stand out further).
    for (int a : axial)
      if (up.dot(shape.extremities[std::size_t(a)].position) - low > 0.6f * h &&
          (head < 0 || up.dot(shape.extremities[std::size_t(a)].position) > up.dot(shape.extremities[std::size_t(head)].position)))
        head = a;
    if (head >= 0) shape.extremities[std::size_t(head)].role = ExtremityRole::Head;
    for (int sideSign : {1, -1}) {
      int hand = -1;
      for (int l : lateral) {
        const Extremity& tip = shape.extremities[std::size_t(l)];
        if (tip.side != sideSign || tip.role != ExtremityRole::Other) continue;
        if (hand < 0 || tip.strength > shape.extremities[std::size_t(hand)].strength) hand = l;
      }
      if (hand >= 0) shape.extremities[std::size_t(hand)].role = ExtremityRole::Hand;
    }
    for (int a : axial) {
      Extremity& tip = shape.extremities[std::size_t(a)];
      if (a != head && tip.role == ExtremityRole::Other && !tip.front && up.dot(tip.position) - low < 0.5f * h)
        tip.role = ExtremityRole::Tail;
    }
  }
  for (Extremity& tip : shape.extremities)
    if (tip.role == ExtremityRole::Foot && feet.size() < 3) tip.front = false;  // a biped's feet are not fore or hind
}

}  // namespace posemls::shape_detail
