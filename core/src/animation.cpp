#include "posemls/animation.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <type_traits>

#include "posemls/errors.h"

namespace posemls {

namespace {

using Vec2 = Eigen::Vector2f;
using Vec3 = Eigen::Vector3f;
using Quatd = Eigen::Quaterniond;
using Vec3d = Eigen::Vector3d;

std::string formatNumber(double v) {
  char buffer[32];
  std::snprintf(buffer, sizeof buffer, "%g", v);
  return buffer;
}

std::string clipLabel(const Clip& clip) { return "clip '" + clip.name + "'"; }

std::string trackLabel(const Clip& clip, const std::string& handle) {
  return clipLabel(clip) + ": track '" + handle + "'";
}

/// Calls f(keys) with the channel `channel` of `track` (const or not).
template <class Track, class F>
decltype(auto) withChannel(Track& track, Channel channel, F&& f) {
  switch (channel) {
    case Channel::Translation:
      return f(track.translation);
    case Channel::Rotation:
      return f(track.rotation);
    case Channel::Scale:
      break;
  }
  return f(track.scale);
}

/// Calls f(keys, channel) for each of the three channels of `track`.
template <class Track, class F>
void forEachChannel(Track& track, F&& f) {
  f(track.translation, Channel::Translation);
  f(track.rotation, Channel::Rotation);
  f(track.scale, Channel::Scale);
}

/// Index of the key within kFrameEpsilon of `frame`, or -1.
template <class K>
std::ptrdiff_t findKey(const std::vector<K>& keys, double frame) {
  const auto it = std::lower_bound(keys.begin(), keys.end(), frame - kFrameEpsilon,
                                   [](const K& k, double f) { return k.frame < f; });
  if (it != keys.end() && std::abs(it->frame - frame) <= kFrameEpsilon) return it - keys.begin();
  return -1;
}

/// Inserts `key` keeping `keys` sorted, replacing a key within kFrameEpsilon.
template <class K>
void insertSorted(std::vector<K>& keys, const K& key) {
  if (const std::ptrdiff_t at = findKey(keys, key.frame); at >= 0) {
    keys[at] = key;
    return;
  }
  const auto it =
      std::upper_bound(keys.begin(), keys.end(), key.frame, [](double f, const K& k) { return f < k.frame; });
  keys.insert(it, key);
}

/// Removes keys within kFrameEpsilon of the next one (the later one wins).
template <class K>
void mergeCloseKeys(std::vector<K>& keys) {
  std::vector<K> merged;
  merged.reserve(keys.size());
  for (const K& k : keys) {
    if (!merged.empty() && std::abs(k.frame - merged.back().frame) <= kFrameEpsilon) merged.pop_back();
    merged.push_back(k);
  }
  keys = std::move(merged);
}

void checkFrame(double frame, const std::string& label) {
  if (!std::isfinite(frame)) throw ProjectError(label + ": frame is not finite");
}

/// A unit rotation from `q`: normalised unless already unit within 1e-5 (so normalising
/// twice, or a round trip through a file, leaves the bits alone). Throws on zero or NaN.
Eigen::Quaternionf unitRotation(const Eigen::Quaternionf& q, const std::string& label) {
  if (!q.coeffs().allFinite()) throw ProjectError(label + ": value is not finite (NaN or Inf)");
  const float n2 = q.squaredNorm();
  if (!(n2 > 1e-24f)) throw ProjectError(label + ": quaternion has zero length");
  return std::abs(n2 - 1.0f) <= 1e-5f ? q : q.normalized();
}

void checkVector(const auto& v, const std::string& label) {
  if (!v.allFinite()) throw ProjectError(label + ": value is not finite (NaN or Inf)");
}

TranslationKey checkedKey(TranslationKey key, const std::string& label) {
  checkFrame(key.frame, label);
  checkVector(key.value, label);
  return key;
}

RotationKey checkedKey(RotationKey key, const std::string& label) {
  checkFrame(key.frame, label);
  key.value = unitRotation(key.value, label);
  return key;
}

ScaleKey checkedKey(ScaleKey key, const std::string& label) {
  checkFrame(key.frame, label);
  checkVector(key.value, label);
  if (!(key.value.minCoeff() > 0.0f)) throw ProjectError(label + ": scale must be positive");
  return key;
}

template <class K>
Channel channelOf();
template <>
Channel channelOf<TranslationKey>() {
  return Channel::Translation;
}
template <>
Channel channelOf<RotationKey>() {
  return Channel::Rotation;
}
template <>
Channel channelOf<ScaleKey>() {
  return Channel::Scale;
}

template <class K>
void insertChecked(Clip& clip, const std::string& handle, const K& key) {
  const std::string label = trackLabel(clip, handle) + ": " + channelName(channelOf<K>()) + " key";
  if (handle.empty()) throw ProjectError(clipLabel(clip) + ": track '': handle name is empty");
  const K checked = checkedKey(key, label);
  HandleTrack& track = clip.tracks[handle];
  withChannel(track, channelOf<K>(), [&](auto& keys) {
    if constexpr (std::is_same_v<std::decay_t<decltype(keys)>, std::vector<K>>) insertSorted(keys, checked);
  });
}

void removeEmptyTracks(Clip& clip) {
  std::erase_if(clip.tracks, [](const auto& entry) { return entry.second.empty(); });
}

// ---- vector channels -------------------------------------------------------------------

/// Index i of the segment [keys[i], keys[i+1]) holding `frame`.
/// Precondition: keys.front().frame < frame < keys.back().frame.
template <class K>
std::size_t segmentOf(const std::vector<K>& keys, double frame) {
  const auto it =
      std::upper_bound(keys.begin(), keys.end(), frame, [](double f, const K& k) { return f < k.frame; });
  return static_cast<std::size_t>(it - keys.begin()) - 1;
}

/// Blender's auto-clamped tangent (value per frame) of component c at key j: the mean of
/// the slopes to the two neighbours, flat at an extremum and at the ends, clamped to 3x
/// the smaller slope so neither 1/3-interval handle passes a neighbour's value.
template <class V>
double autoClampedSlope(const std::vector<Key<V>>& keys, std::size_t j, int c) {
  if (j == 0 || j + 1 >= keys.size()) return 0.0;
  const double v = keys[j].value[c];
  const double before = (v - keys[j - 1].value[c]) / (keys[j].frame - keys[j - 1].frame);
  const double after = (keys[j + 1].value[c] - v) / (keys[j + 1].frame - keys[j].frame);
  if (!(before * after > 0.0)) return 0.0;  // an extremum, or a flat neighbour
  const double mean = 0.5 * (before + after);
  const double limit = 3.0 * std::min(std::abs(before), std::abs(after));
  return std::abs(mean) > limit ? std::copysign(limit, mean) : mean;
}

template <class V>
V sampleVector(const std::vector<Key<V>>& keys, double frame, const V& rest) {
  if (keys.empty()) return rest;
  if (!(frame > keys.front().frame)) return keys.front().value;  // also a NaN frame
  if (frame >= keys.back().frame) return keys.back().value;
  const std::size_t i = segmentOf(keys, frame);
  const Key<V>& k0 = keys[i];
  const Key<V>& k1 = keys[i + 1];
  if (frame == k0.frame || k0.interpolation == Interpolation::Constant) return k0.value;
  const double h = k1.frame - k0.frame;
  const double u = (frame - k0.frame) / h;
  V out;
  for (int c = 0; c < out.size(); ++c) {
    const double p0 = k0.value[c];
    const double p3 = k1.value[c];
    double value;
    if (k0.interpolation == Interpolation::Linear) {
      value = (1.0 - u) * p0 + u * p3;
    } else {
      // Handles at 1/3 of the interval on both sides: x(u) is linear, so u is the frame fraction.
      const double p1 = p0 + autoClampedSlope(keys, i, c) * h / 3.0;
      const double p2 = p3 - autoClampedSlope(keys, i + 1, c) * h / 3.0;
      const double s = 1.0 - u;
      value = s * s * s * p0 + 3.0 * s * s * u * p1 + 3.0 * s * u * u * p2 + u * u * u * p3;
    }
    // The control values lie in [p0, p3], so this only removes rounding.
    out[c] = static_cast<float>(std::clamp(value, std::min(p0, p3), std::max(p0, p3)));
  }
  return out;
}

// ---- rotations ---------------------------------------------------------------------------

/// The rotation vector (angle * axis) of q, the short way (angle in [0, pi]). Works for a
/// q that is not quite unit length: the angle comes from atan2, which ignores the scale.
Vec3d logShort(const Quatd& q) {
  Vec3d v = q.vec();
  double w = q.w();
  if (w < 0.0) {
    w = -w;
    v = -v;
  }
  const double s = v.norm();
  if (s == 0.0) return Vec3d::Zero();
  return v * (2.0 * std::atan2(s, w) / s);
}

/// The unit quaternion of rotation vector r.
Quatd expRotation(const Vec3d& r) {
  const double angle = r.norm();
  if (angle == 0.0) return Quatd::Identity();
  const Vec3d v = r * (std::sin(0.5 * angle) / angle);
  return Quatd(std::cos(0.5 * angle), v.x(), v.y(), v.z());
}

Quatd toDouble(const Eigen::Quaternionf& q) { return q.cast<double>().normalized(); }

/// +1 or -1: the sign that puts key j in the hemisphere of key j-1, chained from key 0.
double alignedSign(const std::vector<RotationKey>& keys, std::size_t j) {
  double sign = 1.0;
  for (std::size_t k = 1; k <= j; ++k)
    if (keys[k - 1].value.coeffs().dot(keys[k].value.coeffs()) < 0.0f) sign = -sign;
  return sign;
}

/// The auto-clamped angular velocity (radians per frame, body frame) at key j.
Vec3d autoClampedVelocity(const std::vector<RotationKey>& keys, std::size_t j) {
  if (j == 0 || j + 1 >= keys.size()) return Vec3d::Zero();
  const Quatd q = toDouble(keys[j].value);
  // log(a^-1 b) is the same vector in a's and b's body frames (it commutes with itself).
  const Vec3d before =
      logShort(toDouble(keys[j - 1].value).conjugate() * q) / (keys[j].frame - keys[j - 1].frame);
  const Vec3d after = logShort(q.conjugate() * toDouble(keys[j + 1].value)) / (keys[j + 1].frame - keys[j].frame);
  if (!(before.dot(after) > 0.0)) return Vec3d::Zero();  // the motion reverses or turns aside
  Vec3d mean = 0.5 * (before + after);
  const double limit = 3.0 * std::min(before.norm(), after.norm());
  if (const double n = mean.norm(); n > limit) mean *= limit / n;
  return mean;
}

Eigen::Quaternionf toFloat(const Quatd& q) { return q.normalized().cast<float>(); }

Eigen::Quaternionf sampleRotation(const std::vector<RotationKey>& keys, double frame, const Eigen::Quaternionf& rest) {
  if (keys.empty()) return rest;
  if (!(frame > keys.front().frame)) return keys.front().value;
  if (frame >= keys.back().frame) {
    const std::size_t last = keys.size() - 1;
    return alignedSign(keys, last) > 0.0 ? keys[last].value : Eigen::Quaternionf(-keys[last].value.coeffs());
  }
  const std::size_t i = segmentOf(keys, frame);
  const RotationKey& k0 = keys[i];
  const RotationKey& k1 = keys[i + 1];
  const double sign0 = alignedSign(keys, i);
  if (frame == k0.frame || k0.interpolation == Interpolation::Constant)
    return sign0 > 0.0 ? k0.value : Eigen::Quaternionf(-k0.value.coeffs());
  const double sign1 = k0.value.coeffs().dot(k1.value.coeffs()) < 0.0f ? -sign0 : sign0;
  const Quatd q0(toDouble(k0.value).coeffs() * sign0);
  const Quatd q1(toDouble(k1.value).coeffs() * sign1);
  const double h = k1.frame - k0.frame;
  const double u = (frame - k0.frame) / h;
  if (k0.interpolation == Interpolation::Linear) {
    const Quatd relative = q0.conjugate() * q1;  // w = q0 . q1 >= 0: the short way
    return toFloat(q0 * expRotation(u * logShort(relative)));
  }
  // Cumulative cubic Bezier (Kim, Kim and Shin 1995) in q0's body frame:
  // q(u) = q0 exp(b1 w1) exp(b2 w2) exp(b3 w3), whose end velocities are 3 w1 and 3 w3.
  const Vec3d w1 = autoClampedVelocity(keys, i) * (h / 3.0);
  const Vec3d w3 = autoClampedVelocity(keys, i + 1) * (h / 3.0);
  const Quatd middle = expRotation(-w1) * (q0.conjugate() * q1) * expRotation(-w3);
  const Vec3d w2 = logShort(middle);
  // exp(w2) is +-middle; the sign makes q(1) land on q1 rather than -q1.
  const double endSign = middle.w() < 0.0 ? -1.0 : 1.0;
  const double s = 1.0 - u;
  const double b1 = 1.0 - s * s * s;
  const double b2 = u * u * (3.0 - 2.0 * u);
  const double b3 = u * u * u;
  const Quatd q = q0 * expRotation(b1 * w1) * expRotation(b2 * w2) * expRotation(b3 * w3);
  return toFloat(Quatd(q.coeffs() * endSign));
}

}  // namespace

// ---- names -------------------------------------------------------------------------------

const char* interpolationName(Interpolation interpolation) {
  switch (interpolation) {
    case Interpolation::Constant:
      return "constant";
    case Interpolation::Linear:
      return "linear";
    case Interpolation::Bezier:
      break;
  }
  return "bezier";
}

std::optional<Interpolation> interpolationFromName(std::string_view name) {
  if (name == "constant") return Interpolation::Constant;
  if (name == "linear") return Interpolation::Linear;
  if (name == "bezier") return Interpolation::Bezier;
  return std::nullopt;
}

const char* channelName(Channel channel) {
  switch (channel) {
    case Channel::Translation:
      return "translation";
    case Channel::Rotation:
      return "rotation";
    case Channel::Scale:
      break;
  }
  return "scale";
}

bool ChannelSet::contains(Channel channel) const {
  switch (channel) {
    case Channel::Translation:
      return translation;
    case Channel::Rotation:
      return rotation;
    case Channel::Scale:
      break;
  }
  return scale;
}

ChannelSet ChannelSet::only(Channel channel) {
  return ChannelSet{channel == Channel::Translation, channel == Channel::Rotation, channel == Channel::Scale};
}

bool HandleTrack::empty() const { return translation.empty() && rotation.empty() && scale.empty(); }

std::size_t HandleTrack::keyCount(Channel channel) const {
  return withChannel(*this, channel, [](const auto& keys) { return keys.size(); });
}

bool KeyClipboard::empty() const {
  return std::all_of(tracks.begin(), tracks.end(), [](const auto& entry) { return entry.second.empty(); });
}

double KeyClipboard::firstFrame() const {
  double first = 0.0;
  bool any = false;
  for (const auto& [name, track] : tracks)
    forEachChannel(track, [&](const auto& keys, Channel) {
      if (!keys.empty() && (!any || keys.front().frame < first)) {
        first = keys.front().frame;
        any = true;
      }
    });
  return first;
}

// ---- editing ------------------------------------------------------------------------------

void insertKey(Clip& clip, const std::string& handle, const TranslationKey& key) { insertChecked(clip, handle, key); }
void insertKey(Clip& clip, const std::string& handle, const RotationKey& key) { insertChecked(clip, handle, key); }
void insertKey(Clip& clip, const std::string& handle, const ScaleKey& key) { insertChecked(clip, handle, key); }

void insertPoseKeys(Clip& clip, const Rig& rig, const Pose& pose, double frame, const std::vector<std::string>& handles,
                    ChannelSet channels, Interpolation interpolation) {
  if (pose.locals.size() != rig.handles.size())
    throw SolveError("pose has " + std::to_string(pose.locals.size()) + " transforms for a rig of " +
                     std::to_string(rig.handles.size()) + " handles");
  std::vector<int> indices;
  if (handles.empty()) {
    for (std::size_t i = 0; i < rig.handles.size(); ++i) indices.push_back(static_cast<int>(i));
  } else {
    for (const std::string& name : handles) {
      const int index = rig.find(name);
      if (index < 0)
        throw RigError("handle '" + name + "': not in the rig" + (rig.name.empty() ? "" : " '" + rig.name + "'"));
      indices.push_back(index);
    }
  }
  // Check everything before changing anything, so a bad value leaves the clip as it was.
  Clip edited = clip;
  for (int index : indices) {
    const std::string& name = rig.handles[index].name;
    const LocalTransform& local = pose.locals[index];
    if (channels.translation) insertKey(edited, name, TranslationKey{frame, local.translation, interpolation});
    if (channels.rotation) insertKey(edited, name, RotationKey{frame, local.rotation, interpolation});
    if (channels.scale) insertKey(edited, name, ScaleKey{frame, local.scale, interpolation});
  }
  clip = std::move(edited);
}

std::vector<KeyId> allKeys(const Clip& clip) {
  return keysInRange(clip, -std::numeric_limits<double>::infinity(), std::numeric_limits<double>::infinity());
}

std::vector<KeyId> keysInRange(const Clip& clip, double from, double to) {
  std::vector<KeyId> out;
  for (const auto& entry : clip.tracks)  // not a structured binding: lambdas capture it (clang < 16)
    forEachChannel(entry.second, [&](const auto& keys, Channel channel) {
      for (const auto& k : keys)
        if (k.frame >= from - kFrameEpsilon && k.frame <= to + kFrameEpsilon) out.push_back({entry.first, channel, k.frame});
    });
  return out;
}

bool hasKey(const Clip& clip, const KeyId& key) {
  const auto it = clip.tracks.find(key.handle);
  return it != clip.tracks.end() &&
         withChannel(it->second, key.channel, [&](const auto& keys) { return findKey(keys, key.frame) >= 0; });
}

std::size_t deleteKeys(Clip& clip, const std::vector<KeyId>& keys) {
  std::size_t deleted = 0;
  for (const KeyId& id : keys) {
    const auto it = clip.tracks.find(id.handle);
    if (it == clip.tracks.end()) continue;
    withChannel(it->second, id.channel, [&](auto& channel) {
      if (const std::ptrdiff_t at = findKey(channel, id.frame); at >= 0) {
        channel.erase(channel.begin() + at);
        ++deleted;
      }
    });
  }
  removeEmptyTracks(clip);
  return deleted;
}

KeyId moveKey(Clip& clip, const KeyId& key, double toFrame) {
  const std::string label = trackLabel(clip, key.handle) + ": " + channelName(key.channel) + " key";
  checkFrame(toFrame, label);
  if (!hasKey(clip, key)) throw ProjectError(label + ": no key at frame " + formatNumber(key.frame));
  withChannel(clip.tracks.at(key.handle), key.channel, [&](auto& channel) {
    const std::ptrdiff_t at = findKey(channel, key.frame);
    auto moved = channel[at];
    channel.erase(channel.begin() + at);
    moved.frame = toFrame;
    insertSorted(channel, moved);
  });
  return {key.handle, key.channel, toFrame};
}

std::vector<KeyId> moveKeys(Clip& clip, const std::vector<KeyId>& keys, double offset) {
  if (!std::isfinite(offset)) throw ProjectError(clipLabel(clip) + ": move offset is not finite");
  // Lift every moved key out first, then put them down: a key never lands on one that moves.
  KeyClipboard lifted = copyKeys(clip, keys);
  std::vector<KeyId> liftedIds;
  for (const auto& entry : lifted.tracks)
    forEachChannel(entry.second, [&](const auto& channel, Channel c) {
      for (const auto& k : channel) liftedIds.push_back({entry.first, c, k.frame});
    });
  for (const KeyId& id : liftedIds)
    withChannel(clip.tracks.at(id.handle), id.channel,
                [&](auto& channel) { channel.erase(channel.begin() + findKey(channel, id.frame)); });
  pasteKeys(clip, lifted, offset);
  for (KeyId& id : liftedIds) id.frame += offset;
  return liftedIds;
}

void retimeClip(Clip& clip, double factor) {
  if (!(std::isfinite(factor) && factor > 0.0))
    throw ProjectError(clipLabel(clip) + ": retime factor must be positive, got " + formatNumber(factor));
  const double start = clip.startFrame;
  for (auto& [name, track] : clip.tracks)
    forEachChannel(track, [&](auto& keys, Channel) {
      for (auto& k : keys) k.frame = start + (k.frame - start) * factor;
      mergeCloseKeys(keys);
    });
  clip.endFrame = start + (clip.endFrame - start) * factor;
}

void setClipFps(Clip& clip, double fps, bool keepTimes) {
  if (!(std::isfinite(fps) && fps > 0.0))
    throw ProjectError(clipLabel(clip) + ": fps must be positive, got " + formatNumber(fps));
  if (keepTimes) retimeClip(clip, fps / clip.fps);
  clip.fps = fps;
}

std::size_t setInterpolation(Clip& clip, const std::vector<KeyId>& keys, Interpolation interpolation) {
  std::size_t changed = 0;
  for (const KeyId& id : keys) {
    const auto it = clip.tracks.find(id.handle);
    if (it == clip.tracks.end()) continue;
    withChannel(it->second, id.channel, [&](auto& channel) {
      if (const std::ptrdiff_t at = findKey(channel, id.frame); at >= 0) {
        channel[at].interpolation = interpolation;
        ++changed;
      }
    });
  }
  return changed;
}

KeyClipboard copyKeys(const Clip& clip, const std::vector<KeyId>& keys) {
  KeyClipboard out;
  for (const KeyId& id : keys) {
    const auto it = clip.tracks.find(id.handle);
    if (it == clip.tracks.end()) continue;
    withChannel(it->second, id.channel, [&](const auto& channel) {
      if (const std::ptrdiff_t at = findKey(channel, id.frame); at >= 0)
        withChannel(out.tracks[id.handle], id.channel, [&](auto& copied) {
          if constexpr (std::is_same_v<std::decay_t<decltype(copied)>, std::decay_t<decltype(channel)>>)
            insertSorted(copied, channel[at]);
        });
    });
  }
  return out;
}

void pasteKeys(Clip& clip, const KeyClipboard& clipboard, double frameOffset) {
  if (!std::isfinite(frameOffset)) throw ProjectError(clipLabel(clip) + ": paste offset is not finite");
  Clip edited = clip;
  for (const auto& entry : clipboard.tracks)
    forEachChannel(entry.second, [&](const auto& keys, Channel) {
      for (auto k : keys) {
        k.frame += frameOffset;
        insertKey(edited, entry.first, k);
      }
    });
  clip = std::move(edited);
}

namespace {

/// Calls f(keyFrame) for every key of the tracks named in `handles` (all when empty).
template <class F>
void forEachKeyFrame(const Clip& clip, const std::vector<std::string>& handles, F&& f) {
  const auto visit = [&](const HandleTrack& track) {
    forEachChannel(track, [&](const auto& keys, Channel) {
      for (const auto& k : keys) f(k.frame);
    });
  };
  if (handles.empty()) {
    for (const auto& [name, track] : clip.tracks) visit(track);
    return;
  }
  for (const std::string& name : handles)
    if (const auto it = clip.tracks.find(name); it != clip.tracks.end()) visit(it->second);
}

template <class V>
bool sameKeys(const std::vector<Key<V>>& a, const std::vector<Key<V>>& b) {
  return std::equal(a.begin(), a.end(), b.begin(), b.end(), [](const Key<V>& x, const Key<V>& y) {
    return x.frame == y.frame && x.interpolation == y.interpolation && x.value == y.value;
  });
}

bool sameKeys(const std::vector<RotationKey>& a, const std::vector<RotationKey>& b) {
  return std::equal(a.begin(), a.end(), b.begin(), b.end(), [](const RotationKey& x, const RotationKey& y) {
    return x.frame == y.frame && x.interpolation == y.interpolation && x.value.coeffs() == y.value.coeffs();
  });
}

}  // namespace

std::optional<double> nextKeyFrame(const Clip& clip, double frame, const std::vector<std::string>& handles) {
  if (!std::isfinite(frame)) return std::nullopt;
  std::optional<double> best;
  forEachKeyFrame(clip, handles, [&](double k) {
    if (k > frame + kFrameEpsilon && (!best || k < *best)) best = k;
  });
  return best;
}

std::optional<double> previousKeyFrame(const Clip& clip, double frame, const std::vector<std::string>& handles) {
  if (!std::isfinite(frame)) return std::nullopt;
  std::optional<double> best;
  forEachKeyFrame(clip, handles, [&](double k) {
    if (k < frame - kFrameEpsilon && (!best || k > *best)) best = k;
  });
  return best;
}

bool clipsEqual(const Clip& a, const Clip& b) {
  if (a.name != b.name || a.fps != b.fps || a.startFrame != b.startFrame || a.endFrame != b.endFrame ||
      a.loop != b.loop || a.tracks.size() != b.tracks.size())
    return false;
  return std::equal(a.tracks.begin(), a.tracks.end(), b.tracks.begin(), [](const auto& x, const auto& y) {
    return x.first == y.first && sameKeys(x.second.translation, y.second.translation) &&
           sameKeys(x.second.rotation, y.second.rotation) && sameKeys(x.second.scale, y.second.scale);
  });
}

void validateClip(const Clip& clip, const std::string& where) {
  const std::string label = (where.empty() ? "" : where + ": ") + clipLabel(clip);
  if (!(std::isfinite(clip.fps) && clip.fps > 0.0))
    throw ProjectError(label + ": fps must be positive, got " + formatNumber(clip.fps));
  if (!std::isfinite(clip.startFrame) || !std::isfinite(clip.endFrame))
    throw ProjectError(label + ": start and end frames must be finite");
  if (clip.endFrame < clip.startFrame)
    throw ProjectError(label + ": end frame " + formatNumber(clip.endFrame) + " is before the start frame " +
                       formatNumber(clip.startFrame));
  for (const auto& [name, track] : clip.tracks) {
    const std::string trackWhere = label + ": track '" + name + "'";
    if (name.empty()) throw ProjectError(trackWhere + ": handle name is empty");
    forEachChannel(track, [&](const auto& keys, Channel channel) {
      for (std::size_t i = 0; i < keys.size(); ++i) {
        const std::string keyWhere = trackWhere + ": " + channelName(channel) + " key " + std::to_string(i);
        const auto& k = keys[i];
        checkFrame(k.frame, keyWhere);
        if (i > 0 && !(k.frame > keys[i - 1].frame + kFrameEpsilon))
          throw ProjectError(keyWhere + ": frame " + formatNumber(k.frame) + " is not after the previous key's frame " +
                             formatNumber(keys[i - 1].frame));
        checkedKey(k, keyWhere);
      }
    });
  }
}

// ---- sampling -----------------------------------------------------------------------------

double wrapFrame(const Clip& clip, double frame) {
  if (!std::isfinite(frame)) return clip.startFrame;
  if (!clip.loop || (frame >= clip.startFrame && frame <= clip.endFrame)) return frame;
  const double length = clip.endFrame - clip.startFrame;
  if (!(length > 0.0)) return clip.startFrame;
  double offset = std::fmod(frame - clip.startFrame, length);
  if (offset < 0.0) offset += length;
  return std::min(clip.startFrame + offset, clip.endFrame);
}

Eigen::Vector3f sampleChannel(const std::vector<TranslationKey>& keys, double frame, const Eigen::Vector3f& rest) {
  return sampleVector(keys, frame, rest);
}

Eigen::Quaternionf sampleChannel(const std::vector<RotationKey>& keys, double frame, const Eigen::Quaternionf& rest) {
  return sampleRotation(keys, frame, rest);
}

Eigen::Vector2f sampleChannel(const std::vector<ScaleKey>& keys, double frame, const Eigen::Vector2f& rest) {
  return sampleVector(keys, frame, rest);
}

LocalTransform sampleTrack(const HandleTrack& track, double frame) {
  LocalTransform out;
  out.translation = sampleChannel(track.translation, frame);
  out.rotation = sampleChannel(track.rotation, frame);
  out.scale = sampleChannel(track.scale, frame);
  return out;
}

void sampleClip(const Clip& clip, const Rig& rig, double frame, Pose& out) {
  out.locals.assign(rig.handles.size(), LocalTransform{});
  const double at = wrapFrame(clip, frame);
  for (std::size_t i = 0; i < rig.handles.size(); ++i)
    if (const auto it = clip.tracks.find(rig.handles[i].name); it != clip.tracks.end())
      out.locals[i] = sampleTrack(it->second, at);
}

Pose sampleClip(const Clip& clip, const Rig& rig, double frame) {
  Pose out;
  sampleClip(clip, rig, frame, out);
  return out;
}

Pose sampleClipAtTime(const Clip& clip, const Rig& rig, double seconds) {
  return sampleClip(clip, rig, std::isfinite(seconds) ? clip.startFrame + seconds * clip.fps : clip.startFrame);
}

}  // namespace posemls
