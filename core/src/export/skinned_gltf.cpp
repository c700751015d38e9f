// The skinned glTF export's encoding: weights fitted to the bake, joints from the rig,
// corrective targets for the residual (see skin_encoding.h).

#include <Eigen/LU>
#include <Eigen/SVD>
#include <algorithm>
#include <chrono>
#include <cstdint>

#include "export/skin_encoding.h"
#include "posemls/base/enum_names.h"
#include "posemls/base/errors.h"
#include "posemls/rig/rig.h"
#include "posemls/rig/rig_limits.h"

namespace posemls {

namespace {
constexpr EnumName<Correctives> kCorrectivesNames[] = {{Correctives::None, "none"}, {Correctives::Compressed, "compressed"}};
}  // namespace

const char* correctivesName(Correctives correctives) { return enumName(kCorrectivesNames, correctives); }

Correctives correctivesFromName(const std::string& name) {
  return requireEnumName<ExportError>(kCorrectivesNames, name, "correctives");
}

namespace detail {

namespace {

/// The largest stretch of any skinning transform: a rest-space error e is at most
/// this x e after skinning (the blend of transforms stretches no more than the largest).
double largestStretch(const std::vector<Eigen::Affine3f>& transforms) {
  double largest = 1.0;
  for (const auto& t : transforms)
    largest = std::max(largest, double(Eigen::JacobiSVD<Eigen::Matrix3f>(t.linear()).singularValues()[0]));
  return largest;
}

/// Each baked position taken back to rest space through its vertex's blended transform:
/// what the correctives must add to the rest mesh before skinning. A vertex whose
/// skinned position is within `within` of the baked one at every frame keeps its rest
/// position (no corrective), so the targets move only the vertices that need them and
/// are written sparse.
BakedAnimation unskinned(const BakedAnimation& baked, const Mesh& rest, const SkinEncoding& e, double within) {
  BakedAnimation out;
  out.frames = baked.frames;
  out.times = baked.times;
  out.clipStarts = baked.clipStarts;
  out.vertexCount = baked.vertexCount;
  out.positions.resize(baked.positions.size());
  const std::size_t frames = baked.frameCount(), vertices = baked.vertexCount;
  const auto count = std::int64_t(vertices);
#pragma omp parallel for schedule(static, 256)
  for (std::int64_t i = 0; i < count; ++i) {
    const auto v = std::size_t(i);
    const Eigen::Vector3f& p = rest.positions[v];
    float largest = 0.0f;
    for (std::size_t f = 0; f < frames; ++f) {
      const Eigen::Affine3f blended = blendedTransform(e.weights, e.transforms, f, v);
      const Eigen::Vector3f& q = baked.positionsAt(f)[v];
      largest = std::max(largest, (blended * p - q).norm());
      const bool invertible = std::abs(blended.linear().determinant()) > 1e-9f;
      out.positions[f * vertices + v] =
          invertible ? Eigen::Vector3f(blended.linear().inverse() * (q - blended.translation())) : p;
    }
    if (double(largest) <= within)
      for (std::size_t f = 0; f < frames; ++f) out.positions[f * vertices + v] = p;
  }
  return out;
}

}  // namespace

// Every rig validateRig accepts fits in a vertex's joint indices: no count to check here.
static_assert(std::size_t(kMaxRigHandles) <= kMaxSkinJoints);

void checkSkinnable(const Rig& rig, const SkinExportOptions& options, const std::string& context) {
  if (options.influences != 4 && options.influences != 8)
    throw ExportError(context + ": a skin has 4 or 8 influences per vertex, got " + std::to_string(options.influences));
  if (rig.handles.size() < 2)
    throw ExportError(context + ": a skin needs a rig of at least 2 handles, this one has " + std::to_string(rig.handles.size()) +
                      " (export it as morph targets instead)");
}

void encodeSkin(SkinEncoding& out, const Mesh& rest, const Deformer& deformer, const Rig& rig,
                const std::vector<const Clip*>& clips, const BakedAnimation& baked, const SkinExportOptions& options,
                double bound, std::size_t maxTargets, const ProgressCallback& progress) {
  const auto start = std::chrono::steady_clock::now();
  SkinFitOptions fitOptions;
  fitOptions.influences = options.influences;
  const bool correct = options.correctives == Correctives::Compressed;
  SkinFit fit = fitSkin(baked, rest, skinningTransforms(rig, clips, baked), deformer.weights(), fitOptions,
                        progressStage(progress, 0.0, correct ? 0.6 : 1.0));
  out.weights = std::move(fit.weights);
  out.transforms = std::move(fit.transforms);
  out.refined = fit.refined;
  for (const auto& bind : jointBindTransforms(rig)) out.skin.inverseBinds.push_back(bind.inverse(Eigen::Affine));
  out.skin.weights = &out.weights;
  out.correctives = MorphTargets{};
  out.correctives.vertexCount = rest.vertexCount();
  if (correct) {
    out.correctiveBound = 0.95 * bound / largestStretch(out.transforms);  // 5% for the deltas dropped later
    // Vertices within 90% of the bound without correctives keep that error: the rest of
    // the bound is the correctives' own, for the vertices that need them.
    out.correctives = compressedTargets(unskinned(baked, rest, out, 0.9 * bound), rest.positions, {},
                                        {float(out.correctiveBound), maxTargets}, progressStage(progress, 0.6, 1.0));
  }
  out.fitSeconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
}

void finishCorrectives(SkinEncoding& encoding, const Mesh& rest) {
  encoding.base = rest;
  if (encoding.correctives.targetCount == 0) return;
  const TargetOffset offset = weightsIntoUnitRange(encoding.correctives);
  for (std::size_t v = 0; v < offset.positions.size(); ++v) encoding.base.positions[v] += offset.positions[v];
  roundDeltasToShorts(encoding.correctives);
}

SkinError skinnedError(const SkinEncoding& encoding, const BakedAnimation& baked) {
  const MorphTargets& targets = encoding.correctives;
  const std::size_t vertices = encoding.base.vertexCount();
  std::vector<Eigen::Vector3f> offsets;
  if (targets.targetCount > 0) {
    offsets.assign(baked.frameCount() * vertices, Eigen::Vector3f::Zero());
    for (std::size_t f = 0; f < baked.frameCount(); ++f)
      for (std::size_t k = 0; k < targets.targetCount; ++k) {
        const float w = targets.weights[f * targets.targetCount + k];
        const auto deltas = targets.positionsOf(k);
        for (std::size_t v = 0; v < vertices; ++v) offsets[f * vertices + v] += w * deltas[v];
      }
  }
  return skinError(baked, encoding.base.positions, encoding.weights, encoding.transforms, offsets);
}

}  // namespace detail
}  // namespace posemls
