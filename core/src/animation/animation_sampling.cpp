// Sampling clips: vector channels (linear, auto-clamped Bezier), the rotation spline,
// tracks, whole clips and frame wrapping.

#include "posemls/animation/animation.h"

#include <algorithm>
#include <cmath>

namespace posemls {

namespace {

using Quatd = Eigen::Quaterniond;
using Vec3d = Eigen::Vector3d;

// ---- vector channels -------------------------------------------------------------------

/// Index i of the segment [keys[i], keys[i+1]) holding `frame`.
/// Precondition: keys.front().frame < frame < keys.back().frame.
template <class K>
std::size_t segmentOf(const std::vector<K>& keys, double frame) {
  const auto it = std::upper_bound(keys.begin(), keys.end(), frame, [](double f, const K& k) { return f < k.frame; });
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

/// The slopes (in, out) of component c at key j, by the key's handle type.
template <class V>
std::pair<double, double> componentSlopes(const std::vector<Key<V>>& keys, std::size_t j, int c) {
  const Key<V>& k = keys[j];
  switch (k.handles) {
    case KeyHandleType::Aligned: return {k.slopeOut[c], k.slopeOut[c]};
    case KeyHandleType::Free: return {k.slopeIn[c], k.slopeOut[c]};
    case KeyHandleType::Vector: {
      const bool hasBefore = j > 0;
      const bool hasAfter = j + 1 < keys.size();
      double in = hasBefore ? (k.value[c] - keys[j - 1].value[c]) / (k.frame - keys[j - 1].frame) : 0.0;
      double out = hasAfter ? (keys[j + 1].value[c] - k.value[c]) / (keys[j + 1].frame - k.frame) : 0.0;
      if (!hasBefore) in = out;
      if (!hasAfter) out = in;
      return {in, out};
    }
    case KeyHandleType::AutoClamped: break;
  }
  const double slope = autoClampedSlope(keys, j, c);
  return {slope, slope};
}

template <class V>
std::pair<V, V> vectorSlopes(const std::vector<Key<V>>& keys, std::size_t j) {
  V in, out;
  for (int c = 0; c < in.size(); ++c) {
    const auto [a, b] = componentSlopes(keys, j, c);
    in[c] = static_cast<float>(a);
    out[c] = static_cast<float>(b);
  }
  return {in, out};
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
  // Auto-clamped handles on both ends keep the segment within its keys' values.
  const bool clamped = k0.handles == KeyHandleType::AutoClamped && k1.handles == KeyHandleType::AutoClamped;
  V out;
  for (int c = 0; c < out.size(); ++c) {
    const double p0 = k0.value[c];
    const double p3 = k1.value[c];
    double value;
    if (k0.interpolation == Interpolation::Linear) {
      value = (1.0 - u) * p0 + u * p3;
    } else {
      // Handles at 1/3 of the interval on both sides: x(u) is linear, so u is the frame fraction.
      const double p1 = p0 + componentSlopes(keys, i, c).second * h / 3.0;
      const double p2 = p3 - componentSlopes(keys, i + 1, c).first * h / 3.0;
      const double s = 1.0 - u;
      value = s * s * s * p0 + 3.0 * s * s * u * p1 + 3.0 * s * u * u * p2 + u * u * u * p3;
      if (!clamped) {
        out[c] = static_cast<float>(value);
        continue;
      }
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
  const Vec3d before = logShort(toDouble(keys[j - 1].value).conjugate() * q) / (keys[j].frame - keys[j - 1].frame);
  const Vec3d after = logShort(q.conjugate() * toDouble(keys[j + 1].value)) / (keys[j + 1].frame - keys[j].frame);
  if (!(before.dot(after) > 0.0)) return Vec3d::Zero();  // the motion reverses or turns aside
  Vec3d mean = 0.5 * (before + after);
  const double limit = 3.0 * std::min(before.norm(), after.norm());
  if (const double n = mean.norm(); n > limit) mean *= limit / n;
  return mean;
}

/// The angular velocities (in, out; radians per frame, body frame) at key j, by its handle type.
std::pair<Vec3d, Vec3d> rotationSlopes(const std::vector<RotationKey>& keys, std::size_t j) {
  const RotationKey& k = keys[j];
  switch (k.handles) {
    case KeyHandleType::Aligned: return {k.slopeOut.cast<double>(), k.slopeOut.cast<double>()};
    case KeyHandleType::Free: return {k.slopeIn.cast<double>(), k.slopeOut.cast<double>()};
    case KeyHandleType::Vector: {
      const Quatd q = toDouble(k.value);
      const bool hasBefore = j > 0;
      const bool hasAfter = j + 1 < keys.size();
      Vec3d in = hasBefore ? Vec3d(logShort(toDouble(keys[j - 1].value).conjugate() * q) / (k.frame - keys[j - 1].frame))
                           : Vec3d::Zero();
      Vec3d out =
          hasAfter ? Vec3d(logShort(q.conjugate() * toDouble(keys[j + 1].value)) / (keys[j + 1].frame - k.frame)) : Vec3d::Zero();
      if (!hasBefore) in = out;
      if (!hasAfter) out = in;
      return {in, out};
    }
    case KeyHandleType::AutoClamped: break;
  }
  const Vec3d velocity = autoClampedVelocity(keys, j);
  return {velocity, velocity};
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
  const Vec3d w1 = rotationSlopes(keys, i).second * (h / 3.0);
  const Vec3d w3 = rotationSlopes(keys, i + 1).first * (h / 3.0);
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

std::pair<Eigen::Vector3f, Eigen::Vector3f> keySlopes(const std::vector<TranslationKey>& keys, std::size_t j) {
  return vectorSlopes(keys, j);
}

std::pair<Eigen::Vector3f, Eigen::Vector3f> keySlopes(const std::vector<RotationKey>& keys, std::size_t j) {
  const auto [in, out] = rotationSlopes(keys, j);
  return {in.cast<float>(), out.cast<float>()};
}

std::pair<Eigen::Vector2f, Eigen::Vector2f> keySlopes(const std::vector<ScaleKey>& keys, std::size_t j) {
  return vectorSlopes(keys, j);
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
