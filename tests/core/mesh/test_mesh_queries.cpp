// Mesh queries: winding number, distance to the surface, and the triangle grid's ray
// casts, inside test and nearest point against brute force.

#include <gtest/gtest.h>

#include <Eigen/Core>
#include <Eigen/Geometry>

#include <algorithm>
#include <cmath>
#include <random>

#include "posemls/mesh/mesh_io.h"
#include "posemls/mesh/mesh_queries.h"
#include "test_paths.h"

namespace posemls {
namespace {

using Vec = Eigen::Vector3d;

/// A unit cube [0, 1]^3, outward-facing.
Mesh unitCube() {
  Mesh cube;
  for (int i = 0; i < 8; ++i) cube.positions.emplace_back(float(i & 1), float((i >> 1) & 1), float((i >> 2) & 1));
  cube.triangles = {{0, 2, 1}, {1, 2, 3}, {4, 5, 6}, {5, 7, 6}, {0, 1, 4}, {1, 5, 4},
                    {2, 6, 3}, {3, 6, 7}, {0, 4, 2}, {2, 4, 6}, {1, 3, 5}, {3, 7, 5}};
  return cube;
}

const Mesh& human() {
  static const Mesh mesh = loadMesh(test::sharedMesh("human_man.obj"));
  return mesh;
}

TEST(MeshQueries, WindingNumberAndDistanceOnACube) {
  const Mesh cube = unitCube();
  EXPECT_NEAR(windingNumber(cube, Vec(0.5, 0.5, 0.5)), 1.0, 1e-9);
  EXPECT_NEAR(windingNumber(cube, Vec(0.9, 0.2, 0.7)), 1.0, 1e-9);
  EXPECT_NEAR(windingNumber(cube, Vec(1.5, 0.5, 0.5)), 0.0, 1e-9);
  EXPECT_NEAR(windingNumber(cube, Vec(-3.0, 2.0, 9.0)), 0.0, 1e-9);
  EXPECT_NEAR(distanceToMesh(cube, Vec(0.5, 0.5, 0.5)), 0.5, 1e-9);
  EXPECT_NEAR(distanceToMesh(cube, Vec(0.5, 0.2, 0.6)), 0.2, 1e-9);
  EXPECT_NEAR(distanceToMesh(cube, Vec(2.0, 2.0, 0.5)), std::sqrt(2.0), 1e-9);
  EXPECT_TRUE(std::isinf(distanceToMesh(Mesh{}, Vec(0, 0, 0))));
}

TEST(MeshQueries, ClosestPointOnTriangleRegions) {
  const Vec a(0, 0, 0), b(1, 0, 0), c(0, 1, 0);
  EXPECT_TRUE(closestPointOnTriangle(Vec(0.2, 0.2, 5), a, b, c).isApprox(Vec(0.2, 0.2, 0)));  // face
  EXPECT_TRUE(closestPointOnTriangle(Vec(-1, -1, 0), a, b, c).isApprox(a));                   // vertex
  EXPECT_TRUE(closestPointOnTriangle(Vec(0.5, -2, 0), a, b, c).isApprox(Vec(0.5, 0, 0)));     // edge ab
  EXPECT_TRUE(closestPointOnTriangle(Vec(1, 1, 0), a, b, c).isApprox(Vec(0.5, 0.5, 0)));      // edge bc
  // A degenerate (zero-area) triangle still gives a point on it, never a NaN.
  const Vec q = closestPointOnTriangle(Vec(0.3, 1, 0), a, b, Vec(0.5, 0, 0));
  EXPECT_TRUE(q.allFinite());
  EXPECT_NEAR(q.y(), 0.0, 1e-12);
}

TEST(MeshQueries, GridRayHitsOnACube) {
  const TriangleGrid grid(unitCube());
  // Straight through the middle: in through x = 0 (entering), out through x = 1 (leaving).
  const auto hits = grid.hits({-1.0f, 0.37f, 0.61f}, {1.0f, 0.0f, 0.0f}, 10.0f);
  ASSERT_EQ(hits.size(), 2u);
  EXPECT_NEAR(hits[0].t, 1.0f, 1e-6f);
  EXPECT_FALSE(hits[0].leaving);
  EXPECT_NEAR(hits[1].t, 2.0f, 1e-6f);
  EXPECT_TRUE(hits[1].leaving);
  // tMax cuts, the direction need not be unit, and the first hit from inside leaves.
  EXPECT_EQ(grid.hits({-1.0f, 0.37f, 0.61f}, {3.0f, 0.0f, 0.0f}, 1.5f).size(), 1u);
  const auto first = grid.firstHit({0.5f, 0.5f, 0.25f}, {0.0f, 0.0f, -2.0f}, 10.0f);
  ASSERT_TRUE(first.has_value());
  EXPECT_NEAR(first->t, 0.25f, 1e-6f);
  EXPECT_TRUE(first->leaving);
  EXPECT_FALSE(grid.firstHit({0.5f, 0.5f, 0.25f}, {0.0f, 0.0f, -1.0f}, 0.2f).has_value());
  EXPECT_FALSE(grid.firstHit({2.0f, 2.0f, 2.0f}, {1.0f, 1.0f, 1.0f}, 10.0f).has_value());
  EXPECT_TRUE(grid.contains({0.5f, 0.5f, 0.5f}));
  EXPECT_TRUE(grid.contains({0.01f, 0.99f, 0.5f}));
  EXPECT_FALSE(grid.contains({1.01f, 0.5f, 0.5f}));
  EXPECT_FALSE(grid.contains({-5.0f, 0.5f, 0.5f}));
  float d = 0.0f;
  EXPECT_TRUE(grid.closestPoint({0.5f, 0.5f, 3.0f}, &d).isApprox(Eigen::Vector3f(0.5f, 0.5f, 1.0f)));
  EXPECT_NEAR(d, 2.0f, 1e-6f);
}

TEST(MeshQueries, EmptyGridMissesEverything) {
  const TriangleGrid grid{Mesh{}};
  EXPECT_TRUE(grid.hits({0, 0, 0}, {1, 0, 0}, 10.0f).empty());
  EXPECT_FALSE(grid.firstHit({0, 0, 0}, {1, 0, 0}, 10.0f).has_value());
  EXPECT_FALSE(grid.contains({0, 0, 0}));
  float d = 0.0f;
  grid.closestPoint({1, 2, 3}, &d);
  EXPECT_TRUE(std::isinf(d));
  Mesh bad;
  bad.positions = {{0, 0, 0}};
  bad.triangles = {{0, 0, 5}};
  EXPECT_THROW(TriangleGrid{bad}, std::invalid_argument);
}

TEST(MeshQueries, GridAgreesWithBruteForceOnTheHumanMesh) {
  const Mesh& mesh = human();
  const TriangleGrid grid(mesh);
  const BoundingBox box = boundingBox(mesh.positions);
  std::mt19937 rng(7);
  std::uniform_real_distribution<float> u(0.0f, 1.0f);
  int agreeInside = 0, inside = 0;
  const int points = 300;
  for (int i = 0; i < points; ++i) {
    const Eigen::Vector3f p = box.min + (box.max - box.min).cwiseProduct(Eigen::Vector3f(u(rng), u(rng), u(rng)));
    // Inside by parity against the winding number.
    const bool byWinding = windingNumber(mesh, p.cast<double>()) > 0.5;
    inside += byWinding;
    agreeInside += grid.contains(p) == byWinding;
    // Nearest point against the exact distance.
    float d = 0.0f;
    grid.closestPoint(p, &d);
    EXPECT_NEAR(d, distanceToMesh(mesh, p.cast<double>()), 1e-5) << "at " << p.transpose();
    // Every crossing of a random ray against testing each triangle.
    const Eigen::Vector3f dir = Eigen::Vector3f(u(rng) - 0.5f, u(rng) - 0.5f, u(rng) - 0.5f).normalized();
    const auto hits = grid.hits(p, dir, 10.0f);
    std::size_t brute = 0;
    for (const Triangle& t : mesh.triangles) {
      const Eigen::Vector3f a = mesh.positions[t[0]], e1 = mesh.positions[t[1]] - a, e2 = mesh.positions[t[2]] - a;
      const Eigen::Vector3f pv = dir.cross(e2);
      const float det = e1.dot(pv);
      if (std::abs(det) < 1e-12f) continue;
      const Eigen::Vector3f tv = p - a;
      const float bu = tv.dot(pv) / det, bv = dir.dot(tv.cross(e1)) / det, tt = e2.dot(tv.cross(e1)) / det;
      if (bu >= 0.0f && bv >= 0.0f && bu + bv <= 1.0f && tt > 0.0f) ++brute;
    }
    EXPECT_EQ(hits.size(), brute) << "ray from " << p.transpose() << " along " << dir.transpose();
    for (std::size_t h = 1; h < hits.size(); ++h) EXPECT_LE(hits[h - 1].t, hits[h].t);
    const auto first = grid.firstHit(p, dir, 10.0f);
    EXPECT_EQ(first.has_value(), !hits.empty());
    if (first && !hits.empty()) {
      EXPECT_FLOAT_EQ(first->t, hits.front().t);
    }
  }
  EXPECT_GT(inside, 10) << "the sample should hit the body";
  EXPECT_EQ(agreeInside, points);
}

}  // namespace
}  // namespace posemls
