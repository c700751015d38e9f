#include "posemls/export/gltf_export.h"

#include <chrono>
#include <cstdio>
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

/// Why an export is above its bound, and what to do: the limit that held is --max-targets
/// when the targets reached it, else the baked frames (a basis has at most one target
/// per frame).
std::string boundWarning(const char* what, const char* kind, bool capped, std::size_t maxTargets, const ExportReport& report) {
  const std::string limit = capped ? "the limit of " + std::to_string(maxTargets) + " " + kind + " (--max-targets) reaches"
                                   : std::to_string(report.targets) + " " + kind + ", as many as the " +
                                         std::to_string(report.frames) + " baked frames allow, reach";
  const auto number = [](double v) {
    char text[32];
    std::snprintf(text, sizeof text, "%.3g", v);
    return std::string(text);
  };
  return std::string(what) + ": " + limit + " an error of " + number(report.maxError) + " (" + number(report.maxError / report.diagonal) +
         " of the diagonal), above the bound " + number(report.errorBound) +
         (capped ? "; raise --max-targets or --max-error" : "; raise --max-error or bake more frames (a smaller --frame-step)");
}

std::string skinWarning(std::size_t maxTargets, const ExportReport& report) {
  return boundWarning("skin", "corrective targets", maxTargets != 0 && report.targets >= maxTargets, maxTargets, report);
}

// ---- plan: every check and choice before any work --------------------------------------

/// What an export will do, decided from the options and the clips before any work.
struct ExportPlan {
  std::string context;              ///< "cannot export 'PATH'", the start of every error
  std::vector<const Clip*> clips;   ///< the clips with keys, in order: one animation each
  const Clip* stillClip = nullptr;  ///< the clip of a still file's handle nodes (the first given)
  bool skinned = false;
  bool normals = false;  ///< normal deltas in morph targets
  int frameStep = 1;
  bool animated() const { return !clips.empty(); }
};

void checkOptions(const Mesh& rest, const Deformer& deformer, const Rig& rig, const std::vector<const Clip*>& clips,
                  const std::filesystem::path& path, const GltfExportOptions& options, const std::string& context) {
  if (deformer.vertexCount() != rest.vertexCount()) throw ExportError(context + ": the deformer was built for another mesh");
  if (!deformer.weightsHoldFor(rig.deformationHandles(), deformer.options()))
    throw ExportError(context + ": the deformer's weights were computed for another rig: recompute them");
  if (clips.empty()) throw ExportError(context + ": no clip to export");
  if (options.frameStep < 1) throw ExportError(context + ": the frame step must be at least 1");
  if (!(options.maxError > 0.0) || !std::isfinite(options.maxError))
    throw ExportError(context + ": the error bound must be a positive number, got " + std::to_string(options.maxError));
  std::string extension = path.extension().string();
  for (auto& c : extension) c = char(std::tolower(static_cast<unsigned char>(c)));
  if (extension != ".glb" && extension != ".gltf")
    throw ExportError(context + ": unknown extension '" + path.extension().string() + "' (expected .glb or .gltf)");
  for (const Clip* clip : clips) bakeFrames(*clip, options.frameStep);  // a broken range fails before any work
}

ExportPlan planExport(const Mesh& rest, const Deformer& deformer, const Rig& rig, const std::vector<const Clip*>& allClips,
                      const std::filesystem::path& path, const GltfExportOptions& options, ExportReport& report) {
  ExportPlan plan;
  plan.context = "cannot export '" + path.string() + "'";
  checkOptions(rest, deformer, rig, allClips, path, options, plan.context);
  plan.skinned = options.skin.enabled;
  plan.normals = options.normals && !rest.triangles.empty() && !plan.skinned;
  if (options.normals && rest.triangles.empty())
    report.warnings.push_back("the mesh has no faces: it is written as points, without normals");
  for (const Clip* clip : allClips) {
    if (hasKeys(*clip)) {
      plan.clips.push_back(clip);
    } else {
      report.warnings.push_back(
          "clip '" + clip->name + "' has no keys: " +
          (allClips.size() == 1 ? "the file holds the rest pose, without morph targets or animation" : "left out"));
    }
  }
  plan.stillClip = allClips.front();
  if (plan.skinned) {
    detail::checkSkinnable(rig, options.skin, plan.context);
    if (!plan.animated()) throw ExportError(plan.context + ": a skin is fitted to the clips' frames, and no clip has keys");
  }
  if (!plan.animated() && allClips.size() > 1)
    report.warnings.push_back("no clip has keys: the file holds the rest pose, without morph targets or animation");

  plan.frameStep = options.frameStep;
  if (plan.animated() && !plan.skinned && options.targets == TargetEncoding::PerFrame) {
    plan.frameStep = stepWithin(plan.clips, options.frameStep, options.maxTargets);
    if (plan.frameStep != options.frameStep) {
      report.warnings.push_back(
          "per-frame: " + std::to_string(framesAt(plan.clips, options.frameStep)) +
          " frames need as many morph targets, more than the limit of " + std::to_string(options.maxTargets) +
          " (three.js and many mobile GPUs fail beyond it); exported every " + ordinal(plan.frameStep) +
          " frame instead. Use --targets compressed, a larger --frame-step, or --max-targets N to lift the limit");
    }
  }
  // glTF keeps key times in float seconds: they must still increase (validateClip's fps
  // range keeps real clips far from it; this is the file's own rule, checked before work).
  for (const Clip* clip : plan.clips) {
    float previous = -1.0f;
    for (const double frame : bakeFrames(*clip, plan.frameStep)) {
      const float time = float((frame - clip->startFrame) / clip->fps);
      if (!std::isfinite(time) || !(time > previous))
        throw ExportError(plan.context + ": clip '" + clip->name + "': at frame " + std::to_string(frame) + " and " +
                          std::to_string(clip->fps) + " fps its time does not increase in a glTF's float seconds");
      previous = time;
    }
  }
  report.frameStep = plan.frameStep;
  return plan;
}

// ---- bake -------------------------------------------------------------------------------

BakedAnimation bakeForExport(const ExportPlan& plan, const Mesh& rest, const Deformer& deformer, const Rig& rig,
                             const ProgressCallback& progress) {
  if (!plan.animated()) {
    BakedAnimation still;
    still.vertexCount = rest.vertexCount();
    return still;
  }
  return bakeClips(deformer, rig, rest.triangles, plan.clips, {plan.frameStep, plan.normals}, progress);
}

// ---- encode: morph targets, or a skin with correctives ------------------------------------

/// Overflowing positions (a scale of 1e30, say) make the encoding's error non-finite: no
/// file whose error nobody can bound.
void checkFiniteError(double error) {
  if (!std::isfinite(error)) {
    throw ExportError(
        "export: the baked animation overflows float arithmetic (its encoding error is not finite); "
        "check the pose's scales and the handles' positions");
  }
}

MorphTargets encodeMorphTargets(const ExportPlan& plan, const BakedAnimation& baked, const Mesh& rest,
                                const std::vector<Eigen::Vector3f>& restNormals, const GltfExportOptions& options,
                                ExportReport& report, const ProgressCallback& progress) {
  MorphTargets targets;
  targets.vertexCount = rest.vertexCount();
  const std::vector<Eigen::Vector3f> normalsOrNone = plan.normals ? restNormals : std::vector<Eigen::Vector3f>{};
  if (plan.animated() && options.targets == TargetEncoding::PerFrame) {
    targets = perFrameTargets(baked, rest.positions, normalsOrNone);
  } else if (plan.animated()) {
    targets = compressedTargets(baked, rest.positions, normalsOrNone,
                                {float(report.errorBound), compressedCap(options.maxTargets)}, progress);
  }
  dropNegligibleDeltas(targets, options.targets, report.diagonal, report.errorBound);
  // Weights in [0, 1] for every viewer (Blender's importer clamps shape keys there);
  // what that moves out of the targets is one more, at weight 1.
  appendOffsetTarget(targets, weightsIntoUnitRange(targets));
  report.targets = targets.targetCount;
  report.maxError = plan.animated() ? reconstructionError(baked, rest.positions, targets) : 0.0;
  checkFiniteError(report.maxError);
  if (options.targets == TargetEncoding::Compressed && report.maxError > report.errorBound) {
    report.warnings.push_back(boundWarning("compressed", "targets", options.maxTargets != 0 && report.targets + 1 >= options.maxTargets,
                                           options.maxTargets, report));
  }
  return targets;
}

void encodeSkinned(detail::SkinEncoding& skin, const ExportPlan& plan, const BakedAnimation& baked, const Mesh& rest,
                   const Deformer& deformer, const Rig& rig, const GltfExportOptions& options, ExportReport& report,
                   const ProgressCallback& progress) {
  detail::encodeSkin(skin, rest, deformer, rig, plan.clips, baked, options.skin, report.errorBound, options.maxTargets, progress);
  dropNegligibleDeltas(skin.correctives, TargetEncoding::Compressed, report.diagonal, skin.correctiveBound);
  detail::finishCorrectives(skin, rest);  // the error below is the file's, quantization included
  const SkinError error = detail::skinnedError(skin, baked);
  report.targets = skin.correctives.targetCount;
  report.maxError = error.largest;
  report.rmsError = error.rms;
  checkFiniteError(report.maxError);
  report.fitSeconds = skin.fitSeconds;
  report.joints = rig.handles.size();
  report.influences = options.skin.influences;
  report.jointTransforms = skin.refined ? "rigid transforms refined by the fit" : "the handles' posed transforms";
  if (options.skin.correctives != Correctives::None && report.maxError > report.errorBound)
    report.warnings.push_back(skinWarning(options.maxTargets, report));
}

// ---- scene: the mesh, its targets or skin, the handle nodes, one animation per clip --------

/// The handle nodes of clip `c`'s frames: the skin's joints, or the handles as empties
/// when asked for, or none.
std::vector<detail::HandleNodeTrack> animatedHandleNodes(const ExportPlan& plan, const BakedAnimation& baked, const Rig& rig,
                                                         const detail::SkinEncoding* skin, const GltfExportOptions& options,
                                                         std::size_t c) {
  const std::size_t first = baked.clipStarts[c], count = baked.clipStarts[c + 1] - first;
  if (skin)
    return detail::jointNodes(rig, std::span(skin->transforms).subspan(first * rig.handles.size(), count * rig.handles.size()));
  if (!options.handles) return {};
  const std::vector<double> frames(baked.frames.begin() + std::ptrdiff_t(first),
                                   baked.frames.begin() + std::ptrdiff_t(first + count));
  return detail::bakeHandleNodes(rig, *plan.clips[c], frames);
}

detail::GltfScene buildScene(const ExportPlan& plan, const BakedAnimation& baked, const Mesh& rest,
                             const std::vector<Eigen::Vector3f>& restNormals, const Rig& rig, const MorphTargets& targets,
                             const detail::SkinEncoding* skin, const GltfExportOptions& options) {
  detail::GltfScene scene;
  scene.meshName = options.meshName.empty() ? "character" : options.meshName;
  scene.rest = skin ? &skin->base : &rest;
  scene.restNormals = &restNormals;  // empty for points
  scene.targets = &targets;
  scene.quantized = skin != nullptr;
  scene.skin = skin ? &skin->skin : nullptr;
  if (skin) {
    scene.handleRest = detail::jointNodes(rig, std::vector<Eigen::Affine3f>(rig.handles.size(), Eigen::Affine3f::Identity()));
  } else if (options.handles) {
    const Clip& first = plan.animated() ? *plan.clips.front() : *plan.stillClip;
    scene.handleRest = detail::bakeHandleNodes(rig, first, {first.startFrame});
  }
  for (std::size_t c = 0; c < plan.clips.size(); ++c) {
    detail::GltfAnimation animation;
    animation.name = plan.clips[c]->name.empty() ? "clip " + std::to_string(c) : plan.clips[c]->name;
    animation.firstFrame = baked.clipStarts[c];
    for (std::size_t f = baked.clipStarts[c]; f < baked.clipStarts[c + 1]; ++f) animation.times.push_back(float(baked.times[f]));
    animation.handles = animatedHandleNodes(plan, baked, rig, skin, options, c);
    scene.animations.push_back(std::move(animation));
  }
  return scene;
}

}  // namespace

ExportReport exportGltf(const Mesh& rest, const Deformer& deformer, const Rig& rig, const Clip& clip,
                        const std::filesystem::path& path, const GltfExportOptions& options, const ProgressCallback& progress) {
  return exportGltf(rest, deformer, rig, std::vector<const Clip*>{&clip}, path, options, progress);
}

ExportReport exportGltf(const Mesh& rest, const Deformer& deformer, const Rig& rig, const std::vector<const Clip*>& clips,
                        const std::filesystem::path& path, const GltfExportOptions& options, const ProgressCallback& progress) {
  ExportReport report;
  const BoundingBox box = boundingBox(rest.positions);
  report.diagonal = double((box.max - box.min).norm());
  report.errorBound = options.maxError * report.diagonal;
  const ExportPlan plan = planExport(rest, deformer, rig, clips, path, options, report);

  auto start = Clock::now();
  const BakedAnimation baked = bakeForExport(plan, rest, deformer, rig, progressStage(progress, 0.0, 0.5));
  report.frames = baked.frameCount();
  report.bakeSeconds = secondsSince(start);

  start = Clock::now();
  std::vector<Eigen::Vector3f> restNormals;
  if (!rest.triangles.empty()) computeVertexNormals(rest.positions, rest.triangles, restNormals);
  const ProgressCallback encodeProgress = progressStage(progress, 0.5, 0.85);
  detail::SkinEncoding skin;
  MorphTargets targets;
  if (plan.skinned) encodeSkinned(skin, plan, baked, rest, deformer, rig, options, report, encodeProgress);
  else
    targets = encodeMorphTargets(plan, baked, rest, restNormals, options, report, encodeProgress);
  const detail::GltfScene scene = buildScene(plan, baked, rest, restNormals, rig, plan.skinned ? skin.correctives : targets,
                                             plan.skinned ? &skin : nullptr, options);
  report.animations = scene.animations.size();
  const detail::EncodedGltf encoded = detail::encodeGlb(scene);
  report.sparseAccessors = encoded.sparseAccessors;
  report.encodeSeconds = secondsSince(start);
  reportProgress(progress, 0.9);

  start = Clock::now();
  report.files = detail::writeGltfFiles(encoded.glb, path);
  for (const auto& file : report.files) report.bytes += std::filesystem::file_size(file);
  report.writeSeconds = secondsSince(start);
  if (progress) progress(1.0);
  return report;
}

}  // namespace posemls
