// METHOD.md's properties of the MLS deformer, on random rigs (fixed seeds), on meshes
// built in code and on ../shared/meshes/armadillo_14k.obj.

#include <gtest/gtest.h>

#include <filesystem>
#include <iostream>

#include "posemls/animation/pose_evaluation.h"
#include "posemls/mesh/mesh_io.h"
#include "posemls/mls/deformer.h"
#include "test_meshes.h"
#include "test_paths.h"

namespace posemls {
namespace {

constexpr TransformMode kAllModes[] = {TransformMode::Rigid, TransformMode::RigidFast, TransformMode::Similarity,
                                       TransformMode::Affine};
// The paper's focal falloff and the surface falloff (docs/DEFORMATION.md): METHOD.md's
// properties hold for both.
constexpr Falloff kFalloffs[] = {Falloff::Focal, Falloff::Surface};
// Each property with the paper's point pairs (reach 0, the default) and pairs that leave
// the segment toward the vertex.
constexpr float kReaches[] = {0.0f, 2.0f};
constexpr TransformMode kExactModes[] = {TransformMode::Rigid, TransformMode::Similarity, TransformMode::Affine};

struct Scene {
  std::string label;
  Mesh mesh;
};

std::vector<Scene> scenes() {
  std::vector<Scene> out;
  out.push_back({"sphere", test::sphereMesh(40, 60)});
  const auto armadillo = test::sharedMesh("armadillo_14k.obj");
  if (std::filesystem::exists(armadillo)) out.push_back({"armadillo_14k", loadMesh(armadillo)});
  return out;
}

float maxDistance(const std::vector<Eigen::Vector3f>& a, const std::vector<Eigen::Vector3f>& b) {
  float worst = 0.0f;
  for (std::size_t i = 0; i < a.size(); ++i) worst = std::max(worst, (a[i] - b[i]).norm());
  return worst;
}

bool allFinite(const std::vector<Eigen::Vector3f>& v) {
  for (const auto& p : v)
    if (!p.allFinite()) return false;
  return true;
}

Rig rigFor(const Mesh& mesh, unsigned seed, int count) {
  const BoundingBox box = boundingBox(mesh.positions);
  return test::randomRig(seed, count, box.min, box.max);
}

// A pose that moves the whole rig by one rigid motion: roots get it, children inherit.
Pose rigidMotionPose(const Rig& rig, const Eigen::Quaternionf& rotation, const Eigen::Vector3f& translation) {
  Pose pose = Pose::rest(rig.handles.size());
  for (std::size_t i = 0; i < rig.handles.size(); ++i) {
    if (rig.handles[i].parent >= 0) continue;
    const Eigen::Vector3f pivot = rig.handles[i].pivot();
    pose.locals[i].rotation = rotation;
    pose.locals[i].translation = translation + rotation * pivot - pivot;
  }
  return pose;
}

Pose randomPose(const Rig& rig, unsigned seed, float maxAngle, float maxTranslation) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<float> u(-1.0f, 1.0f);
  Pose pose = Pose::rest(rig.handles.size());
  for (auto& l : pose.locals) {
    l.rotation = test::randomRotation(rng, maxAngle);
    l.translation = maxTranslation * Eigen::Vector3f(u(rng), u(rng), u(rng));
  }
  return pose;
}

TEST(Deformer, RestPoseIsIdentityInEveryMode) {
  for (const Scene& scene : scenes()) {
    const float diagonal = boundingBox(scene.mesh.positions).diagonal();
    for (unsigned seed = 1; seed <= 3; ++seed) {
      const Rig rig = rigFor(scene.mesh, seed, 4 + int(seed) * 2);
      for (TransformMode mode : kAllModes)
        for (Falloff falloff : kFalloffs)
          for (float reach : kReaches) {
            DeformOptions options;
            options.mode = mode;
            options.weights.falloff = falloff;
            options.weights.reach = reach;
            const auto out = deformMesh(scene.mesh, rig, Pose::rest(rig.handles.size()), options);
            EXPECT_LT(maxDistance(out, scene.mesh.positions), 1e-5f * diagonal)
                << scene.label << " seed " << seed << " mode " << modeName(mode) << " " << falloffName(falloff) << " reach "
                << reach;
          }
    }
  }
}

TEST(Deformer, VertexAtPointHandleLandsOnItsPosedPosition) {
  for (const Scene& scene : scenes()) {
    const float diagonal = boundingBox(scene.mesh.positions).diagonal();
    for (unsigned seed = 10; seed < 13; ++seed) {
      Rig rig = rigFor(scene.mesh, seed, 6);
      std::vector<std::size_t> onHandle;
      // Put every point handle exactly on a mesh vertex.
      for (std::size_t i = 0; i < rig.handles.size(); ++i) {
        if (rig.handles[i].type != HandleType::Point) continue;
        const std::size_t v = (seed * 7919u + i * 104729u) % scene.mesh.positions.size();
        rig.handles[i].head = rig.handles[i].tail = scene.mesh.positions[v];
        onHandle.push_back(i), onHandle.push_back(v);
      }
      ASSERT_FALSE(onHandle.empty());
      const Pose pose = randomPose(rig, seed, 0.6f, 0.1f * diagonal);
      const auto posed = poseRig(rig, pose);
      for (TransformMode mode : kAllModes)
        for (Falloff falloff : kFalloffs)
          for (float reach : kReaches) {
            DeformOptions options;
            options.mode = mode;
            options.weights.falloff = falloff;
            options.weights.reach = reach;
            const auto out = deformMesh(scene.mesh, rig, pose, options);
            for (std::size_t k = 0; k < onHandle.size(); k += 2)
              EXPECT_LT((out[onHandle[k + 1]] - posed[onHandle[k]].head).norm(), 1e-5f * diagonal)
                  << scene.label << " seed " << seed << " mode " << modeName(mode) << " " << falloffName(falloff) << " reach "
                  << reach << " handle " << onHandle[k];
          }
    }
  }
}

TEST(Deformer, OneRigidMotionOfAllHandlesIsReproduced) {
  for (const Scene& scene : scenes()) {
    const float diagonal = boundingBox(scene.mesh.positions).diagonal();
    std::mt19937 rng(42);
    for (unsigned seed = 20; seed < 24; ++seed) {
      const Rig rig = rigFor(scene.mesh, seed, 8);
      const Eigen::Quaternionf rotation = test::randomRotation(rng, 2.5f);
      const Eigen::Vector3f translation = 0.3f * diagonal * Eigen::Vector3f::Random();
      const Pose pose = rigidMotionPose(rig, rotation, translation);
      std::vector<Eigen::Vector3f> expected;
      for (const auto& v : scene.mesh.positions) expected.push_back(rotation * v + translation);
      // The surface falloff at its best measured setting (alpha 3, frame weight 4): with the
      // weight floor at 1e-10 the sphere's seed 20 missed 1e-5 (2.5-5e-5, one vertex next to
      // a point handle, its twist set by weights near the floor); at 1e-6 it is 8e-6.
      for (TransformMode mode : kAllModes)
        for (Falloff falloff : kFalloffs)
          for (float reach : kReaches) {
            DeformOptions options;
            options.mode = mode;
            options.weights.falloff = falloff;
            options.weights.reach = reach;
            if (falloff == Falloff::Surface) options.weights.alpha = 3, options.frameWeight = 4;
            const float error = maxDistance(deformMesh(scene.mesh, rig, pose, options), expected) / diagonal;
            if (mode == TransformMode::RigidFast) {
              std::cout << "[rigid-fast] " << scene.label << " seed " << seed << " " << falloffName(falloff) << " rotation "
                        << Eigen::AngleAxisf(rotation).angle() * 180.0f / float(M_PI)
                        << " deg: max error / bbox diagonal = " << error << "\n";
              EXPECT_TRUE(std::isfinite(error));
            } else {
              EXPECT_LT(error, 1e-5f) << scene.label << " seed " << seed << " mode " << modeName(mode) << " "
                                      << falloffName(falloff) << " reach " << reach;
            }
          }
    }
  }
}

TEST(Deformer, SmallHandleChangeGivesSmallChange) {
  const Mesh mesh = test::sphereMesh(30, 40);
  const Rig rig = rigFor(mesh, 5, 6);
  const Pose pose = randomPose(rig, 5, 0.8f, 0.2f);
  for (TransformMode mode : kAllModes) {
    DeformOptions options;
    options.mode = mode;
    Deformer deformer(mesh, rig.deformationHandles(), options);
    std::vector<Eigen::Vector3f> a(mesh.positions.size()), b(mesh.positions.size());
    auto posed = poseRig(rig, pose);
    deformer.deform(posed, a);
    for (auto& p : posed) p.head += Eigen::Vector3f(1e-4f, -1e-4f, 1e-4f), p.tail += Eigen::Vector3f(1e-4f, -1e-4f, 1e-4f);
    deformer.deform(posed, b);
    // Every handle moved by 1.7e-4: no vertex moves much more (the map is Lipschitz).
    EXPECT_LT(maxDistance(a, b), 5e-3f) << modeName(mode);
    EXPECT_GT(maxDistance(a, b), 0.0f) << modeName(mode);
  }
}

TEST(Deformer, DegenerateCasesStayFinite) {
  const Mesh mesh = test::sphereMesh(20, 30);
  auto check = [&](const Rig& rig, float alpha, const std::string& label) {
    const Pose pose = randomPose(rig, 3, 1.0f, 0.3f);
    for (TransformMode mode : kAllModes)
      for (Falloff falloff : kFalloffs)
        for (float reach : kReaches) {
          DeformOptions options;
          options.mode = mode;
          options.weights.alpha = alpha;
          options.weights.falloff = falloff;
          options.weights.reach = reach;
          const auto out = deformMesh(mesh, rig, pose, options);
          EXPECT_TRUE(allFinite(out)) << label << " " << modeName(mode) << " " << falloffName(falloff) << " reach " << reach;
        }
  };
  Rig onVertex;
  onVertex.handles.push_back(RigHandle{{.name = "a", .head = mesh.positions[5], .tail = mesh.positions[5]}});
  onVertex.handles.push_back(RigHandle{{.name = "b", .head = mesh.positions[200], .tail = mesh.positions[200]}});
  check(onVertex, 1.0f, "vertex on a handle");
  // The other weights underflow there at a high alpha (a NaN in rigid-fast was suspected).
  for (float alpha : {3.0f, 4.0f, 6.0f}) check(onVertex, alpha, "vertex on a handle, alpha " + std::to_string(alpha));

  Rig coincident;
  coincident.handles.push_back(RigHandle{{.name = "a", .head = {0.2f, 0.1f, 0.0f}, .tail = {0.2f, 0.1f, 0.0f}}});
  coincident.handles.push_back(RigHandle{{.name = "b", .head = {0.2f, 0.1f, 0.0f}, .tail = {0.2f, 0.1f, 0.0f}}});
  check(coincident, 1.0f, "coincident handles");

  Rig zeroLength;
  zeroLength.handles.push_back(
      RigHandle{{.name = "bone", .type = HandleType::Ellipsoid, .head = {0, 0.5f, 0}, .tail = {0, 0.5f, 0}}});
  zeroLength.handles.push_back(RigHandle{{.name = "p", .head = {0, -0.5f, 0}, .tail = {0, -0.5f, 0}}});
  check(zeroLength, 1.0f, "zero-length ellipsoid");

  check(rigFor(mesh, 8, 5), 0.0f, "alpha = 0");
  check(rigFor(mesh, 9, 5), 4.0f, "alpha = 4");

  Rig single;
  single.handles.push_back(RigHandle{{.name = "only", .head = {0, 0, 0}, .tail = {0, 0, 0}}});
  check(single, 1.0f, "one point handle");
  Rig singleBone;
  singleBone.handles.push_back(
      RigHandle{{.name = "only", .type = HandleType::Ellipsoid, .head = {0, -0.5f, 0}, .tail = {0, 0.5f, 0}}});
  check(singleBone, 1.0f, "one ellipsoid");
}

TEST(Deformer, ZeroLengthEllipsoidActsAsPointHandle) {
  const Mesh mesh = test::sphereMesh(20, 30);
  Rig asPoints, asBones;
  for (int i = 0; i < 3; ++i) {
    const Eigen::Vector3f at(0.3f * float(i) - 0.3f, 0.2f * float(i), 0.1f);
    asPoints.handles.push_back(RigHandle{{.name = "h" + std::to_string(i), .head = at, .tail = at, .radius = 0.1f}});
    asBones.handles.push_back(
        RigHandle{{.name = "h" + std::to_string(i), .type = HandleType::Ellipsoid, .head = at, .tail = at, .radius = 0.1f}});
  }
  const Pose pose = randomPose(asPoints, 4, 0.5f, 0.2f);
  for (TransformMode mode : kAllModes) {
    DeformOptions options;
    options.mode = mode;
    EXPECT_LT(maxDistance(deformMesh(mesh, asPoints, pose, options), deformMesh(mesh, asBones, pose, options)), 1e-6f)
        << modeName(mode);
  }
}

// Paper Fig. 5: twisting an ellipsoid about its own axis twists the mesh around the bone.
TEST(Deformer, EllipsoidTwistTwistsTheBar) {
  const Mesh bar = test::barMesh(4.0f, 0.25f, 80);
  Rig rig;
  rig.handles.push_back(
      RigHandle{{.name = "left", .type = HandleType::Ellipsoid, .head = {0, 0, 0}, .tail = {2, 0, 0}, .radius = 0.2f}});
  rig.handles.push_back(
      RigHandle{{.name = "right", .type = HandleType::Ellipsoid, .head = {2, 0, 0}, .tail = {4, 0, 0}, .radius = 0.2f}, 0});
  Pose pose = Pose::rest(2);
  const float twist = float(M_PI) / 2.0f;
  pose.locals[1].rotation = Eigen::AngleAxisf(twist, Eigen::Vector3f::UnitX());
  // The angle a vertex turned about the x axis.
  auto turned = [](const Eigen::Vector3f& rest, const Eigen::Vector3f& posed) {
    return std::atan2(rest.y() * posed.z() - rest.z() * posed.y(), rest.y() * posed.y() + rest.z() * posed.z());
  };
  for (TransformMode mode : kAllModes) {
    DeformOptions options;
    options.mode = mode;
    const auto out = deformMesh(bar, rig, pose, options);
    float leftEnd = 0, rightEnd = 0, middle = 0;
    int nl = 0, nr = 0, nm = 0;
    for (std::size_t v = 0; v < bar.positions.size(); ++v) {
      const float x = bar.positions[v].x(), angle = turned(bar.positions[v], out[v]);
      if (x < 0.2f) leftEnd += angle, ++nl;
      if (x > 3.8f) rightEnd += angle, ++nr;
      if (std::fabs(x - 2.0f) < 0.1f) middle += angle, ++nm;
      // The twist keeps each vertex at its distance from the axis (up to small bulging);
      // affine blends the two rotations linearly and so thins the middle, as skinning does.
      if (mode != TransformMode::Affine) {
        EXPECT_NEAR(out[v].tail<2>().norm(), 0.25f, 0.05f) << modeName(mode);
      }
    }
    leftEnd /= float(nl), rightEnd /= float(nr), middle /= float(nm);
    std::cout << "[twist] " << modeName(mode) << ": left end " << leftEnd * 180 / M_PI << " deg, middle " << middle * 180 / M_PI
              << ", right end " << rightEnd * 180 / M_PI << " (bone twisted 90)\n";
    EXPECT_GT(rightEnd, 0.6f * twist) << modeName(mode);
    EXPECT_LT(std::fabs(leftEnd), 0.4f * twist) << modeName(mode);
    EXPECT_GT(middle, leftEnd) << modeName(mode);
    EXPECT_GT(rightEnd, middle) << modeName(mode);
  }
  // Point pairs with a reach twist too, but where the two bones blend their posed points
  // blend as skinning's do, and the joint thins (docs/DEFORMATION.md, the reach's price):
  // 0.25 -> about 0.18 at reach 2, where the paper's pairs keep it.
  DeformOptions reach;
  reach.weights.reach = 2.0f;
  const auto out = deformMesh(bar, rig, pose, reach), paper = deformMesh(bar, rig, pose, DeformOptions{});
  float thinnest = 1.0f, thinnestPaper = 1.0f, rightEnd = 0.0f;
  int nr = 0;
  for (std::size_t v = 0; v < bar.positions.size(); ++v) {
    const Eigen::Vector3f& p = bar.positions[v];
    if (p.x() > 3.8f) rightEnd += turned(p, out[v]), ++nr;
    if (std::fabs(p.x() - 2.0f) > 0.3f || p.tail<2>().norm() < 0.2f) continue;  // the skin by the joint
    thinnest = std::min(thinnest, out[v].tail<2>().norm());
    thinnestPaper = std::min(thinnestPaper, paper[v].tail<2>().norm());
  }
  EXPECT_GT(rightEnd / float(nr), 0.9f * twist);
  EXPECT_GT(thinnestPaper, 0.245f);
  EXPECT_LT(thinnest, 0.2f);
  EXPECT_GT(thinnest, 0.15f);
}

TEST(Deformer, RigidFitMatchesSvdOnRandomPoses) {
  // The exact rigid mode against a double-precision SVD of each vertex's covariance,
  // compared through the resulting positions; with the paper's point pairs (reach 0) and
  // pairs that leave the segment toward v by up to `reach` radii.
  const Mesh mesh = test::sphereMesh(25, 35);
  const Rig rig = rigFor(mesh, 31, 7);
  const Pose pose = randomPose(rig, 31, 1.2f, 0.3f);
  for (float reach : {0.0f, 2.0f, 6.0f}) {
    DeformOptions options;
    options.weights.reach = reach;
    Deformer deformer(mesh, rig.deformationHandles(), options);
    std::vector<Eigen::Vector3f> out(mesh.positions.size());
    const auto posed = poseRig(rig, pose);
    deformer.deform(posed, out);
    const HandleWeights& w = deformer.weights();
    for (std::size_t v = 0; v < mesh.positions.size(); v += 13) {
      Eigen::Vector3d ps = Eigen::Vector3d::Zero(), qs = Eigen::Vector3d::Zero();
      std::vector<Eigen::Vector3d> p, q;
      for (std::size_t i = 0; i < rig.handles.size(); ++i) {
        const Handle& h = rig.handles[i];
        const double lambda = w.lambdasOf(i) ? w.lambdasOf(i)[v] : 0.0;
        const Eigen::Vector3d e = h.head.cast<double>() + lambda * (h.tail - h.head).cast<double>();
        const Eigen::Vector3d ePosed = posed[i].head.cast<double>() + lambda * (posed[i].tail - posed[i].head).cast<double>();
        // Toward v by min(|v - e|, reach * radius); the offset moves with the bone.
        const Eigen::Vector3d toVertex = mesh.positions[v].cast<double>() - e;
        const double out = w.lambdasOf(i) ? std::min(toVertex.norm(), double(reach) * h.radius) : 0.0;
        const Eigen::Vector3d offset = out > 0.0 ? Eigen::Vector3d(out * toVertex.normalized()) : Eigen::Vector3d::Zero();
        p.push_back(e + offset);
        q.push_back(ePosed + posed[i].linear.cast<double>() * offset);
        ps += w.weightsOf(i)[v] * p.back();
        qs += w.weightsOf(i)[v] * q.back();
      }
      Eigen::Matrix3d c = Eigen::Matrix3d::Zero();
      for (std::size_t i = 0; i < rig.handles.size(); ++i) {
        const double wi = w.weightsOf(i)[v];
        c += wi * (q[i] - qs) * (p[i] - ps).transpose();
        if (w.lambdasOf(i)) {
          const double l = rig.handles[i].semiMajor();
          c += wi * options.frameWeight * l * l * posed[i].linear.cast<double>();
        }
      }
      Eigen::JacobiSVD<Eigen::Matrix3d> svd(c, Eigen::ComputeFullU | Eigen::ComputeFullV);
      Eigen::Matrix3d d = Eigen::Matrix3d::Identity();
      d(2, 2) = (svd.matrixU() * svd.matrixV().transpose()).determinant() < 0 ? -1 : 1;
      const Eigen::Matrix3d r = svd.matrixU() * d * svd.matrixV().transpose();
      const Eigen::Vector3d expected = r * (mesh.positions[v].cast<double>() - ps) + qs;
      EXPECT_LT((expected - out[v].cast<double>()).norm(), 2e-5) << "vertex " << v << " reach " << reach;
    }
    EXPECT_EQ(w.keeps.empty(), reach == 0.0f);
  }
}

TEST(Deformer, RejectsMismatchedSizes) {
  const Mesh mesh = test::sphereMesh(10, 10);
  const Rig rig = rigFor(mesh, 2, 3);
  Deformer deformer(mesh, rig.deformationHandles());
  std::vector<Eigen::Vector3f> out(mesh.positions.size() - 1);
  EXPECT_THROW(deformer.deform(poseRig(rig, Pose::rest(3)), out), SolveError);
  std::vector<Eigen::Vector3f> right(mesh.positions.size());
  EXPECT_THROW(deformer.deform(std::vector<PosedHandle>(2), right), SolveError);
}

TEST(Deformer, ModeNamesRoundTrip) {
  for (TransformMode mode : kAllModes) EXPECT_EQ(modeFromName(modeName(mode)), mode);
  EXPECT_THROW(modeFromName("stretchy"), SolveError);
  EXPECT_EQ(distanceFromName("topological"), DistanceType::Topological);
  EXPECT_THROW(distanceFromName("manhattan"), SolveError);
}

}  // namespace
}  // namespace posemls
