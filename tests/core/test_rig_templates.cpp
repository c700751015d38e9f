// The shipped rig templates (rigs/*.json) against the meshes they were laid out for:
// every joint lies inside the closed surface and clear of it, the handle counts are the
// documented ones, and the bones form a connected skeleton.
//
// Insideness is the generalised winding number (sum of the signed solid angles of all
// triangles, over 4 pi): about 1 inside a closed surface, about 0 outside, robust to
// small cracks. Clearance is the exact distance to the nearest triangle. Both are O(F)
// per point, which is fine for the few dozen joints of a rig.

#include <gtest/gtest.h>

#include <Eigen/Core>

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>
#include <string>
#include <vector>

#include "posemls/mesh.h"
#include "posemls/mesh_io.h"
#include "posemls/rig.h"
#include "posemls/rig_io.h"
#include "test_paths.h"

namespace posemls {
namespace {

using Vec = Eigen::Vector3d;

Vec toD(const Eigen::Vector3f& v) { return v.cast<double>(); }

/// Generalised winding number of `mesh` at `p` (Van Oosterom & Strackee solid angles).
double windingNumber(const Mesh& mesh, const Vec& p) {
  double sum = 0.0;
  for (const Triangle& t : mesh.triangles) {
    const Vec a = toD(mesh.positions[t[0]]) - p;
    const Vec b = toD(mesh.positions[t[1]]) - p;
    const Vec c = toD(mesh.positions[t[2]]) - p;
    const double la = a.norm(), lb = b.norm(), lc = c.norm();
    const double numerator = a.dot(b.cross(c));
    const double denominator = la * lb * lc + a.dot(b) * lc + b.dot(c) * la + c.dot(a) * lb;
    sum += 2.0 * std::atan2(numerator, denominator);
  }
  return sum / (4.0 * std::numbers::pi);
}

/// Closest point on triangle abc to p (Ericson, Real-Time Collision Detection 5.1.5).
Vec closestOnTriangle(const Vec& p, const Vec& a, const Vec& b, const Vec& c) {
  const Vec ab = b - a, ac = c - a, ap = p - a;
  const double d1 = ab.dot(ap), d2 = ac.dot(ap);
  if (d1 <= 0.0 && d2 <= 0.0) return a;
  const Vec bp = p - b;
  const double d3 = ab.dot(bp), d4 = ac.dot(bp);
  if (d3 >= 0.0 && d4 <= d3) return b;
  const double vc = d1 * d4 - d3 * d2;
  if (vc <= 0.0 && d1 >= 0.0 && d3 <= 0.0) return a + ab * (d1 / (d1 - d3));
  const Vec cp = p - c;
  const double d5 = ab.dot(cp), d6 = ac.dot(cp);
  if (d6 >= 0.0 && d5 <= d6) return c;
  const double vb = d5 * d2 - d1 * d6;
  if (vb <= 0.0 && d2 >= 0.0 && d6 <= 0.0) return a + ac * (d2 / (d2 - d6));
  const double va = d3 * d6 - d5 * d4;
  if (va <= 0.0 && (d4 - d3) >= 0.0 && (d5 - d6) >= 0.0)
    return b + (c - b) * ((d4 - d3) / ((d4 - d3) + (d5 - d6)));
  const double denom = 1.0 / (va + vb + vc);
  return a + ab * (vb * denom) + ac * (vc * denom);
}

/// Distance from p to the nearest triangle of `mesh`.
double distanceToSurface(const Mesh& mesh, const Vec& p) {
  double best = std::numeric_limits<double>::max();
  for (const Triangle& t : mesh.triangles) {
    const Vec q = closestOnTriangle(p, toD(mesh.positions[t[0]]), toD(mesh.positions[t[1]]),
                                    toD(mesh.positions[t[2]]));
    best = std::min(best, (p - q).squaredNorm());
  }
  return std::sqrt(best);
}

/// Distance from (y0, y1), both >= 0 and outside, to the ellipse with semi-axes e0 >= e1
/// (Eberly, "Distance from a point to an ellipse, an ellipsoid, or a hyperellipsoid").
double distanceToEllipse(double e0, double e1, double y0, double y1) {
  if (y1 <= 0.0) return std::max(0.0, y0 - e0);
  if (y0 <= 0.0) return std::max(0.0, y1 - e1);
  const double z0 = y0 / e0, z1 = y1 / e1;
  const double g = z0 * z0 + z1 * z1 - 1.0;
  if (g <= 0.0) return 0.0;
  const double r0 = (e0 / e1) * (e0 / e1);
  const double n0 = r0 * z0;
  double s0 = z1 - 1.0, s1 = std::hypot(n0, z1) - 1.0, s = 0.0;
  for (int i = 0; i < 200; ++i) {
    s = 0.5 * (s0 + s1);
    if (s == s0 || s == s1) break;
    const double ratio0 = n0 / (s + r0), ratio1 = z1 / (s + 1.0);
    const double gs = ratio0 * ratio0 + ratio1 * ratio1 - 1.0;
    if (gs > 0.0) s0 = s;
    else if (gs < 0.0) s1 = s;
    else break;
  }
  const double x0 = r0 * y0 / (s + r0), x1 = y1 / (s + 1.0);
  return std::hypot(x0 - y0, x1 - y1);
}

/// Distance from p to the handle's drawn shape (0 inside it): the ellipsoid confocal with
/// head and tail whose minor semi-axis is the radius, or a point handle's sphere.
double distanceToDrawnShape(const Handle& h, const Vec& p) {
  const Vec head = toD(h.head), tail = toD(h.tail);
  const double r = h.radius;
  const double c = 0.5 * (tail - head).norm();
  if (c <= 0.0) return std::max(0.0, (p - head).norm() - r);
  const double l = std::sqrt(c * c + r * r);
  if ((p - head).norm() + (p - tail).norm() <= 2.0 * l) return 0.0;
  const Vec axis = (tail - head) / (2.0 * c);
  const Vec v = p - 0.5 * (head + tail);
  const double along = std::abs(v.dot(axis));
  const double across = std::sqrt(std::max(0.0, v.squaredNorm() - along * along));
  return distanceToEllipse(l, r, along, across);
}

struct Template {
  std::string rigFile;
  std::string meshFile;
  std::size_t ellipsoids;
  std::size_t points;
};

std::ostream& operator<<(std::ostream& os, const Template& t) { return os << t.rigFile; }

class RigTemplate : public ::testing::TestWithParam<Template> {
 protected:
  static Rig loadTemplateRig(const Template& t) {
    return loadRig(posemls::test::sourceDir() / "rigs" / t.rigFile);
  }
};

TEST_P(RigTemplate, HasTheDocumentedHandleCounts) {
  const Template& t = GetParam();
  const Rig rig = loadTemplateRig(t);
  std::size_t ellipsoids = 0, points = 0, roots = 0;
  for (const Handle& h : rig.handles) {
    (h.type == HandleType::Ellipsoid ? ellipsoids : points) += 1;
    if (h.parent < 0) ++roots;
  }
  EXPECT_EQ(ellipsoids, t.ellipsoids);
  EXPECT_EQ(points, t.points);
  EXPECT_EQ(roots, 1u) << "one root bone";
  // Left and right come in pairs.
  for (const Handle& h : rig.handles) {
    const auto mirror = [](std::string n) {
      if (n.ends_with(".L")) n.back() = 'R';
      else if (n.ends_with(".R")) n.back() = 'L';
      return n;
    };
    EXPECT_GE(rig.find(mirror(h.name)), 0) << h.name << " has no mirror";
  }
}

TEST_P(RigTemplate, JointsLieInsideTheSurfaceAndClearOfIt) {
  const Template& t = GetParam();
  const Rig rig = loadTemplateRig(t);
  const Mesh mesh = loadMesh(posemls::test::sharedMesh(t.meshFile));
  ASSERT_GT(mesh.faceCount(), 0u);
  for (const Handle& h : rig.handles) {
    std::vector<std::pair<const char*, Vec>> joints;
    if (h.type == HandleType::Ellipsoid) {
      joints = {{"head", toD(h.head)}, {"tail", toD(h.tail)}};
    } else {
      joints = {{"position", toD(h.head)}};
    }
    for (const auto& [which, p] : joints) {
      const double w = windingNumber(mesh, p);
      EXPECT_GT(w, 0.5) << h.name << " " << which << " (" << p.transpose() << ") is outside " << t.meshFile
                        << ": winding number " << w;
      const double d = distanceToSurface(mesh, p);
      EXPECT_GE(d, 0.5 * h.radius) << h.name << " " << which << " (" << p.transpose() << ") is " << d
                                   << " from the surface, less than half its radius " << h.radius;
    }
  }
}

TEST_P(RigTemplate, BonesFormAConnectedSkeleton) {
  // Every non-root bone's head (its pivot) sits at its parent's tail or within one
  // parent-radius of the parent's drawn ellipsoid (inside it counts as 0): a thigh may
  // hang from the bottom of the spine, an arm from its side, but nothing floats free.
  const Rig rig = loadTemplateRig(GetParam());
  for (const Handle& h : rig.handles) {
    if (h.parent < 0 || h.type != HandleType::Ellipsoid) continue;
    const Handle& parent = rig.handles[h.parent];
    const Vec head = toD(h.head);
    const double gap = std::min((head - toD(parent.tail)).norm(), distanceToDrawnShape(parent, head));
    EXPECT_LE(gap, parent.radius) << h.name << "'s head is " << gap << " from its parent " << parent.name;
  }
  // Point handles (feet, ...) hang close to their parent bone too: within twice its radius.
  for (const Handle& h : rig.handles) {
    if (h.parent < 0 || h.type != HandleType::Point) continue;
    const Handle& parent = rig.handles[h.parent];
    const double gap = distanceToDrawnShape(parent, toD(h.head));
    EXPECT_LE(gap, 2.0 * parent.radius) << h.name << " is " << gap << " from its parent " << parent.name;
  }
}

TEST(RigTemplateGeometry, WindingNumberAndDistanceOnACube) {
  // A unit cube, outward-facing: checks the helpers the template tests rely on.
  Mesh cube;
  for (int i = 0; i < 8; ++i)
    cube.positions.emplace_back(float(i & 1), float((i >> 1) & 1), float((i >> 2) & 1));
  cube.triangles = {{0, 2, 1}, {1, 2, 3}, {4, 5, 6}, {5, 7, 6}, {0, 1, 4}, {1, 5, 4},
                    {2, 6, 3}, {3, 6, 7}, {0, 4, 2}, {2, 4, 6}, {1, 3, 5}, {3, 7, 5}};
  EXPECT_NEAR(windingNumber(cube, Vec(0.5, 0.5, 0.5)), 1.0, 1e-9);
  EXPECT_NEAR(windingNumber(cube, Vec(0.9, 0.2, 0.7)), 1.0, 1e-9);
  EXPECT_NEAR(windingNumber(cube, Vec(1.5, 0.5, 0.5)), 0.0, 1e-9);
  EXPECT_NEAR(windingNumber(cube, Vec(-3.0, 2.0, 9.0)), 0.0, 1e-9);
  EXPECT_NEAR(distanceToSurface(cube, Vec(0.5, 0.5, 0.5)), 0.5, 1e-9);
  EXPECT_NEAR(distanceToSurface(cube, Vec(0.5, 0.2, 0.6)), 0.2, 1e-9);
  EXPECT_NEAR(distanceToSurface(cube, Vec(2.0, 2.0, 0.5)), std::sqrt(2.0), 1e-9);

  Handle bone;
  bone.type = HandleType::Ellipsoid;
  bone.head = Eigen::Vector3f(-4.0f, 0.0f, 0.0f);
  bone.tail = Eigen::Vector3f(4.0f, 0.0f, 0.0f);
  bone.radius = 3.0f;  // semi-major 5
  EXPECT_EQ(distanceToDrawnShape(bone, Vec(0, 2.9, 0)), 0.0);
  EXPECT_NEAR(distanceToDrawnShape(bone, Vec(7, 0, 0)), 2.0, 1e-9);
  EXPECT_NEAR(distanceToDrawnShape(bone, Vec(0, 0, -4)), 1.0, 1e-9);
  EXPECT_NEAR(distanceToDrawnShape(bone, Vec(-5, 0.5, 0)), distanceToDrawnShape(bone, Vec(5, -0.5, 0)), 1e-12);
  EXPECT_GT(distanceToDrawnShape(bone, Vec(5, 0.5, 0)), 0.0);
}

INSTANTIATE_TEST_SUITE_P(Shipped, RigTemplate,
                         ::testing::Values(Template{"armadillo.json", "armadillo.obj", 13, 2},
                                           Template{"human.json", "human_man.obj", 19, 0}),
                         [](const ::testing::TestParamInfo<Template>& info) {
                           return info.param.rigFile.substr(0, info.param.rigFile.find('.'));
                         });

}  // namespace
}  // namespace posemls
