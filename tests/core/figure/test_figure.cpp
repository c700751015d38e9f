// The bundled example figure: a closed, single-piece, outward-facing biped of the
// promised size and pose, whose skeleton lies inside it. Everything is computed here
// from the triangles, independently of core's mesh report.

#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <map>
#include <numeric>
#include <set>
#include <stdexcept>
#include <unordered_map>

#include "mesh_topology.h"
#include "posemls/figure/figure.h"

namespace posemls {
namespace {

using test::analyse;
using test::Topology;

constexpr float kCell = 1.8f / 128.0f;  // the default resolution's cell size

const Mesh& figure() {
  static const Mesh mesh = makeFigure();
  return mesh;
}

void expectClosedManifoldInOnePiece(const Mesh& mesh) {
  const Topology t = analyse(mesh);
  test::expectClosedManifold(t, 1);
  EXPECT_EQ(t.duplicatePositions, 0);
  EXPECT_GT(t.signedVolume, 0.0);  // counter-clockwise seen from outside
  // Closed, oriented, connected, genus 0 (the figure has no handles).
  EXPECT_EQ(int(mesh.vertexCount()) - int(3 * mesh.faceCount() / 2) + int(mesh.faceCount()), 2);
}

/// Generalised winding number of `mesh` around `p`: 1 inside a closed outward mesh, 0 outside.
double windingNumber(const Mesh& mesh, const Eigen::Vector3f& p) {
  double total = 0;
  for (const Triangle& f : mesh.triangles) {
    const Eigen::Vector3d a = (mesh.positions[f[0]] - p).cast<double>(), b = (mesh.positions[f[1]] - p).cast<double>(),
                          c = (mesh.positions[f[2]] - p).cast<double>();
    const double la = a.norm(), lb = b.norm(), lc = c.norm();
    total += 2.0 * std::atan2(a.dot(b.cross(c)), la * lb * lc + a.dot(b) * lc + b.dot(c) * la + c.dot(a) * lb);
  }
  return total / (4.0 * M_PI);
}

Eigen::Vector3f fieldGradient(const Eigen::Vector3f& p) {
  const float h = 1e-3f;
  Eigen::Vector3f g;
  for (int a = 0; a < 3; ++a) {
    Eigen::Vector3f d = Eigen::Vector3f::Zero();
    d[a] = h;
    g[a] = (figureField(p + d) - figureField(p - d)) / (2.0f * h);
  }
  return g;
}

TEST(Figure, IsAClosedManifoldInOnePiece) { expectClosedManifoldInOnePiece(figure()); }

TEST(Figure, HasTheRequestedSizeAndPlacement) {
  const Mesh& mesh = figure();
  EXPECT_GE(mesh.vertexCount(), 20000u);
  EXPECT_LE(mesh.vertexCount(), 45000u);  // ~30k: a light default for interactive posing
  const BoundingBox box = boundingBox(mesh.positions);
  EXPECT_NEAR(box.min.y(), 0.0f, 1e-4f);  // standing on y = 0
  EXPECT_NEAR(box.max.y() - box.min.y(), 1.8f, 0.05f);
  EXPECT_NEAR(box.min.x(), -box.max.x(), kCell);
  EXPECT_GT(box.max.x() - box.min.x(), 1.5f);  // arms held out to the sides
  EXPECT_LT(box.max.z() - box.min.z(), 1.4f);
}

TEST(Figure, StandsOnFlatSolesFacesPlusZAndHoldsItsArmsOut) {
  const Mesh& mesh = figure();
  const auto extreme = [&](int axis, bool largest) {
    const auto it = std::max_element(mesh.positions.begin(), mesh.positions.end(),
                                     [&](const auto& a, const auto& b) { return (a[axis] < b[axis]) == largest; });
    return *it;
  };
  EXPECT_GT(extreme(2, true).y(), 1.4f);   // the frontmost point is the snout
  EXPECT_LT(extreme(2, false).y(), 0.5f);  // the rearmost is the tail's tip, low behind
  EXPECT_GT(extreme(0, true).y(), 0.8f);   // the widest points are the hands
  EXPECT_GT(extreme(0, false).y(), 0.8f);
  EXPECT_GT(extreme(1, true).y(), 1.7f);
  // Each foot has a flat patch of sole on the ground.
  int onGroundLeft = 0, onGroundRight = 0;
  for (const auto& p : mesh.positions)
    if (std::abs(p.y()) < 1e-5f) ++(p.x() > 0 ? onGroundLeft : onGroundRight);
  EXPECT_GT(onGroundLeft, 20);
  EXPECT_GT(onGroundRight, 20);
}

TEST(Figure, IsMirrorSymmetricInX) {
  const Mesh& mesh = figure();
  // Bucket the vertices by cell; every mirrored vertex must have a vertex within a cell.
  const auto key = [](const Eigen::Vector3f& p, int dx, int dy, int dz) {
    const auto c = [](float v, int d) { return static_cast<std::int64_t>(std::floor(v / kCell)) + d + (1 << 20); };
    return (c(p.x(), dx) << 42) | (c(p.y(), dy) << 21) | c(p.z(), dz);
  };
  std::unordered_multimap<std::int64_t, std::size_t> buckets;
  for (std::size_t v = 0; v < mesh.vertexCount(); ++v) buckets.emplace(key(mesh.positions[v], 0, 0, 0), v);
  int unmatched = 0;
  for (const auto& p : mesh.positions) {
    const Eigen::Vector3f m(-p.x(), p.y(), p.z());
    float best = std::numeric_limits<float>::max();
    for (int dx = -1; dx <= 1; ++dx)
      for (int dy = -1; dy <= 1; ++dy)
        for (int dz = -1; dz <= 1; ++dz) {
          const auto range = buckets.equal_range(key(m, dx, dy, dz));
          for (auto it = range.first; it != range.second; ++it) best = std::min(best, (mesh.positions[it->second] - m).norm());
        }
    unmatched += best > kCell;
  }
  EXPECT_EQ(unmatched, 0);
}

TEST(Figure, LiesOnItsFieldFacesOutwardsAndHasNoSlivers) {
  const Mesh& mesh = figure();
  float offSurface = 0;
  for (const auto& p : mesh.positions) offSurface = std::max(offSurface, std::abs(figureField(p)));
  EXPECT_LT(offSurface, 0.01f * kCell);
  int flipped = 0;
  float smallestAngle = 180.0f;
  for (const Triangle& f : mesh.triangles) {
    const Eigen::Vector3f a = mesh.positions[f[0]], b = mesh.positions[f[1]], c = mesh.positions[f[2]];
    flipped += (b - a).cross(c - a).dot(fieldGradient((a + b + c) / 3.0f)) <= 0.0f;
    const Eigen::Vector3f corner[3] = {a, b, c};
    for (int k = 0; k < 3; ++k) {
      const Eigen::Vector3f u = (corner[(k + 1) % 3] - corner[k]).normalized();
      const Eigen::Vector3f w = (corner[(k + 2) % 3] - corner[k]).normalized();
      smallestAngle = std::min(smallestAngle, float(std::acos(std::clamp(u.dot(w), -1.0f, 1.0f)) * 180.0 / M_PI));
    }
  }
  EXPECT_EQ(flipped, 0);
  EXPECT_GT(smallestAngle, 5.0f);  // the smoothing removed marching cubes' slivers
}

TEST(Figure, SkeletonHasTheBlenderNamesParentsFirst) {
  const std::vector<FigureBone> bones = figureSkeleton();
  std::set<std::string> seen;
  for (const FigureBone& b : bones) {
    EXPECT_TRUE(seen.insert(b.name).second) << "duplicate bone " << b.name;
    if (b.name == "spine") {
      EXPECT_EQ(b.parent, "");
    } else {
      EXPECT_TRUE(seen.count(b.parent)) << b.name << ": parent '" << b.parent << "' is not listed before it";
    }
    EXPECT_GT(b.radius, 0.0f);
    EXPECT_GT(b.tailRadius, 0.0f);
    EXPECT_GT((b.tail - b.head).norm(), 0.05f);
  }
  for (const char* name : {"spine", "chest", "neck", "head", "tail", "tail.001"}) EXPECT_TRUE(seen.count(name)) << name;
  for (const char* limb : {"shoulder", "upper_arm", "forearm", "hand", "thigh", "shin", "foot"})
    for (const char* side : {".L", ".R"}) EXPECT_TRUE(seen.count(std::string(limb) + side)) << limb << side;
  // .R mirrors .L, and .L is on +X.
  for (const FigureBone& l : bones) {
    if (l.name.size() < 2 || l.name.substr(l.name.size() - 2) != ".L") continue;
    const auto r = std::find_if(bones.begin(), bones.end(),
                                [&](const FigureBone& b) { return b.name == l.name.substr(0, l.name.size() - 1) + "R"; });
    ASSERT_NE(r, bones.end()) << l.name;
    EXPECT_GT(l.tail.x(), 0.0f) << l.name;
    EXPECT_EQ(r->head, Eigen::Vector3f(-l.head.x(), l.head.y(), l.head.z())) << r->name;
    EXPECT_EQ(r->tail, Eigen::Vector3f(-l.tail.x(), l.tail.y(), l.tail.z())) << r->name;
    EXPECT_EQ(r->radius, l.radius);
    const std::string mirroredParent = l.parent.size() > 2 && l.parent.substr(l.parent.size() - 2) == ".L"
                                           ? l.parent.substr(0, l.parent.size() - 1) + "R"
                                           : l.parent;
    EXPECT_EQ(r->parent, mirroredParent);
  }
}

TEST(Figure, SkeletonLiesInsideTheSurface) {
  const Mesh& mesh = figure();
  for (const FigureBone& b : figureSkeleton()) {
    for (const Eigen::Vector3f& p : {b.head, b.tail, Eigen::Vector3f(0.5f * (b.head + b.tail))}) {
      EXPECT_NEAR(windingNumber(mesh, p), 1.0, 1e-3) << b.name << " at " << p.transpose();
      EXPECT_LT(figureField(p), 0.0f) << b.name;
    }
  }
  EXPECT_NEAR(windingNumber(mesh, Eigen::Vector3f(0.0f, 0.5f, 0.2f)), 0.0, 1e-3);  // between the legs
}

TEST(Figure, OptionsAreCheckedAndThreadsChangeNothing) {
  EXPECT_THROW(makeFigure({.resolution = 63}), std::invalid_argument);
  EXPECT_THROW(makeFigure({.resolution = 401}), std::invalid_argument);
  EXPECT_THROW(makeFigure({.resolution = 64, .relaxIterations = -1}), std::invalid_argument);
  const Mesh one = makeFigure({.resolution = 64, .threads = 1});
  const Mesh three = makeFigure({.resolution = 64, .threads = 3});
  EXPECT_EQ(one.triangles, three.triangles);
  EXPECT_EQ(one.positions, three.positions);
}

TEST(Figure, OtherResolutionsAndTheRawSurfaceAreClosedManifoldsToo) {
  for (int resolution : {64, 101}) {
    SCOPED_TRACE(resolution);
    expectClosedManifoldInOnePiece(makeFigure({.resolution = resolution}));
  }
  SCOPED_TRACE("no smoothing");
  expectClosedManifoldInOnePiece(makeFigure({.resolution = 80, .relaxIterations = 0}));
}

}  // namespace
}  // namespace posemls
