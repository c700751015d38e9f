// Range safety of the deformer: a result is finite or deform() throws SolveError naming a
// handle; NaN is never returned as a result. Two point handles on the human at alpha 10
// in rigid-fast mode used to give NaN on 2,029 of its 6,890 vertices (a total weight below
// the smallest normal float had an infinite inverse); a radius near 1e38 or a pose scale of
// 1e30 gave NaN everywhere, in every mode.

#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <filesystem>
#include <limits>

#include "mls/mls_kernels.h"
#include "posemls/animation/pose_evaluation.h"
#include "posemls/mesh/mesh_io.h"
#include "posemls/mls/deformer.h"
#include "posemls/rig/pose.h"
#include "test_handles.h"
#include "test_meshes.h"
#include "test_paths.h"

namespace posemls {
namespace {

constexpr TransformMode kModes[] = {TransformMode::Rigid, TransformMode::RigidFast, TransformMode::Similarity,
                                    TransformMode::Affine};

std::size_t nonFinite(const std::vector<Eigen::Vector3f>& positions) {
  std::size_t count = 0;
  for (const auto& p : positions) count += !p.allFinite();
  return count;
}

TEST(DeformerRange, TwoPointHandlesAtAHighAlphaStayFinite) {
  const auto path = test::sharedMesh("human_man.obj");
  if (!std::filesystem::exists(path)) GTEST_SKIP() << "no " << path;
  const Mesh human = loadMesh(path);
  Eigen::AlignedBox3f box;
  for (const auto& p : human.positions) box.extend(p);
  const Eigen::Vector3f lo = box.min(), hi = box.max();
  Rig rig;
  rig.handles = {test::point("a", lo + 0.25f * (hi - lo), -1), test::point("b", lo + 0.75f * (hi - lo), -1)};
  for (Handle& h : rig.handles) h.radius = 0.05f * (hi - lo).norm();
  Pose pose = Pose::rest(2);
  pose.locals[1].translation = 0.1f * (hi - lo);
  pose.locals[1].rotation = Eigen::AngleAxisf(0.8f, Eigen::Vector3f::UnitZ());
  for (const float alpha : {10.0f, 50.0f}) {
    DeformOptions options;
    options.mode = TransformMode::RigidFast;
    options.weights.alpha = alpha;
    const auto out = deformMesh(human, rig, pose, options);
    EXPECT_EQ(nonFinite(out), 0u) << "alpha " << alpha;
  }
}

TEST(DeformerRange, HugeRadiusOrPoseScaleThrowsInsteadOfNaN) {
  const Mesh sphere = test::sphereMesh(10, 12);
  for (const TransformMode mode : kModes) {
    DeformOptions options;
    options.mode = mode;
    Rig huge;
    huge.handles = {test::point("far", {0, 0, 0}, -1), test::point("near", {1, 0, 0}, -1)};
    huge.handles[0].radius = 1e38f;
    Pose shifted = Pose::rest(2);
    shifted.locals[1].translation = {0.5f, 0, 0};
    std::vector<Eigen::Vector3f> out;
    const std::string message = test::errorOf<SolveError>([&] { out = deformMesh(sphere, huge, shifted, options); });
    // Either a finite result or a clear error, never NaN.
    if (message == "(no error)") EXPECT_EQ(nonFinite(out), 0u) << modeName(mode);
    else
      EXPECT_NE(message.find("came out non-finite"), std::string::npos) << message;

    Rig pair;
    pair.handles = {test::point("root", {0, 0, 0}, -1), test::point("tip", {0.5f, 0, 0}, 0)};
    Pose scaled = Pose::rest(2);
    scaled.locals[1].scale = Eigen::Vector2f::Constant(1e30f);  // finite, but the fit's squares overflow
    out.clear();
    const std::string scaledMessage = test::errorOf<SolveError>([&] { out = deformMesh(sphere, pair, scaled, options); });
    if (scaledMessage == "(no error)") EXPECT_EQ(nonFinite(out), 0u) << modeName(mode);
    else
      EXPECT_NE(scaledMessage.find("handle '"), std::string::npos) << scaledMessage;
  }
}

// The deformer checks each block's output as it writes it: the first bad vertex of a
// block is found whatever the coordinate and kind (NaN, +Inf, -Inf, beyond 1e18, where a
// float's lengths overflow: issue 37's pose scale of 3e38), and a block within it passes.
TEST(DeformerRange, BlockCheckFindsTheFirstNonFiniteVertex) {
  constexpr int kCount = 64;
  std::vector<float> xyz(3 * kCount);
  for (int k = 0; k < 3 * kCount; ++k) xyz[std::size_t(k)] = float(k) * 1e16f - 1e18f;  // large, within the limit
  EXPECT_EQ(kernels::firstNonFinite(xyz.data(), kCount), kCount);
  EXPECT_EQ(kernels::firstNonFinite(xyz.data(), 0), 0);
  const float bad[] = {std::numeric_limits<float>::quiet_NaN(), std::numeric_limits<float>::infinity(),
                       -std::numeric_limits<float>::infinity(), 3e38f, -1.5e18f};
  for (const float value : bad) {
    for (const int coordinate : {0, 1, 2}) {
      std::vector<float> block = xyz;
      block[3 * 41 + std::size_t(coordinate)] = value;
      block[3 * 57] = value;
      EXPECT_EQ(kernels::firstNonFinite(block.data(), kCount), 41) << value << " in coordinate " << coordinate;
      EXPECT_EQ(kernels::firstNonFinite(block.data(), 41), 41);  // past the count is not read
    }
  }
}

}  // namespace
}  // namespace posemls
