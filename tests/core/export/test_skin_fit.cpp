// Skin fitting: LBS weights fitted to baked MLS frames (non-negative, summing to one, at
// most N influences, smooth), measured on the bundled example figure_wave.

#include <gtest/gtest.h>

#include <chrono>
#include <cmath>
#include <cstdio>

#include "export/skin_terms.h"
#include "figure_wave_project.h"
#include "posemls/base/errors.h"
#include "posemls/export/skin_fit.h"
#include "posemls/project/project.h"
#include "test_paths.h"

namespace posemls {
namespace {

/// figure_wave baked at every 2nd frame, as the anchor, with the handles' skinning
/// transforms (built once).
struct WaveScene {
  const Project& project;
  const Mesh& mesh;
  const Deformer* deformer;
  BakedAnimation baked;
  std::vector<Eigen::Affine3f> transforms;
  double diagonal = 0.0;
};

const WaveScene& waveScene() {
  static const WaveScene scene = [] {
    const test::FigureWaveProject& w = test::figureWaveProject();
    WaveScene s{w.project, w.mesh, w.deformer.get(), {}, {}, w.diagonal};
    s.baked = bakeClips(*w.deformer, w.project.rig, w.mesh.triangles, {&w.project.clip()}, {2, false});
    s.transforms = skinningTransforms(w.project.rig, {&w.project.clip()}, s.baked);
    return s;
  }();
  return scene;
}

/// The mean, over the mesh's edges, of the summed absolute weight difference of their ends.
double meanEdgeJump(const SkinWeights& skin, const Mesh& mesh) {
  const auto k = std::size_t(skin.influences);
  const auto dense = [&](std::size_t v) {
    std::vector<double> w(skin.jointCount, 0.0);
    for (std::size_t s = 0; s < k; ++s) w[skin.joints[v * k + s]] += skin.weights[v * k + s];
    return w;
  };
  double sum = 0.0;
  for (const auto& t : mesh.triangles) {
    const auto a = dense(t[0]), b = dense(t[1]);
    for (std::size_t j = 0; j < a.size(); ++j) sum += std::abs(a[j] - b[j]);
  }
  return sum / double(mesh.triangles.size());
}

TEST(SkinFit, FigureWaveWithFourInfluencesMeetsTheRmsGoal) {
  const WaveScene& s = waveScene();
  const SkinFit fit = fitSkin(s.baked, s.mesh, s.transforms, s.deformer->weights());
  const SkinError error = skinError(s.baked, s.mesh.positions, fit.weights, fit.transforms);
  std::printf("rms %.3g, largest %.3g of the diagonal, refined %d\n", error.rms / s.diagonal, error.largest / s.diagonal,
              int(fit.refined));
  EXPECT_LE(error.rms, 1e-3 * s.diagonal);
  // The fit never does worse than the handles' own transforms with fitted weights.
  const SkinWeights posed = fitSkinWeights(s.baked, s.mesh, s.transforms, s.deformer->weights());
  EXPECT_LE(error.rms, skinError(s.baked, s.mesh.positions, posed, s.transforms).rms);
}

TEST(SkinFit, FigureWaveWeightsAreNonNegativeSumToOneAndAreSmooth) {
  const WaveScene& s = waveScene();
  const SkinFit smooth = fitSkin(s.baked, s.mesh, s.transforms, s.deformer->weights());
  const SkinWeights& w = smooth.weights;
  ASSERT_EQ(w.weights.size(), s.mesh.vertexCount() * 4);
  for (std::size_t v = 0; v < w.vertexCount; ++v) {
    long steps = 0;
    for (std::size_t k = 0; k < 4; ++k) {
      const float weight = w.weights[v * 4 + k];
      ASSERT_GE(weight, 0.0f);
      ASSERT_LT(w.joints[v * 4 + k], s.project.rig.handles.size());
      if (k > 0) {
        ASSERT_LE(weight, w.weights[v * 4 + k - 1]);  // largest first
      }
      if (weight == 0.0f) {
        ASSERT_EQ(w.joints[v * 4 + k], 0) << "an unused slot is joint 0";
      }
      // Whole steps of 1/65535 (what UNSIGNED_SHORT normalized holds) summing to 65535.
      const float scaled = weight * kSkinWeightSteps;
      ASSERT_EQ(scaled, std::round(scaled)) << "vertex " << v;
      steps += std::lround(scaled);
    }
    ASSERT_EQ(steps, 65535) << "vertex " << v;
  }
  // The smoothing passes take at least a tenth off the mean jump along an edge.
  SkinFitOptions rough;
  rough.smoothing = 0.0;
  const SkinFit jumpy = fitSkin(s.baked, s.mesh, s.transforms, s.deformer->weights(), rough);
  const double smoothJump = meanEdgeJump(w, s.mesh), roughJump = meanEdgeJump(jumpy.weights, s.mesh);
  std::printf("mean edge jump: smoothed %.4f, unsmoothed %.4f\n", smoothJump, roughJump);
  EXPECT_LT(smoothJump, 0.9 * roughJump);
}

TEST(SkinFit, TheJointProductsGiveTheSumsOverTheFrames) {
  // SkinTerms sums the frames once per fit (the joints' pairwise products) for rigs of up
  // to 256 joints, and per vertex beyond: both must give the same systems.
  const WaveScene& s = waveScene();
  const std::size_t joints = s.project.rig.handles.size();
  detail::SkinTerms paired(s.baked, s.transforms, joints), direct(s.baked, s.transforms, joints, false);
  const std::size_t start = 1000, end = 1200;
  paired.prepare(start, end);
  direct.prepare(start, end);
  const std::vector<std::uint16_t> candidates{0, 3, 5, 7, 11, 21};
  double worst = 0.0;
  for (std::size_t v = start; v < end; ++v) {
    const Eigen::Vector3f& p = s.mesh.positions[v];
    for (std::size_t j = 0; j < joints; ++j) {
      const double expected = direct.residual(v, p, j);
      worst = std::max(worst, std::abs(paired.residual(v, p, j) - expected) / std::max(expected, 1e-3));
    }
    detail::CandidateMatrix hp, hd;
    detail::CandidateVector gp, gd;
    paired.system(v, p, candidates, hp, gp);
    direct.system(v, p, candidates, hd, gd);
    ASSERT_LT((hp - hd).norm(), 1e-6 * hd.norm()) << "vertex " << v;
    ASSERT_LT((gp - gd).norm(), 1e-6 * gd.norm()) << "vertex " << v;
  }
  EXPECT_LT(worst, 1e-6);
}

TEST(SkinFit, BadOptionsAreClearErrorsAndCancellingStops) {
  const WaveScene& s = waveScene();
  SkinFitOptions options;
  options.influences = 9;
  EXPECT_THROW(fitSkinWeights(s.baked, s.mesh, s.transforms, s.deformer->weights(), options), ExportError);
  const std::vector<Eigen::Affine3f> tooFew(3, Eigen::Affine3f::Identity());
  EXPECT_THROW(fitSkinWeights(s.baked, s.mesh, tooFew, s.deformer->weights()), ExportError);
  EXPECT_THROW(fitSkin(s.baked, s.mesh, s.transforms, s.deformer->weights(), {}, [](double f) { return f < 0.1; }), Cancelled);
}

}  // namespace
}  // namespace posemls
