#include "posemls/animation/bake.h"

#include <cmath>
#include <string>

#include "posemls/animation/pose_evaluation.h"
#include "posemls/base/errors.h"

namespace posemls {

namespace {

std::string clipContext(const Clip& clip) { return "clip '" + clip.name + "'"; }

}  // namespace

std::vector<double> bakeFrames(const Clip& clip, int frameStep) {
  if (frameStep < 1) throw ExportError(clipContext(clip) + ": frame step must be at least 1, got " + std::to_string(frameStep));
  if (!std::isfinite(clip.startFrame) || !std::isfinite(clip.endFrame) || clip.endFrame < clip.startFrame)
    throw ExportError(clipContext(clip) + ": the frame range must be finite with end >= start");
  std::vector<double> frames;
  // Whole steps from the start; a last partial step ends exactly on the end frame.
  const auto steps = static_cast<std::size_t>(std::floor((clip.endFrame - clip.startFrame) / frameStep + kFrameEpsilon));
  for (std::size_t i = 0; i <= steps; ++i) frames.push_back(clip.startFrame + double(i) * frameStep);
  if (clip.endFrame - frames.back() > kFrameEpsilon) frames.push_back(clip.endFrame);
  return frames;
}

BakedAnimation bakeClip(const Deformer& deformer, const Rig& rig, const std::vector<Triangle>& triangles, const Clip& clip,
                        const BakeOptions& options, const ProgressCallback& progress) {
  return bakeClips(deformer, rig, triangles, {&clip}, options, progress);
}

BakedAnimation bakeClips(const Deformer& deformer, const Rig& rig, const std::vector<Triangle>& triangles,
                         const std::vector<const Clip*>& clips, const BakeOptions& options, const ProgressCallback& progress) {
  BakedAnimation baked;
  baked.vertexCount = deformer.vertexCount();
  std::vector<const Clip*> clipOfFrame;
  for (const Clip* clip : clips) {
    baked.clipStarts.push_back(baked.frames.size());
    for (double frame : bakeFrames(*clip, options.frameStep)) {
      baked.frames.push_back(frame);
      baked.times.push_back((frame - clip->startFrame) / clip->fps);
      clipOfFrame.push_back(clip);
    }
  }
  baked.clipStarts.push_back(baked.frames.size());
  const std::size_t frameCount = baked.frames.size();
  baked.positions.resize(frameCount * baked.vertexCount);

  // Deform frame by frame (each one already runs on every core), then the normals of
  // all frames in parallel: they are serial per frame and independent across frames.
  const double deformShare = options.normals ? 0.7 : 1.0;
  for (std::size_t f = 0; f < frameCount; ++f) {
    evaluateFrame(deformer, rig, *clipOfFrame[f], baked.frames[f],
                  std::span<Eigen::Vector3f>(baked.positions.data() + f * baked.vertexCount, baked.vertexCount));
    if (progress && !progress(deformShare * double(f + 1) / double(frameCount))) throw Cancelled();
  }
  if (!options.normals) return baked;

  baked.normals.resize(baked.positions.size());
  bool cancelled = false;
  std::size_t done = 0;
#pragma omp parallel for schedule(dynamic, 1)
  for (std::size_t f = 0; f < frameCount; ++f) {
    bool skip;
#pragma omp atomic read
    skip = cancelled;
    if (skip) continue;
    computeVertexNormals(baked.positionsAt(f), triangles,
                         std::span<Eigen::Vector3f>(baked.normals.data() + f * baked.vertexCount, baked.vertexCount));
#pragma omp critical(bake_progress)
    {
      ++done;
      if (progress && !progress(deformShare + (1.0 - deformShare) * double(done) / double(frameCount))) {
#pragma omp atomic write
        cancelled = true;
      }
    }
  }
  if (cancelled) throw Cancelled();
  return baked;
}

}  // namespace posemls
