// Bone heat as MLS weights (Falloff::Heat), the ARAP post-pass and the weight-free triangle
// damage the quality benchmark scores every method with (issue 33).

#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <algorithm>

#include "figure_scene.h"
#include "posemls/mls/arap_refiner.h"
#include "posemls/mls/deformation_metrics.h"
#include "posemls/mls/deformer.h"
#include "posemls/mls/weights.h"
#include "posemls/rig/pose.h"
#include "test_meshes.h"

namespace posemls {
namespace {

WeightOptions heat(float power = 1.0f) {
  WeightOptions o;
  o.falloff = Falloff::Heat;
  o.alpha = power;
  return o;
}

// A tube along x from 0 to 2 with a bone over each half.
struct Limb {
  Mesh mesh = test::barMesh(2.0f, 0.2f, 40);
  Rig rig;
  Limb() {
    rig.handles.push_back(RigHandle{{.name = "upper", .type = HandleType::Ellipsoid, .head = {0.0f, 0, 0}, .tail = {1.0f, 0, 0}, .radius = 0.15f}});
    rig.handles.push_back(RigHandle{{.name = "lower", .type = HandleType::Ellipsoid, .head = {1.0f, 0, 0}, .tail = {2.0f, 0, 0}, .radius = 0.15f}, 0});
  }
};

TEST(HeatWeights, SumToOneEachBoneOwnsItsHalfAndTheJointBlends) {
  const Limb limb;
  const HandleWeights w = computeWeights(limb.mesh, limb.rig.deformationHandles(), heat());
  for (std::size_t v = 0; v < limb.mesh.positions.size(); ++v) {
    const float x = limb.mesh.positions[v].x();
    EXPECT_NEAR(w.weightsOf(0)[v] + w.weightsOf(1)[v], 1.0f, 1e-5f);
    if (x < 0.5f) {
      EXPECT_GT(w.weightsOf(0)[v], 0.9f) << x;
    } else if (x > 1.5f) {
      EXPECT_GT(w.weightsOf(1)[v], 0.9f) << x;
    } else if (std::fabs(x - 1.0f) < 0.03f) {
      EXPECT_NEAR(w.weightsOf(0)[v], 0.5f, 0.15f) << x;
    }
  }
}

TEST(HeatWeights, TheSameAtAnyScale) {
  // Blender's bone heat gives every vertex group empty on a 0.25-unit horse; ours is scale free.
  const Limb limb;
  const HandleWeights reference = computeWeights(limb.mesh, limb.rig.deformationHandles(), heat());
  for (float scale : {0.001f, 1000.0f}) {
    Limb scaled;
    for (Eigen::Vector3f& p : scaled.mesh.positions) p *= scale;
    for (RigHandle& h : scaled.rig.handles) h.head *= scale, h.tail *= scale, h.radius *= scale;
    const HandleWeights w = computeWeights(scaled.mesh, scaled.rig.deformationHandles(), heat());
    for (std::size_t i = 0; i < w.weights.size(); ++i) ASSERT_NEAR(w.weights[i], reference.weights[i], 2e-3f) << scale;
  }
}

TEST(HeatWeights, APowerSharpensTheJoint) {
  const Limb limb;
  const HandleWeights soft = computeWeights(limb.mesh, limb.rig.deformationHandles(), heat(1.0f));
  const HandleWeights sharp = computeWeights(limb.mesh, limb.rig.deformationHandles(), heat(2.0f));
  for (std::size_t v = 0; v < limb.mesh.positions.size(); ++v) {
    const float x = limb.mesh.positions[v].x();
    if (x > 0.6f && x < 0.9f) {
      EXPECT_GT(sharp.weightsOf(0)[v], soft.weightsOf(0)[v]) << x;
    }
  }
}

TEST(HeatWeights, PiecesAndUnusedVerticesStayFinite) {
  // Two separate spheres, one around each point handle, and a vertex no face uses.
  Mesh mesh = test::sphereMesh(10, 16, 0.5f);
  const std::size_t first = mesh.positions.size();
  const Mesh other = test::sphereMesh(10, 16, 0.5f);
  for (const Eigen::Vector3f& p : other.positions) mesh.positions.push_back(p + Eigen::Vector3f(3, 0, 0));
  for (const Triangle& t : other.triangles)
    mesh.triangles.push_back({t[0] + std::uint32_t(first), t[1] + std::uint32_t(first), t[2] + std::uint32_t(first)});
  mesh.positions.push_back({1.5f, 5.0f, 0.0f});
  Rig rig;
  rig.handles.push_back(RigHandle{{.name = "a", .head = {0, 0, 0}, .tail = {0, 0, 0}, .radius = 0.1f}});
  rig.handles.push_back(RigHandle{{.name = "b", .head = {3, 0, 0}, .tail = {3, 0, 0}, .radius = 0.1f}});
  const HandleWeights w = computeWeights(mesh, rig.deformationHandles(), heat());
  for (float value : w.weights) ASSERT_TRUE(std::isfinite(value));
  EXPECT_GT(w.weightsOf(0)[0], 0.99f);
  EXPECT_GT(w.weightsOf(1)[first], 0.99f);
  EXPECT_NEAR(w.weightsOf(0)[mesh.positions.size() - 1] + w.weightsOf(1)[mesh.positions.size() - 1], 1.0f, 1e-5f);
}

TEST(HeatWeights, ReportProgressAndStopWhenCancelled) {
  const test::FigureScene& scene = test::smallFigureScene();
  std::vector<double> fractions;
  const HandleWeights w = computeWeights(scene.mesh, scene.rig.deformationHandles(), heat(), [&](double f) {
    fractions.push_back(f);
    return true;
  });
  ASSERT_GE(fractions.size(), 4u);
  EXPECT_TRUE(std::is_sorted(fractions.begin(), fractions.end()));
  EXPECT_DOUBLE_EQ(fractions.back(), 1.0);
  int calls = 0;
  EXPECT_THROW(computeWeights(scene.mesh, scene.rig.deformationHandles(), heat(), [&](double) { return ++calls < 2; }),
               Cancelled);
}

TEST(HeatWeights, ARigidMotionOfTheRigMovesTheFigureRigidly) {
  // METHOD.md: with every handle moved by one rigid motion, the rigid fit reproduces it.
  const test::FigureScene& scene = test::smallFigureScene();
  DeformOptions options;
  options.weights = heat(2.0f);
  const Deformer deformer(scene.mesh, scene.rig.deformationHandles(), options);
  Pose pose = Pose::rest(scene.rig.handles.size());
  const Eigen::Quaternionf turn(Eigen::AngleAxisf(0.7f, Eigen::Vector3f(1, 2, 3).normalized()));
  const Eigen::Vector3f shift(0.3f, -0.2f, 0.5f);
  for (std::size_t i = 0; i < scene.rig.handles.size(); ++i)
    if (scene.rig.handles[i].parent < 0) {
      const Eigen::Vector3f& p = scene.rig.handles[i].pivot();
      pose.locals[i].rotation = turn;
      pose.locals[i].translation = shift + turn * p - p;  // L x = R (x - p) + p + t = R x + shift
    }
  const Eigen::Affine3f motion = Eigen::Translation3f(shift) * turn;
  std::vector<Eigen::Vector3f> out(scene.mesh.positions.size());
  deformer.deform(poseRig(scene.rig, pose), out);
  const float diagonal = boundingBox(scene.mesh.positions).diagonal();
  for (std::size_t v = 0; v < out.size(); ++v)
    ASSERT_LT((out[v] - motion * scene.mesh.positions[v]).norm(), 1e-4f * diagonal) << v;
}

TEST(ArapRefiner, KeepsARigidMotionAndStraightensAStretch) {
  const Mesh& mesh = test::smallFigureScene().mesh;
  const ArapRefiner refiner(mesh, 0.01f);
  const Eigen::Affine3f motion = Eigen::Translation3f(1, 2, 3) * Eigen::AngleAxisf(1.0f, Eigen::Vector3f::UnitY());
  std::vector<Eigen::Vector3f> moved;
  for (const Eigen::Vector3f& p : mesh.positions) moved.push_back(motion * p);
  std::vector<Eigen::Vector3f> refined = moved;
  refiner.refine(refined, 3);
  for (std::size_t v = 0; v < moved.size(); ++v) ASSERT_LT((refined[v] - moved[v]).norm(), 1e-4f * 4.0f) << v;

  // Stretch the upper half by 30% along y: the pass brings the edges back toward rest.
  std::vector<Eigen::Vector3f> stretched = mesh.positions;
  for (Eigen::Vector3f& p : stretched)
    if (p.y() > 0.0f) p.y() *= 1.3f;
  std::vector<Eigen::Vector3f> relaxed = stretched;
  refiner.refine(relaxed, 3);
  EXPECT_LT(edgeStretch(mesh.positions, relaxed, mesh.triangles).mean,
            0.7 * edgeStretch(mesh.positions, stretched, mesh.triangles).mean);
}

TEST(ArapRefiner, RefusesABadPullOrSize) {
  const Mesh mesh = test::sphereMesh(8, 12);
  EXPECT_THROW(ArapRefiner(mesh, 0.0f), SolveError);
  EXPECT_THROW(ArapRefiner(mesh, std::nanf("")), SolveError);
  const ArapRefiner refiner(mesh, 1.0f);
  std::vector<Eigen::Vector3f> wrong(3);
  EXPECT_THROW(refiner.refine(wrong, 1), SolveError);
}

TEST(TriangleDamage, CountsFoldsAndCollapsesWithoutWeights) {
  const Mesh& mesh = test::smallFigureScene().mesh;
  const Eigen::Affine3f motion = Eigen::Translation3f(1, 0, 0) * Eigen::AngleAxisf(2.5f, Eigen::Vector3f(1, 1, 0).normalized());
  std::vector<Eigen::Vector3f> moved;
  for (const Eigen::Vector3f& p : mesh.positions) moved.push_back(motion * p);
  const TriangleDamage none = triangleDamage(mesh.positions, moved, mesh.triangles);
  EXPECT_EQ(none.folded, 0u);  // a large rotation alone folds nothing
  EXPECT_EQ(none.collapsed, 0u);

  // Reflect one corner across its opposite edge: that triangle turns over, a dent would not.
  const Triangle& t = mesh.triangles[mesh.triangles.size() / 2];
  std::vector<Eigen::Vector3f> folded = mesh.positions;
  const Eigen::Vector3f &a = mesh.positions[t[0]], &b = mesh.positions[t[1]], &c = mesh.positions[t[2]];
  const Eigen::Vector3f foot = b + (a - b).dot((c - b).normalized()) * (c - b).normalized();
  folded[t[0]] = a + 2.0f * (foot - a);
  EXPECT_GE(triangleDamage(mesh.positions, folded, mesh.triangles).folded, 1u);

  // Flatten everything onto the plane x = 0: the triangles facing +-x collapse.
  std::vector<Eigen::Vector3f> flat = mesh.positions;
  for (Eigen::Vector3f& p : flat) p.x() *= 0.05f;
  EXPECT_GT(triangleDamage(mesh.positions, flat, mesh.triangles).collapsed, mesh.triangles.size() / 10);
}

}  // namespace
}  // namespace posemls
