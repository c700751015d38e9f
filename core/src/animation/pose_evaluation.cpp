#include "posemls/animation/pose_evaluation.h"

#include <algorithm>
#include <cmath>

#include "posemls/base/errors.h"

namespace posemls {

std::vector<IkControls> sampleIkControls(const Clip& clip, const Rig& rig, double frame) {
  std::vector<IkControls> controls = restIkControls(rig);
  if (controls.empty()) return controls;
  const double at = wrapFrame(clip, frame);
  for (std::size_t c = 0; c < rig.ikChains.size(); ++c) {
    const IkChain& chain = rig.ikChains[c];
    IkControls& control = controls[c];
    if (const auto it = clip.tracks.find(chain.name); it != clip.tracks.end()) {
      control.targetOffset = sampleChannel(it->second.translation, at);
      control.targetRotation = sampleChannel(it->second.rotation, at);
    }
    if (const auto it = clip.tracks.find(ikPoleTrack(chain)); it != clip.tracks.end())
      control.poleOffset = sampleChannel(it->second.translation, at);
    if (const auto it = clip.tracks.find(ikBlendTrack(chain)); it != clip.tracks.end() && !it->second.translation.empty())
      control.blend = sampleChannel(it->second.translation, at).x();
  }
  return controls;
}

Pose solvePose(const Clip& clip, const Rig& rig, double frame, Pose fk) {
  if (!rig.ikChains.empty()) solveIk(rig, sampleIkControls(clip, rig, frame), fk);
  return fk;
}

Pose evaluatePose(const Clip& clip, const Rig& rig, double frame) {
  return solvePose(clip, rig, frame, sampleClip(clip, rig, frame));
}

void deformPose(const Deformer& deformer, const Rig& rig, const Pose& solved, std::span<Eigen::Vector3f> out) {
  const std::vector<Handle>& weighted = deformer.handles();
  if (weighted.size() != rig.handles.size())
    throw SolveError("deform: the weights were computed for " + std::to_string(weighted.size()) + " handles, the rig has " +
                     std::to_string(rig.handles.size()) + ": recompute them");
  for (std::size_t i = 0; i < weighted.size(); ++i)
    if (!weighted[i].sameWeightsAs(rig.handles[i]))
      throw SolveError("deform: handle '" + rig.handles[i].name + "' changed since its weights were computed: recompute them");
  deformer.deform(poseRig(rig, solved), out);
}

void evaluateFrame(const Deformer& deformer, const Rig& rig, const Clip& clip, double frame, std::span<Eigen::Vector3f> out) {
  deformPose(deformer, rig, evaluatePose(clip, rig, frame), out);
}

std::vector<Eigen::Vector3f> deformMesh(const Mesh& rest, const Rig& rig, const Pose& pose, const DeformOptions& options) {
  const Deformer deformer(rest, rig.deformationHandles(), options);
  std::vector<Eigen::Vector3f> out(rest.positions.size());
  deformPose(deformer, rig, pose, out);
  return out;
}

namespace {

/// The frames (indices into `rotations`) a linear rotation track needs so that slerping
/// between them stays within `tolerance` radians of every frame: a key where the next
/// frame would break the run, at most `longest` frames apart (which bounds the check's cost).
std::vector<std::size_t> sparseRotationKeys(const std::vector<double>& frames, const std::vector<Eigen::Quaternionf>& rotations,
                                            float tolerance, std::size_t longest) {
  const std::size_t n = frames.size();
  std::vector<std::size_t> kept{0};
  std::size_t from = 0;
  for (std::size_t to = 2; to < n; ++to) {
    bool fits = to - from <= longest;
    for (std::size_t m = from + 1; m < to && fits; ++m) {
      const float t = float((frames[m] - frames[from]) / (frames[to] - frames[from]));
      fits = rotations[from].slerp(t, rotations[to]).angularDistance(rotations[m]) <= tolerance;
    }
    if (!fits) kept.push_back(from = to - 1);
  }
  if (n > 1) kept.push_back(n - 1);
  return kept;
}

}  // namespace

std::size_t bakeIkToFk(Clip& clip, const Rig& rig, int frameStep) {
  const std::string where = "clip '" + clip.name + "'";
  if (frameStep < 1) throw ProjectError(where + ": frame step must be at least 1, got " + std::to_string(frameStep));
  if (!std::isfinite(clip.startFrame) || !std::isfinite(clip.endFrame) || clip.endFrame < clip.startFrame)
    throw ProjectError(where + ": the frame range must be finite with end >= start");
  if (rig.ikChains.empty()) return 0;
  std::vector<double> frames;
  for (double f = clip.startFrame; f <= clip.endFrame + kFrameEpsilon; f += frameStep) frames.push_back(f);
  if (clip.endFrame - frames.back() > kFrameEpsilon) frames.push_back(clip.endFrame);
  // Every frame evaluated first (the keys written must not feed back into later frames),
  // keeping only the chains' bones' rotations: a long clip's poses would not fit.
  std::vector<int> bones;
  for (const IkChain& chain : rig.ikChains)
    for (const std::string& bone : {chain.upper, chain.lower, chain.end}) bones.push_back(rig.find(bone));
  std::vector<std::vector<Eigen::Quaternionf>> rotations(bones.size(), std::vector<Eigen::Quaternionf>(frames.size()));
  for (std::size_t i = 0; i < frames.size(); ++i) {
    const Pose pose = evaluatePose(clip, rig, frames[i]);
    for (std::size_t k = 0; k < bones.size(); ++k) rotations[k][i] = pose.locals[std::size_t(bones[k])].rotation.normalized();
  }
  std::size_t written = 0;
  for (std::size_t k = 0; k < bones.size(); ++k) {
    const std::string& bone = rig.handles[std::size_t(bones[k])].name;
    // The baked range is the bake's alone: keys left between the new ones would bend it.
    auto& keys = clip.tracks[bone].rotation;
    keys.erase(std::remove_if(keys.begin(), keys.end(),
                              [&](const RotationKey& key) {
                                return key.frame >= clip.startFrame - kFrameEpsilon && key.frame <= clip.endFrame + kFrameEpsilon;
                              }),
               keys.end());
    for (const std::size_t i : sparseRotationKeys(frames, rotations[k], kBakeIkTolerance, kBakeIkLongestGap)) {
      insertKey(clip, bone, RotationKey{frames[i], rotations[k][i], Interpolation::Linear});
      ++written;
    }
  }
  for (const IkChain& chain : rig.ikChains) {
    HandleTrack& blend = clip.tracks[ikBlendTrack(chain)];
    blend.translation.clear();
    insertKey(clip, ikBlendTrack(chain), TranslationKey{clip.startFrame, Eigen::Vector3f::Zero(), Interpolation::Constant});
    ++written;
  }
  return written;
}

}  // namespace posemls
