#pragma once
// Baking: a clip evaluated frame by frame into deformed positions (and normals), the
// input of every animation export.

#include <Eigen/Core>
#include <span>
#include <vector>

#include "posemls/animation/animation.h"
#include "posemls/base/progress.h"
#include "posemls/mesh/mesh.h"
#include "posemls/mls/deformer.h"
#include "posemls/rig/rig.h"

namespace posemls {

struct BakeOptions {
  int frameStep = 1;    ///< bake every Nth frame from the clip's start (>= 1); the end frame is always baked
  bool normals = true;  ///< also compute the deformed vertex normals (area weighted, unit length)
};

/// One or more clips baked at lists of frames, one clip after the other.
struct BakedAnimation {
  std::vector<double> frames;           ///< clip frames, increasing within each clip
  std::vector<double> times;            ///< seconds from the clip's start, (frame - startFrame) / fps
  std::vector<std::size_t> clipStarts;  ///< clip c's frames are [clipStarts[c], clipStarts[c + 1])
  std::size_t vertexCount = 0;
  std::vector<Eigen::Vector3f> positions;  ///< frames.size() x #V, frame-major
  std::vector<Eigen::Vector3f> normals;    ///< the same shape, or empty without normals

  std::size_t frameCount() const { return frames.size(); }
  std::span<const Eigen::Vector3f> positionsAt(std::size_t frame) const {
    return {positions.data() + frame * vertexCount, vertexCount};
  }
  std::span<const Eigen::Vector3f> normalsAt(std::size_t frame) const {
    return {normals.data() + frame * vertexCount, vertexCount};
  }
};

/// The frames a bake samples: startFrame, startFrame + step, ... and endFrame (always
/// included, so the bake spans the whole clip). Throws ExportError naming the clip if
/// frameStep < 1 or the clip's range is not finite.
std::vector<double> bakeFrames(const Clip& clip, int frameStep);

/// Evaluates `clip` posing `rig` at bakeFrames() through the pose path (evaluateFrame:
/// IK solved, then deformed on all cores), normals (when asked) from `triangles`, several
/// frames at once. Throws ExportError on bad options, SolveError when the deformer's
/// weights are not the rig's, Cancelled when `progress` returns false.
BakedAnimation bakeClip(const Deformer& deformer, const Rig& rig, const std::vector<Triangle>& triangles, const Clip& clip,
                        const BakeOptions& options = {}, const ProgressCallback& progress = {});

/// Several clips baked one after the other (see BakedAnimation::clipStarts), as bakeClip.
BakedAnimation bakeClips(const Deformer& deformer, const Rig& rig, const std::vector<Triangle>& triangles,
                         const std::vector<const Clip*>& clips, const BakeOptions& options = {},
                         const ProgressCallback& progress = {});

}  // namespace posemls
