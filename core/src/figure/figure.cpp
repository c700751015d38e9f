#include "posemls/figure/figure.h"

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <exception>
#include <functional>
#include <limits>
#include <mutex>
#include <stdexcept>
#include <string>
#include <thread>

#include "figure/marching_cubes.h"

namespace posemls {

namespace {

using Eigen::Matrix3f;
using Eigen::Vector3f;

constexpr float kHeight = 1.8f;                           // the figure's design height, which sets the cell size
constexpr int kMinResolution = 64, kMaxResolution = 400;  // see FigureOptions::resolution
// A bound on the field's slope for narrow-band sampling: the round cones and the sole
// cut are exact distances (slope 1) and smooth-min keeps that, but the ellipsoid
// estimate steepens away from its surface (up to ~1.9 measured); 3 leaves a margin.
constexpr float kLipschitz = 3.0f;

/// Polynomial smooth minimum: min(a, b) with the corner rounded over a width of `k`.
/// Its gradient is a convex combination of the two, so it keeps distances 1-Lipschitz.
/// `quarterOverK` is 0.25 / k, precomputed: evaluation is a chain of these, and a
/// division in it would dominate the figure's generation time.
inline float smoothMin(float a, float b, float k, float quarterOverK) {
  const float h = std::max(k - std::abs(a - b), 0.0f);
  return std::min(a, b) - quarterOverK * h * h;
}

inline float smoothMax(float a, float b, float k, float quarterOverK) { return -smoothMin(-a, -b, k, quarterOverK); }

/// One primitive of the figure: a round cone (two spheres and the cone tangent to both,
/// a capsule when the radii are equal) or an ellipsoid. Each is blended into the union
/// of those before it with its own smoothing width.
struct Shape {
  enum class Kind { RoundCone, Ellipsoid };
  Kind kind = Kind::RoundCone;
  // Round cone: from a (radius ra) to b (radius rb).
  Vector3f a{0, 0, 0}, b{0, 0, 0};
  float ra = 0, rb = 0;
  // Ellipsoid: semi-axes `radii` along the rows of `toLocal`, centred on `centre`.
  Vector3f centre{0, 0, 0}, radii{1, 1, 1};
  Matrix3f toLocal = Matrix3f::Identity();
  float blend = 0.02f;             ///< smooth-union width with the shapes before it, metres
  float quarterOverBlend = 12.5f;  ///< 0.25 / blend
  // A sphere containing the shape, for skipping it where it cannot matter.
  Vector3f boundCentre{0, 0, 0};
  float boundRadius = 0;
  float boundScale = 1;  ///< distance() >= boundScale * (distance to the sphere) outside it
  // Round-cone terms that do not depend on the sample point.
  Vector3f ba{0, 0, 0};
  float l2 = 0, rr = 0, a2 = 0, il2 = 0;

  /// A lower bound on distance(p), from the bounding sphere.
  float lowerBound(const Vector3f& p) const {
    const float outside = (p - boundCentre).norm() - boundRadius;
    if (kind == Kind::RoundCone) return outside;  // an exact distance to a convex set in the sphere
    return outside > 0.0f ? boundScale * outside : -boundRadius;
  }

  /// Exact signed distance for the round cone (after Inigo Quilez's sdRoundCone); the
  /// usual first-order estimate for the ellipsoid (exact on its surface).
  float distance(const Vector3f& p) const {
    if (kind == Kind::RoundCone) {
      const Vector3f pa = p - a;
      const float y = pa.dot(ba);
      const float z = y - l2;
      const float x2 = (pa * l2 - ba * y).squaredNorm();
      const float y2 = y * y * l2;
      const float z2 = z * z * l2;
      const float k = std::copysign(rr * rr * x2, rr);
      if (std::copysign(a2 * z2, z) > k) return std::sqrt(x2 + z2) * il2 - rb;
      if (std::copysign(a2 * y2, y) < k) return std::sqrt(x2 + y2) * il2 - ra;
      return (std::sqrt(x2 * a2 * il2) + y * rr) * il2 - ra;
    }
    const Vector3f q = toLocal * (p - centre);
    const float k0 = q.cwiseQuotient(radii).norm();
    const float k1 = q.cwiseQuotient(radii.cwiseProduct(radii)).norm();
    if (k1 < 1e-12f) return -radii.minCoeff();
    return k0 * (k0 - 1.0f) / k1;
  }
};

Shape roundCone(const Vector3f& a, float ra, const Vector3f& b, float rb, float blend) {
  Shape s;
  s.kind = Shape::Kind::RoundCone;
  s.a = a;
  s.b = b;
  s.ra = ra;
  s.rb = rb;
  s.blend = blend;
  s.quarterOverBlend = 0.25f / blend;
  s.ba = b - a;
  s.l2 = s.ba.squaredNorm();
  s.rr = ra - rb;
  s.a2 = s.l2 - s.rr * s.rr;
  if (!(s.a2 > 0.0f)) throw std::logic_error("figure: a round cone's end spheres must not contain each other");
  s.il2 = 1.0f / s.l2;
  s.boundCentre = 0.5f * (a + b);
  s.boundRadius = 0.5f * std::sqrt(s.l2) + std::max(ra, rb);
  return s;
}

/// An ellipsoid whose first semi-axis points along `xAxis` and second as close to
/// `yAxis` as is orthogonal to it.
Shape ellipsoid(const Vector3f& centre, const Vector3f& radii, const Vector3f& xAxis, const Vector3f& yAxis, float blend) {
  Shape s;
  s.kind = Shape::Kind::Ellipsoid;
  s.centre = centre;
  s.radii = radii;
  const Vector3f x = xAxis.normalized();
  const Vector3f y = (yAxis - yAxis.dot(x) * x).normalized();
  s.toLocal.row(0) = x.transpose();
  s.toLocal.row(1) = y.transpose();
  s.toLocal.row(2) = x.cross(y).transpose();
  s.blend = blend;
  s.quarterOverBlend = 0.25f / blend;
  s.boundCentre = centre;
  s.boundRadius = radii.maxCoeff();
  // The estimate k0 (k0 - 1) / k1 is at least (|q| - r_max) r_min / r_max outside the
  // sphere (k0 >= |q| / r_max, k1 <= k0 / r_min) and at least -r_max inside it.
  s.boundScale = radii.minCoeff() / radii.maxCoeff();
  return s;
}

Shape ellipsoid(const Vector3f& centre, const Vector3f& radii, float blend) {
  return ellipsoid(centre, radii, Vector3f::UnitX(), Vector3f::UnitY(), blend);
}

Vector3f mirrored(const Vector3f& p) { return {-p.x(), p.y(), p.z()}; }

Shape mirrored(const Shape& s) {
  Shape m = s.kind == Shape::Kind::RoundCone ? roundCone(mirrored(s.a), s.ra, mirrored(s.b), s.rb, s.blend) : s;
  if (s.kind == Shape::Kind::Ellipsoid) {
    m.centre = mirrored(s.centre);
    m.toLocal = s.toLocal * Eigen::DiagonalMatrix<float, 3>(-1.0f, 1.0f, 1.0f);
    m.boundCentre = m.centre;
  }
  return m;
}

/// The design: bones (round cones named like Blender's metarig) and the shapes that
/// dress them. Coordinates are metres, Y up, facing +Z, the left side on +X.
struct Design {
  std::vector<FigureBone> bones;
  std::vector<Shape> shapes;       ///< in blending order: the big torso pieces first
  std::vector<std::uint16_t> all;  ///< 0, 1, ..., shapes.size() - 1
  float soleBlend = 0.015f;        ///< rounding where the soles are cut flat at y = 0
};

Design buildDesign() {
  Design d;
  std::vector<Shape> left;  // shapes of the left side, mirrored onto the right at the end
  const auto bone = [&](const std::string& name, const std::string& parent, Vector3f head, float radius, Vector3f tail,
                        float tailRadius, float blend, bool sided = false) {
    d.bones.push_back({name, head, tail, radius, tailRadius, parent});
    (sided ? left : d.shapes).push_back(roundCone(head, radius, tail, tailRadius, blend));
  };
  // A bone of the left side ("name.L"); the right one is mirrored from it at the end.
  const auto sideBone = [&](const std::string& name, const std::string& parent, Vector3f head, float radius, Vector3f tail,
                            float tailRadius,
                            float blend) { bone(name + ".L", parent, head, radius, tail, tailRadius, blend, true); };

  // Torso: heavy hips, a round belly, a broad chest and a hunched back.
  bone("spine", "", {0.0f, 0.86f, -0.04f}, 0.18f, {0.0f, 1.12f, -0.01f}, 0.19f, 0.05f);
  bone("chest", "spine", {0.0f, 1.12f, -0.01f}, 0.19f, {0.0f, 1.35f, -0.03f}, 0.16f, 0.06f);
  d.shapes.push_back(ellipsoid({0.0f, 0.98f, 0.04f}, {0.22f, 0.23f, 0.21f}, 0.08f));   // belly
  d.shapes.push_back(ellipsoid({0.0f, 0.88f, -0.07f}, {0.23f, 0.15f, 0.17f}, 0.08f));  // hips
  d.shapes.push_back(ellipsoid({0.0f, 1.25f, -0.01f}, {0.25f, 0.18f, 0.17f}, 0.08f));  // rib cage
  d.shapes.push_back(ellipsoid({0.0f, 1.23f, -0.10f}, {0.20f, 0.20f, 0.15f}, 0.08f));  // back
  left.push_back(ellipsoid({0.09f, 1.29f, 0.08f}, {0.10f, 0.07f, 0.07f}, 0.05f));      // pectoral
  // Neck and a big head with a long snout, a brow and tall ears.
  bone("neck", "chest", {0.0f, 1.35f, -0.03f}, 0.11f, {0.0f, 1.49f, 0.02f}, 0.095f, 0.06f);
  bone("head", "neck", {0.0f, 1.49f, 0.02f}, 0.10f, {0.0f, 1.67f, 0.05f}, 0.09f, 0.05f);
  d.shapes.push_back(ellipsoid({0.0f, 1.60f, 0.04f}, {0.13f, 0.125f, 0.14f}, 0.05f));                 // cranium
  d.shapes.push_back(roundCone({0.0f, 1.585f, 0.13f}, 0.08f, {0.0f, 1.545f, 0.30f}, 0.045f, 0.04f));  // snout
  d.shapes.push_back(roundCone({0.0f, 1.51f, 0.06f}, 0.07f, {0.0f, 1.49f, 0.22f}, 0.038f, 0.04f));    // jaw
  d.shapes.push_back(ellipsoid({0.0f, 1.55f, 0.33f}, {0.04f, 0.032f, 0.028f}, 0.03f));                // nose
  {
    // Ears lean out and open towards the front: broad side facing `facing`.
    const Vector3f up = Vector3f(0.42f, 0.9f, 0.0f).normalized(), facing = Vector3f(0.35f, 0.0f, 0.94f);
    left.push_back(ellipsoid({0.10f, 1.72f, -0.02f}, {0.06f, 0.11f, 0.028f}, up.cross(facing), up, 0.03f));
  }
  left.push_back(roundCone({0.025f, 1.675f, 0.14f}, 0.022f, {0.10f, 1.67f, 0.11f}, 0.02f, 0.03f));  // brow
  left.push_back(ellipsoid({0.075f, 1.635f, 0.15f}, {0.034f, 0.034f, 0.034f}, 0.02f));              // eye

  // Long, heavy arms held out in a relaxed A-pose, with big three-fingered hands.
  sideBone("shoulder", "chest", {0.05f, 1.36f, -0.03f}, 0.10f, {0.22f, 1.37f, -0.04f}, 0.10f, 0.06f);
  sideBone("upper_arm", "shoulder.L", {0.22f, 1.37f, -0.04f}, 0.095f, {0.47f, 1.22f, -0.05f}, 0.07f, 0.04f);
  sideBone("forearm", "upper_arm.L", {0.47f, 1.22f, -0.05f}, 0.07f, {0.71f, 1.07f, -0.01f}, 0.058f, 0.03f);
  sideBone("hand", "forearm.L", {0.71f, 1.07f, -0.01f}, 0.055f, {0.83f, 0.99f, 0.01f}, 0.055f, 0.03f);
  {
    const Vector3f elbow{0.47f, 1.22f, -0.05f}, wrist{0.71f, 1.07f, -0.01f}, knuckles{0.83f, 0.99f, 0.01f};
    left.push_back(ellipsoid(elbow + 0.35f * (wrist - elbow), {0.12f, 0.075f, 0.075f}, wrist - elbow, Vector3f::UnitY(),
                             0.04f));  // forearm muscle
    const Vector3f along = (knuckles - wrist).normalized();
    const Vector3f across = (Vector3f::UnitZ() - Vector3f::UnitZ().dot(along) * along).normalized();
    const Vector3f palmDown = along.cross(across);  // points down, out of the palm
    left.push_back(ellipsoid(0.5f * (wrist + knuckles) + 0.03f * along, {0.095f, 0.08f, 0.045f}, along, across,
                             0.03f));  // palm
    for (int f = -1; f <= 1; ++f) {
      const Vector3f root = knuckles + 0.02f * along + 0.048f * float(f) * across;
      const Vector3f dir = (along + 0.45f * float(f) * across + 0.45f * palmDown).normalized();
      left.push_back(roundCone(root, 0.034f, root + 0.125f * dir, 0.029f, 0.03f));
    }
    const Vector3f thumbRoot = knuckles - 0.07f * along + 0.06f * across;
    const Vector3f thumbDir = (0.45f * along + 0.85f * across + 0.35f * palmDown).normalized();
    left.push_back(roundCone(thumbRoot, 0.034f, thumbRoot + 0.10f * thumbDir, 0.029f, 0.03f));
  }

  // Short, thick legs on big flat feet (cut at y = 0 below).
  sideBone("thigh", "spine", {0.13f, 0.86f, -0.03f}, 0.14f, {0.19f, 0.48f, 0.04f}, 0.10f, 0.06f);
  sideBone("shin", "thigh.L", {0.19f, 0.48f, 0.04f}, 0.095f, {0.21f, 0.14f, -0.03f}, 0.075f, 0.04f);
  sideBone("foot", "shin.L", {0.21f, 0.14f, -0.03f}, 0.08f, {0.23f, 0.06f, 0.16f}, 0.065f, 0.04f);
  left.push_back(ellipsoid({0.19f, 0.48f, 0.095f}, {0.065f, 0.065f, 0.05f}, 0.03f));  // knee cap
  left.push_back(ellipsoid({0.20f, 0.34f, -0.01f}, {0.085f, 0.12f, 0.085f}, 0.05f));  // calf
  left.push_back(ellipsoid({0.225f, 0.045f, 0.07f}, {0.10f, 0.065f, 0.18f}, 0.04f));  // foot pad
  for (int t = -1; t <= 1; ++t) {
    const Vector3f root{0.23f + 0.05f * float(t), 0.05f, 0.15f};
    const Vector3f tip{0.23f + 0.08f * float(t), 0.03f, 0.30f - 0.02f * float(t * t)};
    left.push_back(roundCone(root, 0.045f, tip, 0.036f, 0.03f));
  }

  // A thick tail sweeping down behind.
  bone("tail", "spine", {0.0f, 0.84f, -0.17f}, 0.125f, {0.0f, 0.64f, -0.38f}, 0.095f, 0.06f);
  bone("tail.001", "tail", {0.0f, 0.64f, -0.38f}, 0.095f, {0.0f, 0.42f, -0.54f}, 0.072f, 0.02f);
  bone("tail.002", "tail.001", {0.0f, 0.42f, -0.54f}, 0.072f, {0.0f, 0.25f, -0.68f}, 0.052f, 0.02f);
  bone("tail.003", "tail.002", {0.0f, 0.25f, -0.68f}, 0.052f, {0.0f, 0.16f, -0.83f}, 0.034f, 0.02f);

  // Mirror the left side onto the right, bones and shapes.
  const std::size_t boneCount = d.bones.size();
  const auto isLeft = [](const std::string& name) { return name.size() >= 2 && name.compare(name.size() - 2, 2, ".L") == 0; };
  for (std::size_t i = 0; i < boneCount; ++i) {
    if (!isLeft(d.bones[i].name)) continue;
    FigureBone r = d.bones[i];  // a copy: push_back below may move the vector
    r.name.back() = 'R';
    if (isLeft(r.parent)) r.parent.back() = 'R';
    r.head = mirrored(r.head);
    r.tail = mirrored(r.tail);
    d.bones.push_back(std::move(r));
  }
  for (const Shape& s : left) {
    d.shapes.push_back(s);
    d.shapes.push_back(mirrored(s));
  }
  for (std::size_t i = 0; i < d.shapes.size(); ++i) d.all.push_back(static_cast<std::uint16_t>(i));
  return d;
}

const Design& design() {
  static const Design instance = buildDesign();
  return instance;
}

/// The field of `d` at `p`: the smooth union of the shapes listed in `ids` (indices
/// into d.shapes, in order), cut flat at y = 0.
float evaluate(const Design& d, const std::uint16_t* ids, std::size_t count, const Vector3f& p) {
  float f = std::numeric_limits<float>::infinity();
  for (std::size_t n = 0; n < count; ++n) {
    const Shape& s = d.shapes[ids[n]];
    // smoothMin(f, g) is exactly f where g >= f + blend: skip the shape if it is that far.
    if (s.lowerBound(p) >= f + s.blend) continue;
    const float g = s.distance(p);
    f = std::isinf(f) ? g : smoothMin(f, g, s.blend, s.quarterOverBlend);
  }
  return smoothMax(f, -p.y(), d.soleBlend, 0.25f / d.soleBlend);
}

/// The shapes that can change the field anywhere within `radius` of `centre`; the field
/// of just these equals the whole field there, exactly. A shape is left out when its
/// lower bound at the centre exceeds the running union there by its blend plus twice
/// kLipschitz * radius: within the radius the bound falls by at most the radius and the
/// union rises by at most kLipschitz times it, so the shape is still skipped everywhere.
struct LocalShapes {
  const Design* design = nullptr;
  std::vector<std::uint16_t> ids;
  Vector3f centre{0, 0, 0};
  float radius = 0;

  LocalShapes() = default;
  LocalShapes(const Design& d, const Vector3f& c, float r) : design(&d), centre(c), radius(r) {
    const float margin = 2.0f * kLipschitz * r;
    float f = std::numeric_limits<float>::infinity();
    for (std::size_t i = 0; i < d.shapes.size(); ++i) {
      const Shape& s = d.shapes[i];
      if (s.lowerBound(c) >= f + s.blend + margin) continue;
      ids.push_back(static_cast<std::uint16_t>(i));
      if (s.lowerBound(c) >= f + s.blend) continue;  // as evaluate() does, so f matches it
      const float g = s.distance(c);
      f = std::isinf(f) ? g : smoothMin(f, g, s.blend, s.quarterOverBlend);
    }
  }
  bool covers(const Vector3f& p, float extra) const { return design && (p - centre).norm() + extra <= radius; }
  float operator()(const Vector3f& p) const { return evaluate(*design, ids.data(), ids.size(), p); }
};

/// Runs body(i) for i in [0, count) on `threads` threads, each taking every threads-th item.
void parallelFor(std::size_t count, int threads, const std::function<void(std::size_t)>& body) {
  threads = static_cast<int>(std::clamp<std::size_t>(static_cast<std::size_t>(threads), 1, std::max<std::size_t>(count, 1)));
  std::exception_ptr failure;
  std::mutex failureMutex;
  const auto work = [&](std::size_t first) {
    try {
      for (std::size_t i = first; i < count; i += static_cast<std::size_t>(threads)) body(i);
    } catch (...) {
      std::lock_guard lock(failureMutex);
      if (!failure) failure = std::current_exception();
    }
  };
  std::vector<std::jthread> pool;
  for (int t = 1; t < threads; ++t) pool.emplace_back(work, static_cast<std::size_t>(t));
  work(0);
  pool.clear();
  if (failure) std::rethrow_exception(failure);
}

const Vector3f kTetrahedron[4] = {{1, -1, -1}, {-1, -1, 1}, {-1, 1, -1}, {1, 1, 1}};

/// The field's value and gradient at p, from four samples on a small tetrahedron of
/// corners p + step * kTetrahedron[i] (each within sqrt(3) * step of p).
void valueAndGradient(const LocalShapes& field, const Vector3f& p, float step, float& value, Vector3f& gradient) {
  value = 0.0f;
  gradient.setZero();
  for (const Vector3f& c : kTetrahedron) {
    const float f = field(p + step * c);
    value += 0.25f * f;
    gradient += f * c;
  }
  gradient /= 4.0f * step;
}

/// Tangential smoothing on the zero set (see FigureOptions::relaxIterations), with a
/// Newton step onto the zero set before the first round and after the last.
void relax(const Design& d, Mesh& mesh, int iterations, float cell, int threads) {
  const std::size_t n = mesh.positions.size();
  // Neighbours from directed edges: on a closed oriented manifold each neighbour of v is
  // the head of exactly one edge leaving v.
  std::vector<std::uint32_t> offset(n + 1, 0);
  for (const Triangle& t : mesh.triangles)
    for (int c = 0; c < 3; ++c) ++offset[t[c] + 1];
  for (std::size_t v = 0; v < n; ++v) offset[v + 1] += offset[v];
  std::vector<std::uint32_t> neighbours(offset[n]);
  std::vector<std::uint32_t> fill(offset.begin(), offset.end() - 1);
  for (const Triangle& t : mesh.triangles)
    for (int c = 0; c < 3; ++c) neighbours[fill[t[c]]++] = t[(c + 1) % 3];

  // Each vertex keeps the shapes near it, renewed when it has moved too far from them.
  const float step = 0.05f * cell, stencil = std::sqrt(3.0f) * step, reach = 2.0f * cell;
  std::vector<LocalShapes> near(n);
  const auto sample = [&](std::size_t v, const Vector3f& p, float& f, Vector3f& g) {
    if (!near[v].covers(p, stencil)) near[v] = LocalShapes(d, p, reach);
    valueAndGradient(near[v], p, step, f, g);
  };
  // The gradient is sampled (four field values) at the start and the end; the rounds in
  // between step back onto the surface along the last gradient (one value each), which
  // converges as well for the small moves they make and halves the cost.
  std::vector<Vector3f> gradients(n);
  const auto refreshGradients = [&] {
    parallelFor(n, threads, [&](std::size_t v) {
      float f;
      Vector3f g;
      sample(v, mesh.positions[v], f, g);
      if (g.squaredNorm() > 1e-12f) mesh.positions[v] -= (f / g.squaredNorm()) * g;
      gradients[v] = g;
    });
  };
  refreshGradients();
  std::vector<Vector3f> next(n);
  for (int it = 0; it < iterations; ++it) {
    parallelFor(n, threads, [&](std::size_t v) {
      const Vector3f& p = mesh.positions[v];
      Vector3f centroid = Vector3f::Zero();
      for (std::uint32_t e = offset[v]; e < offset[v + 1]; ++e) centroid += mesh.positions[neighbours[e]];
      centroid /= float(offset[v + 1] - offset[v]);
      const Vector3f& g = gradients[v];
      const float g2 = g.squaredNorm();
      Vector3f move = centroid - p;
      if (g2 > 1e-12f) move -= (move.dot(g) / g2) * g;
      Vector3f q = p + 0.5f * move;
      if (!near[v].covers(q, 0.0f)) near[v] = LocalShapes(d, q, reach);
      if (g2 > 1e-12f) q -= (near[v](q) / g2) * g;
      next[v] = q;
    });
    std::swap(mesh.positions, next);
  }
  refreshGradients();  // and a last full Newton step
}

}  // namespace

std::vector<FigureBone> figureSkeleton() { return design().bones; }

float figureField(const Eigen::Vector3f& p) {
  const Design& d = design();
  return evaluate(d, d.all.data(), d.all.size(), p);
}

Mesh makeFigure(const FigureOptions& options) {
  if (options.resolution < kMinResolution || options.resolution > kMaxResolution)
    throw std::invalid_argument("makeFigure: resolution " + std::to_string(options.resolution) + " is outside [" +
                                std::to_string(kMinResolution) + ", " + std::to_string(kMaxResolution) + "]");
  if (options.relaxIterations < 0) throw std::invalid_argument("makeFigure: relaxIterations must not be negative");
  const int threads = options.threads > 0 ? options.threads : static_cast<int>(std::max(1u, std::thread::hardware_concurrency()));
  const Design& d = design();
  const float cell = kHeight / float(options.resolution);

  // The grid: symmetric in x about 0 so both sides are sampled alike, with y = 0 halfway
  // between two node layers so the flat soles come out exactly at y = 0, and two empty
  // layers of nodes around the figure so the surface never reaches the grid's edge.
  Vector3f lo = Vector3f::Constant(std::numeric_limits<float>::max());
  Vector3f hi = Vector3f::Constant(std::numeric_limits<float>::lowest());
  for (const Shape& s : d.shapes) {
    lo = lo.cwiseMin(s.boundCentre - Vector3f::Constant(s.boundRadius));
    hi = hi.cwiseMax(s.boundCentre + Vector3f::Constant(s.boundRadius));
  }
  const float margin = 2.0f * cell;
  const float halfWidth = std::max(-lo.x(), hi.x()) + margin;
  const int nx = 2 * static_cast<int>(std::ceil(halfWidth / cell)) + 1;
  const int ny = static_cast<int>(std::ceil((hi.y() + margin) / cell)) + 3;
  const int nz = static_cast<int>(std::ceil((hi.z() - lo.z() + 2.0f * margin) / cell)) + 1;
  const Vector3f origin(-cell * float(nx / 2), -1.5f * cell, lo.z() - margin);
  const LocalField local = [&d](const Vector3f& centre, float radius) -> PointField { return LocalShapes(d, centre, radius); };
  const ScalarGrid grid = sampleGrid(local, origin, cell, Eigen::Vector3i(nx, ny, nz), threads, kLipschitz);
  Mesh mesh = marchingCubes(grid, 0.0f);
  if (options.relaxIterations > 0) relax(d, mesh, options.relaxIterations, cell, threads);
  return mesh;
}

}  // namespace posemls
