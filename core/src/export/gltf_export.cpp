#include "posemls/export/gltf_export.h"

#include <chrono>
#include <cmath>
#include <numeric>

#include "export/gltf_writer.h"
#include "export/skin_encoding.h"
#include "posemls/animation/bake.h"
#include "posemls/base/errors.h"

namespace posemls {

namespace {

using Clock = std::chrono::steady_clock;

double secondsSince(Clock::time_point start) { return std::chrono::duration<double>(Clock::now() - start).count(); }

std::string ordinal(int n) {
  if (n % 100 >= 11 && n % 100 <= 13) return std::to_string(n) + "th";
  const char* suffix[] = {"th", "st", "nd", "rd"};
  return std::to_string(n) + (n % 10 <= 3 ? suffix[n % 10] : "th");
}

std::size_t framesAt(const std::vector<const Clip*>& clips, int step) {
  std::size_t frames = 0;
  for (const Clip* clip : clips) frames += bakeFrames(*clip, step).size();
  return frames;
}

/// The smallest step >= `step` whose bake of all `clips` has at most `limit` frames (0: no limit).
int stepWithin(const std::vector<const Clip*>& clips, int step, std::size_t limit) {
  if (limit == 0) return step;
  while (framesAt(clips, step) > limit && step < 1000000) ++step;
  return step;
}

bool hasKeys(const Clip& clip) {
  for (const auto& [name, track] : clip.tracks)
    if (!track.empty()) return true;
  return false;
}

/// Drops deltas too small to matter, so that targets moving few vertices can be sparse:
/// per-frame below 1e-6 of the diagonal (float precision of the positions); compressed
/// so that all dropped deltas of a frame together add at most 5% of the error bound.
void dropNegligibleDeltas(MorphTargets& targets, TargetEncoding encoding, double diagonal, double bound) {
  if (targets.targetCount == 0) return;
  double threshold = 1e-6 * diagonal;
  if (encoding == TargetEncoding::Compressed) {
    double largestWeightSum = 0.0;
    for (std::size_t f = 0; f < targets.frameCount; ++f) {
      double sum = 0.0;
      for (std::size_t k = 0; k < targets.targetCount; ++k) sum += std::abs(targets.weights[f * targets.targetCount + k]);
      largestWeightSum = std::max(largestWeightSum, sum);
    }
    threshold = largestWeightSum > 0.0 ? 0.05 * bound / largestWeightSum : 0.0;
  }
  dropTinyDeltas(targets, float(threshold));
}

/// The compressed basis's cap: one below the file's, for the offset target that
/// weightsIntoUnitRange may need (0: no cap).
std::size_t compressedCap(std::size_t maxTargets) { return maxTargets > 1 ? maxTargets - 1 : maxTargets; }

/// Why a skinned export is above its bound, and what to do.
std::string skinWarning(std::size_t maxTargets, const ExportReport& report) {
  return "skin: the limit of " + std::to_string(maxTargets) + " corrective targets reaches an error of " +
         std::to_string(report.maxError) + " (" + std::to_string(report.maxError / report.diagonal) +
         " of the diagonal), above the bound " + std::to_string(report.errorBound) + "; raise --max-targets or --max-error";
}

}  // namespace

ExportReport exportGltf(const Mesh& rest, const Deformer& deformer, const Clip& clip, const std::filesystem::path& path,
                        const GltfExportOptions& options, const ProgressCallback& progress) {
  return exportGltf(rest, deformer, std::vector<const Clip*>{&clip}, path, options, progress);
}

ExportReport exportGltf(const Mesh& rest, const Deformer& deformer, const std::vector<const Clip*>& allClips,
                        const std::filesystem::path& path, const GltfExportOptions& options,
                        const ProgressCallback& progress) {
  const std::string context = "cannot export '" + path.string() + "'";
  if (deformer.vertexCount() != rest.vertexCount())
    throw ExportError(context + ": the deformer was built for another mesh");
  if (allClips.empty()) throw ExportError(context + ": no clip to export");
  if (options.frameStep < 1) throw ExportError(context + ": the frame step must be at least 1");
  if (!(options.maxError > 0.0) || !std::isfinite(options.maxError))
    throw ExportError(context + ": the error bound must be a positive number, got " + std::to_string(options.maxError));
  std::string extension = path.extension().string();
  for (auto& c : extension) c = char(std::tolower(static_cast<unsigned char>(c)));
  if (extension != ".glb" && extension != ".gltf")
    throw ExportError(context + ": unknown extension '" + path.extension().string() + "' (expected .glb or .gltf)");
  for (const Clip* clip : allClips) bakeFrames(*clip, options.frameStep);  // a broken range fails before any work

  ExportReport report;
  const BoundingBox box = boundingBox(rest.positions);
  report.diagonal = double((box.max - box.min).norm());
  report.errorBound = options.maxError * report.diagonal;
  const bool normals = options.normals && !rest.triangles.empty();
  if (options.normals && rest.triangles.empty())
    report.warnings.push_back("the mesh has no faces: it is written as points, without normals");
  std::vector<const Clip*> clips;
  for (const Clip* clip : allClips) {
    if (hasKeys(*clip)) {
      clips.push_back(clip);
    } else {
      report.warnings.push_back("clip '" + clip->name + "' has no keys: " +
                                (allClips.size() == 1 ? "the file holds the rest pose, without morph targets or animation"
                                                      : "left out"));
    }
  }
  const bool animated = !clips.empty();
  const bool skinned = options.skin.enabled;
  if (skinned) {
    detail::checkSkinnable(deformer.rig(), options.skin, context);
    if (!animated) throw ExportError(context + ": a skin is fitted to the clips' frames, and no clip has keys");
  }
  if (!animated && allClips.size() > 1)
    report.warnings.push_back("no clip has keys: the file holds the rest pose, without morph targets or animation");

  report.frameStep = options.frameStep;
  if (animated && !skinned && options.targets == TargetEncoding::PerFrame) {
    report.frameStep = stepWithin(clips, options.frameStep, options.maxTargets);
    if (report.frameStep != options.frameStep) {
      report.warnings.push_back("per-frame: " + std::to_string(framesAt(clips, options.frameStep)) +
                                " frames need as many morph targets, more than the limit of " +
                                std::to_string(options.maxTargets) +
                                " (three.js and many mobile GPUs fail beyond it); exported every " +
                                ordinal(report.frameStep) +
                                " frame instead. Use --targets compressed, a larger --frame-step, or --max-targets N to lift the limit");
    }
  }

  // Bake.
  auto start = Clock::now();
  BakedAnimation baked;
  if (animated) {
    baked = bakeClips(deformer, rest.triangles, clips, {report.frameStep, normals && !skinned},
                      progressStage(progress, 0.0, 0.5));
  } else {
    baked.vertexCount = rest.vertexCount();
  }
  report.frames = baked.frameCount();
  report.bakeSeconds = secondsSince(start);

  // Encode.
  start = Clock::now();
  std::vector<Eigen::Vector3f> restNormals;
  if (!rest.triangles.empty()) computeVertexNormals(rest.positions, rest.triangles, restNormals);
  MorphTargets targets;
  targets.vertexCount = rest.vertexCount();
  detail::SkinEncoding skin;
  if (skinned) {
    detail::encodeSkin(skin, rest, deformer, clips, baked, options.skin, report.errorBound, options.maxTargets,
                       progressStage(progress, 0.5, 0.85));
    targets = std::move(skin.correctives);
  } else if (animated && options.targets == TargetEncoding::PerFrame) {
    targets = perFrameTargets(baked, rest.positions, normals ? restNormals : std::vector<Eigen::Vector3f>{});
  } else if (animated) {
    targets = compressedTargets(baked, rest.positions, normals ? restNormals : std::vector<Eigen::Vector3f>{},
                                {float(report.errorBound), compressedCap(options.maxTargets)},
                                progressStage(progress, 0.5, 0.85));
  }
  dropNegligibleDeltas(targets, skinned ? TargetEncoding::Compressed : options.targets, report.diagonal,
                       skinned ? skin.correctiveBound : report.errorBound);
  report.targets = targets.targetCount;
  if (skinned) {
    skin.correctives = std::move(targets);
    detail::finishCorrectives(skin, rest);  // the error below is the file's, quantization included
    const SkinError error = detail::skinnedError(skin, baked);
    report.maxError = error.largest;
    report.rmsError = error.rms;
    report.fitSeconds = skin.fitSeconds;
    report.joints = deformer.rig().handles.size();
    report.influences = options.skin.influences;
    report.jointTransforms = skin.refined ? "rigid transforms refined by the fit" : "the handles' posed transforms";
    if (options.skin.correctives != Correctives::None && report.maxError > report.errorBound)
      report.warnings.push_back(skinWarning(options.maxTargets, report));
  } else {
    // Weights in [0, 1] for every viewer (Blender's importer clamps shape keys there);
    // what that moves out of the targets is one more, at weight 1.
    appendOffsetTarget(targets, weightsIntoUnitRange(targets));
    report.targets = targets.targetCount;
    report.maxError = animated ? reconstructionError(baked, rest.positions, targets) : 0.0;
  }
  if (!std::isfinite(report.maxError)) {
    // Finite positions far beyond the mesh (a scale of 1e30, say) overflow the targets'
    // arithmetic: no file whose error nobody can bound.
    throw ExportError("export: the baked animation overflows float arithmetic (its encoding error is not finite); "
                      "check the pose's scales and the handles' positions");
  }
  const MorphTargets& written = skinned ? skin.correctives : targets;
  if (!skinned && options.targets == TargetEncoding::Compressed && report.maxError > report.errorBound) {
    report.warnings.push_back("compressed: the limit of " + std::to_string(options.maxTargets) +
                              " targets reaches an error of " + std::to_string(report.maxError) + ", above the bound " +
                              std::to_string(report.errorBound) + "; raise --max-targets or --max-error");
  }

  detail::GltfScene scene;
  scene.meshName = options.meshName.empty() ? "character" : options.meshName;
  scene.rest = skinned ? &skin.base : &rest;
  scene.restNormals = &restNormals;  // empty for points
  scene.targets = &written;
  scene.quantized = skinned;
  const Clip& first = animated ? *clips.front() : *allClips.front();
  if (skinned) {
    scene.skin = &skin.skin;
    scene.handleRest = detail::jointNodes(deformer.rig(), std::vector<Eigen::Affine3f>(report.joints, Eigen::Affine3f::Identity()));
  } else if (options.handles) {
    scene.handleRest = detail::bakeHandleNodes(deformer.rig(), first, {first.startFrame});
  }
  for (std::size_t c = 0; c < clips.size(); ++c) {
    detail::GltfAnimation animation;
    animation.name = clips[c]->name.empty() ? "clip " + std::to_string(c) : clips[c]->name;
    animation.firstFrame = baked.clipStarts[c];
    const std::vector<double> frames(baked.frames.begin() + std::ptrdiff_t(baked.clipStarts[c]),
                                     baked.frames.begin() + std::ptrdiff_t(baked.clipStarts[c + 1]));
    for (std::size_t f = baked.clipStarts[c]; f < baked.clipStarts[c + 1]; ++f) animation.times.push_back(float(baked.times[f]));
    if (skinned)
      animation.handles = detail::jointNodes(deformer.rig(), std::span(skin.transforms).subspan(baked.clipStarts[c] * report.joints,
                                                                                          frames.size() * report.joints));
    else if (options.handles) animation.handles = detail::bakeHandleNodes(deformer.rig(), *clips[c], frames);
    scene.animations.push_back(std::move(animation));
  }
  report.animations = scene.animations.size();
  const detail::EncodedGltf encoded = detail::encodeGlb(scene);
  report.sparseAccessors = encoded.sparseAccessors;
  report.encodeSeconds = secondsSince(start);
  reportProgress(progress, 0.9);

  // Write.
  start = Clock::now();
  report.files = detail::writeGltfFiles(encoded.glb, path);
  for (const auto& file : report.files) report.bytes += std::filesystem::file_size(file);
  report.writeSeconds = secondsSince(start);
  if (progress) progress(1.0);
  return report;
}

}  // namespace posemls
