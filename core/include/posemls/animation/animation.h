#pragma once
// Animation clips: keyed local transforms per handle, interpolated into poses.
//
// A clip holds one track per handle, keyed by the handle's NAME (so reordering or adding
// handles in the rig does not break an animation). A track has three channels
// (translation, rotation, scale), each a list of keys sorted by frame. Frames are
// doubles (fractional keys are allowed); two keys closer than kFrameEpsilon are the same
// key. The interpolation stored on a key applies to the segment that starts at it.
//
// Interpolation (see sampleClip):
// - Constant holds the left key's value.
// - Linear lerps vectors and slerps rotations the short way.
// Bezier handles follow each key's KeyHandleType (auto-clamped unless set; see KeyHandleType):
// what follows describes auto-clamped handles.
// - Bezier, for vector channels (per component), is Blender's cubic with "auto-clamped"
//   handles: the tangent at a key is the mean of the slopes to its two neighbours, set
//   flat at a local extremum and at the first and last key, and clamped so that neither
//   handle passes the value of the neighbouring key: a segment never leaves
//   [min(v0, v1), max(v0, v1)]. The handles sit at 1/3 of the segment's frame interval, so
//   the frame axis is linear in the curve parameter (no cubic to solve).
// - Bezier, for rotations, is the cumulative cubic Bezier quaternion curve of Kim, Kim and
//   Shin (1995), q(u) = q0 exp(b1(u) w1) exp(b2(u) w2) exp(b3(u) w3) with the cumulative
//   Bernstein bases b1 = 1 - (1-u)^3, b2 = 3u^2 - 2u^3, b3 = u^3, in the body frame. Its
//   control rotations are auto-clamped like the vector channels: the angular velocity at
//   a key is the mean of the angular velocities (short-way logs over frame intervals) to
//   its neighbours, zero where the direction reverses (their dot product <= 0) and at the
//   ends, its length clamped to 3x the smaller one. The curve hits its keys, stays unit
//   length, is C1 in time at keys, and for two keys with flat ends is exactly
//   slerp(q0, q1, 3u^2 - 2u^3): the slerp path, eased in time just as the vector channels'
//   bezier is.
// Sampled rotations are sign-aligned along a channel (each key is taken in the hemisphere
// of the previous one), so samples are continuous as 4-vectors, not only as rotations.

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <map>
#include <optional>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include "posemls/rig/pose.h"
#include "posemls/rig/rig.h"

namespace posemls {

/// How the segment starting at a key is interpolated.
enum class Interpolation { Constant, Linear, Bezier };

/// "constant", "linear" or "bezier".
const char* interpolationName(Interpolation interpolation);

/// The Interpolation called `name` ("constant", "linear", "bezier"), or nullopt.
std::optional<Interpolation> interpolationFromName(std::string_view name);

/// How a key's Bezier handles are set (they shape the Bezier segments touching the key;
/// see sampleClip). Each handle sits a third of the way to the neighbouring key on the
/// frame axis (non-weighted tangents), so a handle is a slope: value per frame, for a
/// rotation the angular velocity in the key's body frame (radians per frame).
/// - AutoClamped: computed from the neighbours (the default, and what old clips load as).
/// - Aligned: one stored slope on both sides (the curve stays smooth through the key).
/// - Free: stored slopes in and out, independent (a corner).
/// - Vector: each side points straight at the neighbouring key (computed).
enum class KeyHandleType { AutoClamped, Aligned, Free, Vector };

/// "auto_clamped", "aligned", "free" or "vector".
const char* keyHandleTypeName(KeyHandleType type);

/// The KeyHandleType called `name` (as keyHandleTypeName writes it), or nullopt.
std::optional<KeyHandleType> keyHandleTypeFromName(std::string_view name);

/// One of a track's three channels.
enum class Channel { Translation, Rotation, Scale };

/// "translation", "rotation" or "scale".
const char* channelName(Channel channel);

/// A set of channels (all three by default).
struct ChannelSet {
  bool translation = true;
  bool rotation = true;
  bool scale = true;

  /// Whether `channel` is in the set.
  bool contains(Channel channel) const;
  /// The set holding only `channel`.
  static ChannelSet only(Channel channel);
};

/// Keys whose frames differ by at most this are the same key.
inline constexpr double kFrameEpsilon = 1e-6;

/// The frame rates a clip may have (validateClip): glTF keeps times in float seconds, so a
/// rate of 1e300 puts every frame at time 0 and one of 1e-300 at infinity.
inline constexpr double kMinFps = 0.1, kMaxFps = 1000.0;

/// Whether two frames are the same key's (within kFrameEpsilon).
inline bool sameFrame(double a, double b) { return std::abs(a - b) <= kFrameEpsilon; }

/// Index of the key at `frame` (sameFrame) in `keys`, sorted by frame, or -1. O(log n).
/// The one lookup of a key by frame: editing, the dope sheet and the graph editor use it.
template <class K>
std::ptrdiff_t findKey(const std::vector<K>& keys, double frame) {
  const auto it =
      std::lower_bound(keys.begin(), keys.end(), frame - kFrameEpsilon, [](const K& k, double f) { return k.frame < f; });
  return it != keys.end() && sameFrame(it->frame, frame) ? it - keys.begin() : -1;
}

/// The type of a key's slope (handle): the value's type, an angular velocity for rotations.
template <class T>
struct KeySlope {
  using type = T;
};
template <>
struct KeySlope<Eigen::Quaternionf> {
  using type = Eigen::Vector3f;
};

/// A key: a value at a frame, how the segment that starts here is interpolated, and its
/// Bezier handles (slopeIn, slopeOut are used only by Aligned (slopeOut both sides) and Free).
template <class T>
struct Key {
  using Slope = typename KeySlope<T>::type;
  double frame = 0.0;
  T value;
  Interpolation interpolation = Interpolation::Bezier;
  KeyHandleType handles = KeyHandleType::AutoClamped;
  Slope slopeIn = Slope::Zero();
  Slope slopeOut = Slope::Zero();
};

using TranslationKey = Key<Eigen::Vector3f>;  ///< in the rig's rest axes
using RotationKey = Key<Eigen::Quaternionf>;  ///< unit quaternion about the handle's pivot
using ScaleKey = Key<Eigen::Vector2f>;        ///< (along, across); x only for a point

/// The animation of one handle: three channels, each sorted by frame with distinct frames.
struct HandleTrack {
  std::vector<TranslationKey> translation;
  std::vector<RotationKey> rotation;
  std::vector<ScaleKey> scale;

  /// True when no channel has a key.
  bool empty() const;
  /// The number of keys of `channel`.
  std::size_t keyCount(Channel channel) const;
};

/// An animation clip. Frames are in clip frames; a time in seconds is
/// startFrame + seconds * fps.
struct Clip {
  std::string name;
  double fps = 30.0;                          ///< frames per second, > 0
  double startFrame = 0.0;                    ///< the first frame of the playback range
  double endFrame = 60.0;                     ///< the last frame of the playback range, >= startFrame
  bool loop = false;                          ///< frames outside [startFrame, endFrame] wrap into it when sampled
  std::map<std::string, HandleTrack> tracks;  ///< by handle name

  /// Length of the playback range in seconds: (endFrame - startFrame) / fps.
  double duration() const { return (endFrame - startFrame) / fps; }
};

/// Names one key: the handle's track, the channel and the key's frame (matched within
/// kFrameEpsilon). Stays valid across edits of other keys, unlike an index.
struct KeyId {
  std::string handle;
  Channel channel = Channel::Translation;
  double frame = 0.0;

  friend bool operator==(const KeyId&, const KeyId&) = default;
};

/// Whether two ids name the same key: the same handle and channel, sameFrame.
inline bool sameKey(const KeyId& a, const KeyId& b) {
  return a.channel == b.channel && a.handle == b.handle && sameFrame(a.frame, b.frame);
}

/// Keys copied out of a clip, with their original frames, by handle name.
struct KeyClipboard {
  std::map<std::string, HandleTrack> tracks;

  /// True when nothing was copied.
  bool empty() const;
  /// The earliest copied frame (0 when empty): paste with offset `target - firstFrame()`
  /// to land the first key on `target`.
  double firstFrame() const;
};

// ---------------------------------------------------------------------------------------
// Editing. Every edit keeps each channel sorted with distinct frames. Edits that name a
// frame or value check it: a non-finite frame or value, a zero-length quaternion or a
// non-positive scale throws ProjectError naming the clip, the track and the channel.
// Rotation values are normalised.

/// Inserts `key` into the channel of `handle`'s track (creating the track), replacing a
/// key at the same frame (within kFrameEpsilon). Throws ProjectError on a bad frame or value.
void insertKey(Clip& clip, const std::string& handle, const TranslationKey& key);
/// \copydoc insertKey(Clip&, const std::string&, const TranslationKey&)
void insertKey(Clip& clip, const std::string& handle, const RotationKey& key);
/// \copydoc insertKey(Clip&, const std::string&, const TranslationKey&)
void insertKey(Clip& clip, const std::string& handle, const ScaleKey& key);

/// Keys the given handles' channels at `frame` from `pose` (a Pose of `rig`); `handles`
/// empty keys every handle of the rig. Throws RigError naming a handle the rig lacks,
/// SolveError if the pose does not have one transform per handle, ProjectError on a
/// non-finite frame or value.
void insertPoseKeys(Clip& clip, const Rig& rig, const Pose& pose, double frame, const std::vector<std::string>& handles = {},
                    ChannelSet channels = {}, Interpolation interpolation = Interpolation::Bezier);

/// Every key of the clip, by track name, channel, then frame.
std::vector<KeyId> allKeys(const Clip& clip);

/// The keys with from <= frame <= to (within kFrameEpsilon), in allKeys order.
std::vector<KeyId> keysInRange(const Clip& clip, double from, double to);

/// Whether `key` names an existing key.
bool hasKey(const Clip& clip, const KeyId& key);

/// Deletes the named keys (ids naming no key are skipped); tracks left without keys are
/// removed. Returns the number of keys deleted.
std::size_t deleteKeys(Clip& clip, const std::vector<KeyId>& keys);

/// Moves one key to `toFrame`, keeping its value and interpolation; a key already at
/// `toFrame` is replaced. Returns the key's new id. Throws ProjectError if `key` names no
/// key or `toFrame` is not finite.
KeyId moveKey(Clip& clip, const KeyId& key, double toFrame);

/// Moves the named keys together by `offset` frames (as one drag): a moved key landing on
/// a key that is not moved replaces it. Ids naming no key are skipped. Returns the new ids
/// of the moved keys. Throws ProjectError if `offset` is not finite.
std::vector<KeyId> moveKeys(Clip& clip, const std::vector<KeyId>& keys, double offset);

/// Scales every key frame and the end frame about the start frame by `factor` (> 0):
/// frame' = start + (frame - start) * factor. Keys that land within kFrameEpsilon of each
/// other merge (the later one wins). Throws ProjectError unless factor is finite and > 0.
void retimeClip(Clip& clip, double factor);

/// Sets the clip's frame rate. With `keepTimes`, the keys and the end frame are retimed by
/// fps / old fps about the start frame so every key keeps its time in seconds; without,
/// frames are unchanged (the clip plays faster or slower). Throws ProjectError unless fps
/// is finite and > 0.
void setClipFps(Clip& clip, double fps, bool keepTimes = true);

/// Sets the interpolation of the named keys (ids naming no key are skipped). Returns the
/// number of keys changed.
std::size_t setInterpolation(Clip& clip, const std::vector<KeyId>& keys, Interpolation interpolation);

/// Sets the handle type of the named keys (ids naming no key are skipped). Aligned and Free
/// start from the slopes the key has now (keySlopes; Aligned from their mean), so the curve
/// only changes where the type says it must. Returns the number of keys changed.
std::size_t setHandleType(Clip& clip, const std::vector<KeyId>& keys, KeyHandleType type);

/// Sets the slopes of one key's handles (translation and rotation: 3 components, rotation in
/// radians per frame in the key's body frame; scale: 2). As in Blender, a dragged handle
/// stops being computed: AutoClamped becomes Aligned and Vector becomes Free; an Aligned
/// key takes `out` on both sides. Throws ProjectError if `key` names no key of that
/// channel's size or a slope is not finite.
void setKeySlopes(Clip& clip, const KeyId& key, const Eigen::Vector3f& in, const Eigen::Vector3f& out);
/// \copydoc setKeySlopes(Clip&, const KeyId&, const Eigen::Vector3f&, const Eigen::Vector3f&)
void setKeySlopes(Clip& clip, const KeyId& key, const Eigen::Vector2f& in, const Eigen::Vector2f& out);

/// Copies the named keys (ids naming no key are skipped).
KeyClipboard copyKeys(const Clip& clip, const std::vector<KeyId>& keys);

/// Inserts the clipboard's keys at their frames + `frameOffset`, replacing keys at those
/// frames; tracks are matched by name (created when missing). Throws ProjectError if
/// `frameOffset` is not finite.
void pasteKeys(Clip& clip, const KeyClipboard& clipboard, double frameOffset);

/// The nearest key frame after `frame` (by more than kFrameEpsilon) in any channel of the
/// tracks named in `handles` (every track when empty; names without a track are skipped),
/// or nullopt when there is none. A non-finite `frame` gives nullopt.
std::optional<double> nextKeyFrame(const Clip& clip, double frame, const std::vector<std::string>& handles = {});

/// The nearest key frame before `frame` (by more than kFrameEpsilon), as nextKeyFrame.
std::optional<double> previousKeyFrame(const Clip& clip, double frame, const std::vector<std::string>& handles = {});

/// Whether two clips are exactly the same: name, fps, range, loop and every track's keys
/// (frames, values bit for bit, quaternion coefficients without sign folding, interpolation).
bool clipsEqual(const Clip& a, const Clip& b);

/// Throws ProjectError, whose message starts with `where` (e.g. "project 'a.posemls'")
/// then "clip 'NAME'", unless fps is finite and > 0, start and end are finite with
/// end >= start, and every key has a finite frame, channels are sorted with distinct
/// frames, values are finite, rotations have non-zero length and scales are positive.
void validateClip(const Clip& clip, const std::string& where);

// ---------------------------------------------------------------------------------------
// Sampling. Deterministic; allocates nothing but the output pose.

/// The frame at which `frame` samples the clip: unchanged unless the clip loops, when a
/// frame outside [startFrame, endFrame] wraps into it (a clip with end == start always
/// gives start). A non-finite frame gives startFrame.
double wrapFrame(const Clip& clip, double frame);

/// The value of one channel at `frame` (no wrapping): `rest` without keys; the first key's
/// value before the first key and the last key's after the last; exactly a key's value at
/// its frame (rotations: up to sign, see the file comment).
Eigen::Vector3f sampleChannel(const std::vector<TranslationKey>& keys, double frame,
                              const Eigen::Vector3f& rest = Eigen::Vector3f::Zero());
/// \copydoc sampleChannel(const std::vector<TranslationKey>&, double, const Eigen::Vector3f&)
Eigen::Quaternionf sampleChannel(const std::vector<RotationKey>& keys, double frame,
                                 const Eigen::Quaternionf& rest = Eigen::Quaternionf::Identity());
/// \copydoc sampleChannel(const std::vector<TranslationKey>&, double, const Eigen::Vector3f&)
Eigen::Vector2f sampleChannel(const std::vector<ScaleKey>& keys, double frame,
                              const Eigen::Vector2f& rest = Eigen::Vector2f::Ones());

/// The slopes (in, out) that sampling uses at key `j` of a channel, whatever its handle
/// type: value per frame; for rotations the body-frame angular velocity in radians per
/// frame. Precondition: j < keys.size().
std::pair<Eigen::Vector3f, Eigen::Vector3f> keySlopes(const std::vector<TranslationKey>& keys, std::size_t j);
/// \copydoc keySlopes(const std::vector<TranslationKey>&, std::size_t)
std::pair<Eigen::Vector3f, Eigen::Vector3f> keySlopes(const std::vector<RotationKey>& keys, std::size_t j);
/// \copydoc keySlopes(const std::vector<TranslationKey>&, std::size_t)
std::pair<Eigen::Vector2f, Eigen::Vector2f> keySlopes(const std::vector<ScaleKey>& keys, std::size_t j);

/// A track's local transform at `frame` (no wrapping); channels without keys stay at rest.
LocalTransform sampleTrack(const HandleTrack& track, double frame);

/// The clip's pose of `rig` at `frame` (after wrapFrame): one LocalTransform per handle in
/// rig order; handles without a track stay at rest; tracks naming no handle of the rig are
/// ignored.
Pose sampleClip(const Clip& clip, const Rig& rig, double frame);

/// As sampleClip, writing into `out` (resized to the rig; no allocation once sized).
void sampleClip(const Clip& clip, const Rig& rig, double frame, Pose& out);

/// The pose `seconds` into the clip: sampleClip at startFrame + seconds * fps (a non-finite
/// time gives the start frame).
Pose sampleClipAtTime(const Clip& clip, const Rig& rig, double seconds);

}  // namespace posemls
