// Marching cubes: closed, manifold, outward-facing surfaces on the iso-set, with no
// zero-area triangles, even for samples exactly at iso and for noise.

#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <map>
#include <numeric>
#include <random>
#include <stdexcept>
#include <utility>

#include "figure/marching_cubes.h"  // a private header of core (core/src is on the tests' include path)
#include "mesh_topology.h"

namespace posemls {
namespace {

using test::analyse;
using test::expectClosedManifold;
using test::Topology;

ScalarGrid sphereGrid(float radius, float spacing, float lipschitz = 0.0f) {
  const int n = static_cast<int>(std::ceil(2.0f * (radius + 2.0f * spacing) / spacing)) + 1;
  const Eigen::Vector3f origin = Eigen::Vector3f::Constant(-0.5f * spacing * float(n - 1));
  return sampleGrid([radius](const Eigen::Vector3f& p) { return p.norm() - radius; }, origin, spacing, Eigen::Vector3i(n, n, n),
                    2, lipschitz);
}

TEST(MarchingCubes, SphereIsClosedManifoldOutwardAndOnTheSphere) {
  const float radius = 0.7f, spacing = 0.05f;
  const Mesh mesh = marchingCubes(sphereGrid(radius, spacing));
  ASSERT_GT(mesh.vertexCount(), 1000u);
  const Topology t = analyse(mesh);
  expectClosedManifold(t, 1);
  EXPECT_EQ(mesh.vertexCount() + mesh.faceCount() - 3 * mesh.faceCount() / 2, 2u);  // Euler: a sphere
  const double exact = 4.0 / 3.0 * M_PI * radius * radius * radius;
  EXPECT_GT(t.signedVolume, 0.0);  // counter-clockwise seen from outside
  EXPECT_NEAR(t.signedVolume, exact, 0.02 * exact);
  float worst = 0;
  for (const auto& p : mesh.positions) worst = std::max(worst, std::abs(p.norm() - radius));
  EXPECT_LT(worst, spacing);
  EXPECT_LT(worst, 0.05f * spacing);  // linear interpolation of a distance is in fact much closer
}

TEST(MarchingCubes, FaceNormalsPointAwayFromTheInside) {
  const Mesh mesh = marchingCubes(sphereGrid(0.5f, 0.05f));
  for (const Triangle& f : mesh.triangles) {
    const Eigen::Vector3f a = mesh.positions[f[0]], b = mesh.positions[f[1]], c = mesh.positions[f[2]];
    EXPECT_GT((b - a).cross(c - a).dot(a + b + c), 0.0f);
  }
}

TEST(MarchingCubes, NarrowBandSamplingGivesTheSameSurface) {
  const Mesh full = marchingCubes(sphereGrid(0.6f, 0.04f));
  const Mesh band = marchingCubes(sphereGrid(0.6f, 0.04f, 1.0f));
  ASSERT_EQ(full.vertexCount(), band.vertexCount());
  ASSERT_EQ(full.faceCount(), band.faceCount());
  EXPECT_EQ(full.triangles, band.triangles);
  for (std::size_t v = 0; v < full.vertexCount(); ++v) EXPECT_EQ(full.positions[v], band.positions[v]);
}

TEST(MarchingCubes, SamplesExactlyAtIsoGiveNoCoincidentVerticesOrZeroAreaFaces) {
  // A sphere of radius 4 cells through nodes, and a plane through a whole layer of nodes.
  const auto check = [](const std::function<float(const Eigen::Vector3f&)>& field) {
    const ScalarGrid grid = sampleGrid(field, Eigen::Vector3f::Constant(-6.0f), 1.0f, Eigen::Vector3i(13, 13, 13), 1);
    ASSERT_TRUE(std::count(grid.values.begin(), grid.values.end(), 0.0f) > 0);
    const Mesh mesh = marchingCubes(grid);
    ASSERT_GT(mesh.faceCount(), 0u);
    EXPECT_EQ(analyse(mesh).degenerateFaces, 0);
    std::vector<std::array<float, 3>> sorted;
    for (const auto& p : mesh.positions) sorted.push_back({p.x(), p.y(), p.z()});
    std::sort(sorted.begin(), sorted.end());
    EXPECT_EQ(std::adjacent_find(sorted.begin(), sorted.end()), sorted.end()) << "two vertices coincide";
  };
  check([](const Eigen::Vector3f& p) { return p.norm() - 4.0f; });
  check([](const Eigen::Vector3f& p) {  // a box whose faces lie on node layers
    return std::max({std::abs(p.x()), std::abs(p.y()), std::abs(p.z())}) - 3.0f;
  });
}

TEST(MarchingCubes, NoiseGivesAClosedManifoldThroughEveryAmbiguousFace) {
  // Random samples hit every cell pattern, ambiguous faces included; a positive outer
  // layer keeps the surface off the grid's edge.
  std::mt19937 rng(7);
  std::uniform_real_distribution<float> noise(-1.0f, 1.0f);
  ScalarGrid grid;
  grid.size = {24, 24, 24};
  grid.values.resize(24 * 24 * 24);
  for (int k = 0; k < 24; ++k)
    for (int j = 0; j < 24; ++j)
      for (int i = 0; i < 24; ++i) {
        const bool rim = i == 0 || j == 0 || k == 0 || i == 23 || j == 23 || k == 23;
        grid.values[grid.index(i, j, k)] = rim ? 1.0f : noise(rng);
      }
  const Mesh mesh = marchingCubes(grid);
  ASSERT_GT(mesh.faceCount(), 10000u);
  expectClosedManifold(analyse(mesh));
}

TEST(MarchingCubes, AllOutsideGivesAnEmptyMesh) {
  ScalarGrid grid;
  grid.size = {4, 4, 4};
  grid.values.assign(64, 1.0f);
  const Mesh mesh = marchingCubes(grid);
  EXPECT_EQ(mesh.vertexCount(), 0u);
  EXPECT_EQ(mesh.faceCount(), 0u);
}

TEST(MarchingCubes, RejectsBadInput) {
  ScalarGrid grid;
  grid.size = {3, 3, 3};
  grid.values.assign(26, 1.0f);
  EXPECT_THROW(marchingCubes(grid), std::invalid_argument);
  grid.values.assign(27, 1.0f);
  grid.values[13] = std::nanf("");
  EXPECT_THROW(marchingCubes(grid), std::invalid_argument);
  grid.values[13] = -1.0f;
  EXPECT_THROW(marchingCubes(grid, 0.0f, 0.5f), std::invalid_argument);
  EXPECT_EQ(marchingCubes(grid).faceCount(), 8u);  // one corner inside each of 8 cells
}

TEST(MarchingCubes, SamplingRethrowsTheFieldsErrorAndRejectsBadGrids) {
  const auto field = [](const Eigen::Vector3f& p) -> float {
    if (p.z() > 2.5f) throw std::runtime_error("field failed");
    return p.norm();
  };
  EXPECT_THROW(sampleGrid(field, Eigen::Vector3f::Zero(), 1.0f, Eigen::Vector3i(4, 4, 4), 2), std::runtime_error);
  EXPECT_THROW(sampleGrid(field, Eigen::Vector3f::Zero(), 0.0f, Eigen::Vector3i(4, 4, 4)), std::invalid_argument);
  EXPECT_THROW(sampleGrid(field, Eigen::Vector3f::Zero(), 1.0f, Eigen::Vector3i(0, 4, 4)), std::invalid_argument);
  const ScalarGrid grid = sampleGrid(field, Eigen::Vector3f(-1, -1, -1), 1.0f, Eigen::Vector3i(3, 3, 3), 3);
  EXPECT_FLOAT_EQ(grid.values[grid.index(1, 1, 1)], 0.0f);
  EXPECT_FLOAT_EQ(grid.values[grid.index(2, 1, 1)], 1.0f);
}

}  // namespace
}  // namespace posemls
