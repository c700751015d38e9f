// Morph-target encodings on synthetic bakes whose answer is known.

#include <gtest/gtest.h>

#include <random>

#include "posemls/base/errors.h"
#include "posemls/export/morph_targets.h"

namespace posemls {
namespace {

/// A bake of `frames` frames over `vertices` random rest points, each frame a random
/// combination of `rank` fixed displacement fields.
BakedAnimation lowRankBake(std::size_t vertices, std::size_t frames, std::size_t rank, std::vector<Eigen::Vector3f>& rest) {
  std::mt19937 random(1);
  std::normal_distribution<float> normal;
  rest.resize(vertices);
  for (auto& p : rest) p = Eigen::Vector3f(normal(random), normal(random), normal(random));
  std::vector<std::vector<Eigen::Vector3f>> fields(rank, std::vector<Eigen::Vector3f>(vertices));
  for (auto& field : fields)
    for (auto& d : field) d = 0.1f * Eigen::Vector3f(normal(random), normal(random), normal(random));
  BakedAnimation baked;
  baked.vertexCount = vertices;
  for (std::size_t f = 0; f < frames; ++f) {
    baked.frames.push_back(double(f));
    baked.times.push_back(double(f) / 30.0);
    std::vector<float> c(rank);
    for (auto& x : c) x = normal(random);
    for (std::size_t v = 0; v < vertices; ++v) {
      Eigen::Vector3f p = rest[v];
      for (std::size_t k = 0; k < rank; ++k) p += c[k] * fields[k][v];
      baked.positions.push_back(p);
    }
  }
  return baked;
}

TEST(MorphTargets, CompressionFindsTheRankOfLowRankMotion) {
  std::vector<Eigen::Vector3f> rest;
  const BakedAnimation baked = lowRankBake(2000, 40, 4, rest);
  const MorphTargets targets = compressedTargets(baked, rest, {}, {1e-4f, 256});
  EXPECT_EQ(targets.targetCount, 4u);
  EXPECT_LE(reconstructionError(baked, rest, targets), 1e-4);
  EXPECT_EQ(targets.weights.size(), 40u * 4u);
  EXPECT_TRUE(targets.normalDeltas.empty());
}

TEST(MorphTargets, TheTargetCapLimitsKAndTheErrorSaysSo) {
  std::vector<Eigen::Vector3f> rest;
  const BakedAnimation baked = lowRankBake(1000, 30, 6, rest);
  const MorphTargets capped = compressedTargets(baked, rest, {}, {1e-5f, 3});
  EXPECT_EQ(capped.targetCount, 3u);
  EXPECT_GT(reconstructionError(baked, rest, capped), 1e-5);
}

TEST(MorphTargets, NothingMovingNeedsNoTarget) {
  std::vector<Eigen::Vector3f> rest;
  BakedAnimation baked = lowRankBake(100, 5, 1, rest);
  for (std::size_t f = 0; f < 5; ++f)
    for (std::size_t v = 0; v < 100; ++v) baked.positions[f * 100 + v] = rest[v];
  const MorphTargets targets = compressedTargets(baked, rest, {}, {1e-3f, 256});
  EXPECT_EQ(targets.targetCount, 0u);
  EXPECT_EQ(reconstructionError(baked, rest, targets), 0.0);
}

TEST(MorphTargets, PerFrameIsExactAndOneHot) {
  std::vector<Eigen::Vector3f> rest;
  const BakedAnimation baked = lowRankBake(300, 7, 3, rest);
  const MorphTargets targets = perFrameTargets(baked, rest);
  EXPECT_EQ(targets.targetCount, 7u);
  EXPECT_LE(reconstructionError(baked, rest, targets), 1e-6);
  for (std::size_t f = 0; f < 7; ++f)
    for (std::size_t k = 0; k < 7; ++k) EXPECT_EQ(targets.weights[f * 7 + k], f == k ? 1.0f : 0.0f);
  EXPECT_EQ(targets.names[3], "frame 3");
}

TEST(MorphTargets, DroppingTinyDeltasZeroesOnlyThem) {
  MorphTargets targets;
  targets.vertexCount = 3;
  targets.targetCount = 1;
  targets.positionDeltas = {{1e-7f, 0, 0}, {0.5f, 0, 0}, {0, 0, 0}};
  EXPECT_EQ(dropTinyDeltas(targets, 1e-6f), 1u);
  EXPECT_TRUE(targets.positionDeltas[0].isZero(0.0f));
  EXPECT_EQ(targets.positionDeltas[1].x(), 0.5f);
}

/// rest + offset + sum_k w_k(f) target_k at every frame f (f = frameCount: the defaults).
std::vector<std::vector<Eigen::Vector3f>> played(const MorphTargets& t, const std::vector<Eigen::Vector3f>& rest,
                                                 const std::vector<Eigen::Vector3f>& offset) {
  std::vector<std::vector<Eigen::Vector3f>> frames;
  for (std::size_t f = 0; f <= t.frameCount; ++f) {
    std::vector<Eigen::Vector3f> p = rest;
    for (std::size_t v = 0; v < p.size(); ++v) {
      if (!offset.empty()) p[v] += offset[v];
      for (std::size_t k = 0; k < t.targetCount; ++k) {
        const float w =
            f < t.frameCount ? t.weights[f * t.targetCount + k] : (t.defaultWeights.empty() ? t.weights[k] : t.defaultWeights[k]);
        p[v] += w * t.positionsOf(k)[v];
      }
    }
    frames.push_back(std::move(p));
  }
  return frames;
}

TEST(MorphTargets, WeightsIntoTheUnitRangePlayTheSameAnimation) {
  std::vector<Eigen::Vector3f> rest;
  const BakedAnimation baked = lowRankBake(300, 40, 4, rest);  // weights of both signs, beyond 1
  MorphTargets targets = compressedTargets(baked, rest, {}, {1e-4f, 0});
  ASSERT_GT(targets.targetCount, 0u);
  const auto before = played(targets, rest, {});
  const TargetOffset offset = weightsIntoUnitRange(targets);
  EXPECT_FALSE(offset.isZero());
  for (float w : targets.weights) {
    EXPECT_GE(w, 0.0f);
    EXPECT_LE(w, 1.0f);
  }
  ASSERT_EQ(targets.defaultWeights.size(), targets.targetCount);
  for (float w : targets.defaultWeights) {
    EXPECT_GE(w, 0.0f);
    EXPECT_LE(w, 1.0f);
  }
  // The offset in the base, or as one more target at weight 1: the same positions.
  const auto shifted = played(targets, rest, offset.positions);
  MorphTargets appended = targets;
  appendOffsetTarget(appended, offset);
  ASSERT_EQ(appended.targetCount, targets.targetCount + 1);
  const auto withTarget = played(appended, rest, {});
  for (std::size_t f = 0; f < before.size(); ++f)
    for (std::size_t v = 0; v < rest.size(); ++v) {
      ASSERT_LT((shifted[f][v] - before[f][v]).norm(), 1e-5f) << "frame " << f << " vertex " << v;
      ASSERT_LT((withTarget[f][v] - before[f][v]).norm(), 1e-5f) << "frame " << f << " vertex " << v;
    }
  // One-hot per-frame weights are already in [0, 1]: nothing moves.
  MorphTargets perFrame = perFrameTargets(baked, rest);
  const auto deltas = perFrame.positionDeltas;
  EXPECT_TRUE(weightsIntoUnitRange(perFrame).isZero());
  EXPECT_EQ(perFrame.positionDeltas, deltas);
}

TEST(MorphTargets, DeltasWithinOneRoundToTheShortGridAndOthersStayFloat) {
  MorphTargets targets;
  targets.vertexCount = 3;
  targets.frameCount = 1;
  targets.targetCount = 2;
  targets.positionDeltas = {{0.1234567f, -0.5f, 1.0f},
                            {0, 0, 0},
                            {-0.3333333f, 0.25f, 0},  // within [-1, 1]
                            {1.5f, 0, 0},
                            {0.1f, 0, 0},
                            {0, 0, 0}};  // beyond
  targets.weights = {1.0f, 1.0f};
  const auto original = targets.positionDeltas;
  EXPECT_EQ(roundDeltasToShorts(targets), 1u);
  EXPECT_TRUE(onShortGrid(targets.positionsOf(0)));
  EXPECT_FALSE(onShortGrid(targets.positionsOf(1)));
  for (std::size_t v = 0; v < 3; ++v) {
    EXPECT_LE((targets.positionsOf(0)[v] - original[v]).cwiseAbs().maxCoeff(), 0.5f / kShortDeltaSteps + 1e-7f);
    EXPECT_EQ(targets.positionsOf(1)[v], original[3 + v]);
  }
}

TEST(MorphTargets, EncodingNamesRoundTrip) {
  for (auto e : {TargetEncoding::PerFrame, TargetEncoding::Compressed})
    EXPECT_EQ(targetEncodingFromName(targetEncodingName(e)), e);
  EXPECT_THROW(targetEncodingFromName("frames"), ExportError);
  std::vector<Eigen::Vector3f> rest;
  const BakedAnimation baked = lowRankBake(10, 3, 1, rest);
  EXPECT_THROW(compressedTargets(baked, rest, {}, {0.0f, 256}), ExportError);
}

}  // namespace
}  // namespace posemls
