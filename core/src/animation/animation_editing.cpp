// Key editing: inserting, deleting, moving and retiming keys, interpolation, copy and
// paste, next/previous key, and comparing and validating clips.

#include "posemls/animation/animation.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <type_traits>

#include "animation/track_channels.h"
#include "posemls/base/errors.h"

namespace posemls {

using detail::forEachChannel;
using detail::withChannel;

namespace {

std::string formatNumber(double v) {
  char buffer[32];
  std::snprintf(buffer, sizeof buffer, "%g", v);
  return buffer;
}

std::string clipLabel(const Clip& clip) { return "clip '" + clip.name + "'"; }

std::string trackLabel(const Clip& clip, const std::string& handle) { return clipLabel(clip) + ": track '" + handle + "'"; }

/// Inserts `key` keeping `keys` sorted, replacing a key within kFrameEpsilon.
template <class K>
void insertSorted(std::vector<K>& keys, const K& key) {
  if (const std::ptrdiff_t at = findKey(keys, key.frame); at >= 0) {
    keys[at] = key;
    return;
  }
  const auto it = std::upper_bound(keys.begin(), keys.end(), key.frame, [](double f, const K& k) { return f < k.frame; });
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

template <class K>
void checkSlopes(const K& key, const std::string& label) {
  if (!key.slopeIn.allFinite() || !key.slopeOut.allFinite()) throw ProjectError(label + ": slope is not finite (NaN or Inf)");
}

TranslationKey checkedKey(TranslationKey key, const std::string& label) {
  checkFrame(key.frame, label);
  checkSlopes(key, label);
  checkVector(key.value, label);
  return key;
}

RotationKey checkedKey(RotationKey key, const std::string& label) {
  checkFrame(key.frame, label);
  checkSlopes(key, label);
  key.value = unitRotation(key.value, label);
  return key;
}

ScaleKey checkedKey(ScaleKey key, const std::string& label) {
  checkFrame(key.frame, label);
  checkSlopes(key, label);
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

}  // namespace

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
      if (index < 0) throw RigError("handle '" + name + "': not in the rig" + (rig.name.empty() ? "" : " '" + rig.name + "'"));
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
  if (!(fps >= kMinFps && fps <= kMaxFps))
    throw ProjectError(clipLabel(clip) + ": fps must be from " + formatNumber(kMinFps) + " to " + formatNumber(kMaxFps) + ", got " +
                       formatNumber(fps));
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

std::size_t setHandleType(Clip& clip, const std::vector<KeyId>& keys, KeyHandleType type) {
  std::size_t changed = 0;
  for (const KeyId& id : keys) {
    const auto it = clip.tracks.find(id.handle);
    if (it == clip.tracks.end()) continue;
    withChannel(it->second, id.channel, [&](auto& channel) {
      const std::ptrdiff_t at = findKey(channel, id.frame);
      if (at < 0) return;
      auto& key = channel[static_cast<std::size_t>(at)];
      const auto [in, out] = keySlopes(channel, static_cast<std::size_t>(at));
      key.slopeIn = in;
      key.slopeOut = out;
      if (type == KeyHandleType::Aligned) key.slopeIn = key.slopeOut = (in + out) / 2.0f;
      key.handles = type;
      ++changed;
    });
  }
  return changed;
}

namespace {

template <class S>
void setSlopes(Clip& clip, const KeyId& id, const S& in, const S& out) {
  const std::string label = trackLabel(clip, id.handle) + ": " + channelName(id.channel) + " key";
  if (!hasKey(clip, id)) throw ProjectError(label + ": no key at frame " + formatNumber(id.frame));
  if (!in.allFinite() || !out.allFinite()) throw ProjectError(label + ": slope is not finite (NaN or Inf)");
  withChannel(clip.tracks.at(id.handle), id.channel, [&](auto& channel) {
    auto& key = channel[static_cast<std::size_t>(findKey(channel, id.frame))];
    if constexpr (std::is_same_v<typename std::decay_t<decltype(key)>::Slope, S>) {
      if (key.handles == KeyHandleType::AutoClamped) key.handles = KeyHandleType::Aligned;
      if (key.handles == KeyHandleType::Vector) key.handles = KeyHandleType::Free;
      key.slopeIn = key.handles == KeyHandleType::Aligned ? out : in;
      key.slopeOut = out;
    } else {
      throw ProjectError(label + ": slopes of the wrong size for the channel");
    }
  });
}

}  // namespace

void setKeySlopes(Clip& clip, const KeyId& key, const Eigen::Vector3f& in, const Eigen::Vector3f& out) {
  setSlopes(clip, key, in, out);
}

void setKeySlopes(Clip& clip, const KeyId& key, const Eigen::Vector2f& in, const Eigen::Vector2f& out) {
  setSlopes(clip, key, in, out);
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
    return x.frame == y.frame && x.interpolation == y.interpolation && x.value == y.value && x.handles == y.handles &&
           x.slopeIn == y.slopeIn && x.slopeOut == y.slopeOut;
  });
}

bool sameKeys(const std::vector<RotationKey>& a, const std::vector<RotationKey>& b) {
  return std::equal(a.begin(), a.end(), b.begin(), b.end(), [](const RotationKey& x, const RotationKey& y) {
    return x.frame == y.frame && x.interpolation == y.interpolation && x.value.coeffs() == y.value.coeffs() &&
           x.handles == y.handles && x.slopeIn == y.slopeIn && x.slopeOut == y.slopeOut;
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
  if (a.name != b.name || a.fps != b.fps || a.startFrame != b.startFrame || a.endFrame != b.endFrame || a.loop != b.loop ||
      a.tracks.size() != b.tracks.size())
    return false;
  return std::equal(a.tracks.begin(), a.tracks.end(), b.tracks.begin(), [](const auto& x, const auto& y) {
    return x.first == y.first && sameKeys(x.second.translation, y.second.translation) &&
           sameKeys(x.second.rotation, y.second.rotation) && sameKeys(x.second.scale, y.second.scale);
  });
}

void validateClip(const Clip& clip, const std::string& where) {
  const std::string label = (where.empty() ? "" : where + ": ") + clipLabel(clip);
  if (!(clip.fps >= kMinFps && clip.fps <= kMaxFps))
    throw ProjectError(label + ": fps must be from " + formatNumber(kMinFps) + " to " + formatNumber(kMaxFps) + ", got " +
                       formatNumber(clip.fps));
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

}  // namespace posemls
