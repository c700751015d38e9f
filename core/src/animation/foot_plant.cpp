#include "posemls/animation/foot_plant.h"

#include <algorithm>
#include <cmath>

#include "posemls/animation/pose_evaluation.h"
#include "posemls/base/errors.h"
#include "posemls/rig/ik.h"
#include "posemls/rig/pose.h"

namespace posemls {

namespace {

struct FootChain {
  std::size_t chain;
  int upper, lower, end, targetParent, poleParent;
  float leg;  ///< at rest: hip to knee to ankle
};

Eigen::Vector3f pivotAt(const Rig& rig, const std::vector<Eigen::Affine3f>& globals, int index) {
  return globals[std::size_t(index)] * rig.handles[std::size_t(index)].pivot();
}

/// The chains whose end bone is in the lowest fifth of the rig at rest; when there are
/// none, one made for each such bone with a parent and grandparent and no such child
/// (a biped's feet, a quadruped's four paws).
std::vector<FootChain> footChains(Rig& rig, FootPlanting& report) {
  float bottom = 1e30f, top = -1e30f;
  for (const RigHandle& h : rig.handles) {
    bottom = std::min({bottom, h.head.y(), h.tail.y()});
    top = std::max({top, h.head.y(), h.tail.y()});
  }
  const auto low = [&](int b) { return b >= 0 && rig.handles[std::size_t(b)].pivot().y() <= bottom + 0.2f * (top - bottom); };
  const auto isFoot = [&](const IkChain& chain) { return low(rig.find(chain.end)); };
  if (std::none_of(rig.ikChains.begin(), rig.ikChains.end(), isFoot)) {
    const auto candidate = [&](int b) {
      const int parent = rig.handles[std::size_t(b)].parent;
      return low(b) && parent >= 0 && rig.handles[std::size_t(parent)].parent >= 0;
    };
    for (int b = 0; b < int(rig.handles.size()); ++b) {
      if (!candidate(b)) continue;
      bool lowerChild = false;
      for (int c = 0; c < int(rig.handles.size()); ++c) lowerChild |= rig.handles[std::size_t(c)].parent == b && candidate(c);
      if (lowerChild) continue;
      try {
        rig.ikChains.push_back(makeIkChain(rig, b));
        report.chainsAdded.push_back(rig.ikChains.back().name);
      } catch (const RigError&) {
        // bones of no length, or already in a chain: not plantable
      }
    }
  }
  std::vector<FootChain> feet;
  for (std::size_t c = 0; c < rig.ikChains.size(); ++c) {
    const IkChain& chain = rig.ikChains[c];
    if (!isFoot(chain)) continue;
    FootChain f{c, rig.find(chain.upper), rig.find(chain.lower), rig.find(chain.end),
                chain.targetParent.empty() ? -1 : rig.find(chain.targetParent), chain.poleParent.empty() ? -1 : rig.find(chain.poleParent), 0.0f};
    if (f.upper < 0 || f.lower < 0 || f.end < 0) continue;
    const auto pivot = [&](int i) { return rig.handles[std::size_t(i)].pivot(); };
    f.leg = (pivot(f.upper) - pivot(f.lower)).norm() + (pivot(f.lower) - pivot(f.end)).norm();
    if (f.leg > 0.0f) feet.push_back(f);
  }
  if (feet.empty())
    throw ProjectError("plant feet: the rig has no IK chain on a foot, and no bone in its lowest fifth with a parent and grandparent to make one");
  return feet;
}

/// Per frame, how much the foot is held (1 in contact, easing to 0 over `ease` frames
/// either side) and the place it is held at (where it landed, at the contact's lowest).
struct Plan {
  std::vector<float> weight;
  std::vector<Eigen::Vector3f> place;
  std::size_t contacts = 0, planted = 0;
};

Plan planContacts(const std::vector<Eigen::Vector3f>& ankle, float leg, double fps) {
  const std::size_t n = ankle.size();
  Plan plan{std::vector<float>(n, 0.0f), ankle, 0, 0};
  float lowest = 1e30f;
  for (const Eigen::Vector3f& a : ankle) lowest = std::min(lowest, a.y());
  std::vector<char> down(n, 0);
  for (std::size_t f = 0; f < n; ++f) {
    const std::size_t prev = f > 0 ? f - 1 : f, next = f + 1 < n ? f + 1 : f;
    Eigen::Vector3f step = ankle[next] - ankle[prev];
    step.y() = 0.0f;
    const float speed = next > prev ? step.norm() / float(next - prev) * float(fps) : 0.0f;
    down[f] = ankle[f].y() <= lowest + kContactHeight * leg && speed <= kContactSpeed * leg;
  }
  const std::size_t shortest = std::max<std::size_t>(2, std::size_t(std::lround(0.05 * fps)));
  const int ease = std::max(1, int(std::lround(0.08 * fps)));
  for (std::size_t f = 0; f < n;) {
    if (!down[f]) {
      ++f;
      continue;
    }
    std::size_t last = f;
    while (last + 1 < n && down[last + 1]) ++last;
    if (last - f + 1 >= shortest) {
      // Held where it landed (easing in moves it nowhere), at the contact's lowest.
      Eigen::Vector3f place = ankle[f];
      for (std::size_t k = f; k <= last; ++k) place.y() = std::min(place.y(), ankle[k].y());
      ++plan.contacts;
      plan.planted += last - f + 1;
      for (int k = int(f) - ease; k <= int(last) + ease; ++k) {
        if (k < 0 || k >= int(n)) continue;
        const int away = k < int(f) ? int(f) - k : (k > int(last) ? k - int(last) : 0);
        const float s = 1.0f - float(away) / float(ease + 1);
        const float w = s * s * (3.0f - 2.0f * s);
        if (w > plan.weight[std::size_t(k)]) plan.weight[std::size_t(k)] = w, plan.place[std::size_t(k)] = place;
      }
    }
    f = last + 1;
  }
  return plan;
}

}  // namespace

FootPlanting plantFeet(Clip& clip, Rig& rig) {
  if (!std::isfinite(clip.startFrame) || !std::isfinite(clip.endFrame) || clip.endFrame < clip.startFrame)
    throw ProjectError("plant feet: clip '" + clip.name + "': the frame range must be finite with end >= start");
  FootPlanting report;
  const std::vector<FootChain> feet = footChains(rig, report);
  std::vector<double> frames;
  for (double f = clip.startFrame; f <= clip.endFrame + kFrameEpsilon; f += 1.0) frames.push_back(f);
  // The FK ankles (the clip's own chain keys, if any, are replaced below).
  std::vector<std::vector<Eigen::Vector3f>> ankles(feet.size(), std::vector<Eigen::Vector3f>(frames.size()));
  for (std::size_t i = 0; i < frames.size(); ++i) {
    const std::vector<Eigen::Affine3f> globals = globalTransforms(rig, sampleClip(clip, rig, frames[i]));
    for (std::size_t k = 0; k < feet.size(); ++k) ankles[k][i] = pivotAt(rig, globals, feet[k].end);
  }
  std::vector<Plan> plans;
  for (std::size_t k = 0; k < feet.size(); ++k) {
    plans.push_back(planContacts(ankles[k], feet[k].leg, clip.fps));
  }
  for (const FootChain& f : feet) {
    const IkChain& chain = rig.ikChains[f.chain];
    for (const std::string& track : {chain.name, ikPoleTrack(chain), ikBlendTrack(chain)}) clip.tracks.erase(track);
    insertKey(clip, ikBlendTrack(chain), TranslationKey{clip.startFrame, Eigen::Vector3f::Ones(), Interpolation::Constant});
  }
  std::vector<Eigen::Vector3f> bend(feet.size(), Eigen::Vector3f::Zero());
  for (std::size_t k = 0; k < feet.size(); ++k) {
    const IkChain& chain = rig.ikChains[feet[k].chain];
    bend[k] = (chain.pole - rig.handles[std::size_t(feet[k].lower)].pivot()).normalized();
  }
  for (std::size_t i = 0; i < frames.size(); ++i) {
    const std::vector<Eigen::Affine3f> globals = globalTransforms(rig, sampleClip(clip, rig, frames[i]));
    for (std::size_t k = 0; k < feet.size(); ++k) {
      const FootChain& f = feet[k];
      const IkChain& chain = rig.ikChains[f.chain];
      const Plan& plan = plans[k];
      Eigen::Vector3f target = ankles[k][i] + plan.weight[i] * (plan.place[i] - ankles[k][i]);
      // No lower than the foot at rest, the ankle nor the toe (the foot keeps its FK turn).
      const RigHandle& foot = rig.handles[std::size_t(f.end)];
      const Eigen::Matrix3f turn = nearestRotation(globals[std::size_t(f.end)].linear());
      const float toe = (turn * (foot.tail - foot.pivot())).y(), restToe = (foot.tail - foot.pivot()).y();
      target.y() += std::max(0.0f, foot.pivot().y() + std::min(0.0f, restToe) - (target.y() + std::min(0.0f, toe)));
      insertKey(clip, chain.name,
                TranslationKey{frames[i], ikOffsetFor(f.targetParent, chain.target, globals, target), Interpolation::Linear});
      const Eigen::Matrix3f space = f.targetParent >= 0 ? nearestRotation(globals[std::size_t(f.targetParent)].linear()) : Eigen::Matrix3f::Identity();
      const Eigen::Matrix3f shin = nearestRotation(globals[std::size_t(f.lower)].linear());
      insertKey(clip, chain.name, RotationKey{frames[i], Eigen::Quaternionf(Eigen::Matrix3f(space.transpose() * shin)).normalized(),
                                              Interpolation::Linear});
      if (!chain.poleHandle.empty()) continue;
      // The pole out from the FK knee, away from the hip-ankle line: IK bends as FK did.
      const Eigen::Vector3f hip = pivotAt(rig, globals, f.upper), knee = pivotAt(rig, globals, f.lower);
      const Eigen::Vector3f line = (ankles[k][i] - hip).normalized();
      const Eigen::Vector3f out = (knee - hip) - (knee - hip).dot(line) * line;
      if (out.norm() > 1e-3f * f.leg) bend[k] = out.normalized();
      insertKey(clip, ikPoleTrack(chain),
                TranslationKey{frames[i], ikOffsetFor(f.poleParent, chain.pole, globals, knee + 0.5f * f.leg * bend[k]), Interpolation::Linear});
    }
  }
  for (std::size_t k = 0; k < feet.size(); ++k)
    report.feet.push_back({rig.ikChains[feet[k].chain].name, plans[k].contacts, plans[k].planted});
  return report;
}

}  // namespace posemls
