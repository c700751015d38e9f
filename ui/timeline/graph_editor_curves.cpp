#include "timeline/graph_editor_curves.h"

#include <Eigen/Geometry>
#include <Eigen/LU>
#include <algorithm>
#include <cmath>
#include <limits>
#include <tuple>

namespace posemls::ui {

namespace {

constexpr int kSamplesPerSegment = 24;

/// The frames the curves are sampled at: each segment's start, kSamplesPerSegment steps,
/// just before its end (so a constant segment's jump is drawn upright), and the last key.
template <class K>
std::vector<double> sampleFrames(const std::vector<K>& keys, std::vector<std::size_t>& keySample) {
  std::vector<double> frames;
  keySample.clear();
  for (std::size_t i = 0; i + 1 < keys.size(); ++i) {
    const double f0 = keys[i].frame;
    const double h = keys[i + 1].frame - f0;
    keySample.push_back(frames.size());
    for (int s = 0; s < kSamplesPerSegment; ++s) frames.push_back(f0 + h * s / kSamplesPerSegment);
    frames.push_back(keys[i + 1].frame - h * 1e-7);
  }
  if (!keys.empty()) {
    keySample.push_back(frames.size());
    frames.push_back(keys.back().frame);
  }
  return frames;
}

/// Handle spans: a third of the neighbouring interval (the end keys borrow the other side's).
template <class K>
std::pair<double, double> spans(const std::vector<K>& keys, std::size_t j) {
  const double in = j > 0 ? (keys[j].frame - keys[j - 1].frame) / 3.0 : -1.0;
  const double out = j + 1 < keys.size() ? (keys[j + 1].frame - keys[j].frame) / 3.0 : -1.0;
  const double fallback = 3.0;
  return {in > 0 ? in : (out > 0 ? out : fallback), out > 0 ? out : (in > 0 ? in : fallback)};
}

template <class K>
GraphKey baseKey(const std::string& handle, Channel channel, const std::vector<K>& keys, std::size_t j) {
  GraphKey key;
  key.id = {handle, channel, keys[j].frame};
  key.frame = keys[j].frame;
  std::tie(key.spanIn, key.spanOut) = spans(keys, j);
  key.handles = keys[j].handles;
  key.interpolation = keys[j].interpolation;
  return key;
}

template <class K>
void addVectorCurves(std::vector<GraphCurve>& out, const std::string& handle, Channel channel, const std::vector<K>& keys) {
  std::vector<std::size_t> keySample;
  const std::vector<double> frames = sampleFrames(keys, keySample);
  const int size = static_cast<int>(keys.front().value.size());
  for (int c = 0; c < size; ++c) {
    GraphCurve curve{handle, channel, c, {}, {}};
    for (double f : frames) curve.samples.emplace_back(f, sampleChannel(keys, f)[c]);
    for (std::size_t j = 0; j < keys.size(); ++j) {
      GraphKey key = baseKey(handle, channel, keys, j);
      key.value = keys[j].value[c];
      const auto [slopeIn, slopeOut] = keySlopes(keys, j);
      key.slopeIn = slopeIn[c];
      key.slopeOut = slopeOut[c];
      curve.keys.push_back(key);
    }
    out.push_back(std::move(curve));
  }
}

Eigen::Quaterniond expRotation(const Eigen::Vector3d& r) {
  const double angle = r.norm();
  return angle == 0.0 ? Eigen::Quaterniond::Identity() : Eigen::Quaterniond(Eigen::AngleAxisd(angle, r / angle));
}

/// d(angles)/d(body rotation vector) at q, whose angles are `angles`: degrees per radian.
Eigen::Matrix3d angleJacobian(const Eigen::Quaterniond& q, const Eigen::Vector3d& angles, RotationOrder order) {
  constexpr double e = 1e-6;
  Eigen::Matrix3d j;
  for (int k = 0; k < 3; ++k)
    j.col(k) = (anglesFromRotation(q * expRotation(Eigen::Vector3d::Unit(k) * e), order, angles) - angles) / e;
  return j;
}

void addRotationCurves(std::vector<GraphCurve>& out, const std::string& handle, const std::vector<RotationKey>& keys,
                       RotationOrder order) {
  std::vector<std::size_t> keySample;
  const std::vector<double> frames = sampleFrames(keys, keySample);
  std::vector<Eigen::Vector3d> angles;
  Eigen::Vector3d near = Eigen::Vector3d::Zero();
  for (double f : frames) {
    near = anglesFromRotation(sampleChannel(keys, f).cast<double>(), order, near);
    angles.push_back(near);
  }
  for (int c = 0; c < 3; ++c) {
    GraphCurve curve{handle, Channel::Rotation, c, {}, {}};
    for (std::size_t s = 0; s < frames.size(); ++s) curve.samples.emplace_back(frames[s], angles[s][c]);
    out.push_back(std::move(curve));
  }
  for (std::size_t j = 0; j < keys.size(); ++j) {
    const Eigen::Vector3d& a = angles[keySample[j]];
    const Eigen::Matrix3d jacobian = angleJacobian(keys[j].value.cast<double>(), a, order);
    const auto [in, out3] = keySlopes(keys, j);
    const Eigen::Vector3d slopeIn = jacobian * in.cast<double>();
    const Eigen::Vector3d slopeOut = jacobian * out3.cast<double>();
    for (int c = 0; c < 3; ++c) {
      GraphKey key = baseKey(handle, Channel::Rotation, keys, j);
      key.value = a[c];
      key.slopeIn = slopeIn[c];
      key.slopeOut = slopeOut[c];
      out[out.size() - 3 + static_cast<std::size_t>(c)].keys.push_back(key);
    }
  }
}

const RotationKey* rotationKey(const Clip& clip, const KeyId& id) {
  const auto it = clip.tracks.find(id.handle);
  if (it == clip.tracks.end()) return nullptr;
  const std::ptrdiff_t at = findKey(it->second.rotation, id.frame);
  return at >= 0 ? &it->second.rotation[std::size_t(at)] : nullptr;
}

/// The three angles of a rotation key as the curves show them.
std::optional<Eigen::Vector3d> keyAngles(const std::vector<GraphCurve>& curves, const KeyId& id) {
  Eigen::Vector3d a;
  int found = 0;
  for (const GraphCurve& curve : curves)
    if (curve.handle == id.handle && curve.channel == Channel::Rotation)
      for (const GraphKey& key : curve.keys)
        if (sameFrame(key.frame, id.frame)) {
          a[curve.component] = key.value;
          ++found;
        }
  return found == 3 ? std::optional(a) : std::nullopt;
}

/// Calls f(keys, index) with the key `id` names in its (non-rotation) channel.
template <class F>
void withVectorKey(Clip& clip, const KeyId& id, F&& f) {
  HandleTrack& track = clip.tracks.at(id.handle);
  const auto visit = [&](auto& keys) {
    if (const std::ptrdiff_t at = findKey(keys, id.frame); at >= 0) f(keys, std::size_t(at));
  };
  if (id.channel == Channel::Translation) visit(track.translation);
  if (id.channel == Channel::Scale) visit(track.scale);
}

/// The slopes (in, out) after setting component c of one side to `slope`: both sides unless
/// the key's handles are (or become) free.
template <class S>
void setSide(S& in, S& out, KeyHandleType type, int c, int side, double slope) {
  const bool broken = type == KeyHandleType::Free || type == KeyHandleType::Vector;
  if (!broken || side < 0) in[c] = static_cast<typename S::Scalar>(slope);
  if (!broken || side > 0) out[c] = static_cast<typename S::Scalar>(slope);
}

}  // namespace

Eigen::Vector2d GraphKey::handlePoint(int side) const {
  return side < 0 ? Eigen::Vector2d(frame - spanIn, value - slopeIn * spanIn)
                  : Eigen::Vector2d(frame + spanOut, value + slopeOut * spanOut);
}

std::string GraphCurve::label() const {
  static const char* const xyz[] = {"X", "Y", "Z"};
  static const char* const scale[] = {"along", "across"};
  switch (channel) {
    case Channel::Translation: return handle + ": location " + xyz[component];
    case Channel::Rotation: return handle + ": rotation " + xyz[component] + " (deg)";
    case Channel::Scale: break;
  }
  return handle + ": scale " + scale[component];
}

bool GraphPoint::on(const GraphCurve& curve) const {
  return curve.handle == key.handle && curve.channel == key.channel && curve.component == component;
}

bool GraphChannels::contains(Channel channel) const {
  return channel == Channel::Translation ? location : channel == Channel::Rotation ? rotation : scale;
}

std::vector<GraphCurve> buildGraphCurves(const Clip& clip, const std::vector<std::string>& handles, RotationOrder order,
                                         GraphChannels channels) {
  std::vector<GraphCurve> out;
  for (const auto& [name, track] : clip.tracks) {
    if (!handles.empty() && std::find(handles.begin(), handles.end(), name) == handles.end()) continue;
    if (channels.location && !track.translation.empty()) addVectorCurves(out, name, Channel::Translation, track.translation);
    if (channels.rotation && !track.rotation.empty()) addRotationCurves(out, name, track.rotation, order);
    if (channels.scale && !track.scale.empty()) addVectorCurves(out, name, Channel::Scale, track.scale);
  }
  return out;
}

std::optional<std::pair<std::size_t, std::size_t>> findGraphKey(const std::vector<GraphCurve>& curves, const GraphPoint& point) {
  for (std::size_t c = 0; c < curves.size(); ++c) {
    if (!point.on(curves[c])) continue;
    for (std::size_t k = 0; k < curves[c].keys.size(); ++k)
      if (sameFrame(curves[c].keys[k].frame, point.key.frame)) return std::pair(c, k);
  }
  return std::nullopt;
}

Clip withKeysMoved(const Clip& clip, const std::vector<GraphCurve>& curves, const std::vector<GraphPoint>& keys,
                   double frameOffset, double valueOffset, RotationOrder order) {
  Clip out = clip;
  std::vector<KeyId> moved;
  for (const GraphPoint& point : keys) {
    if (point.side != 0 || !hasKey(out, point.key)) continue;
    if (std::find(moved.begin(), moved.end(), point.key) == moved.end()) moved.push_back(point.key);
  }
  if (valueOffset != 0.0) {
    for (const KeyId& id : moved) {
      std::vector<int> components;
      for (const GraphPoint& point : keys)
        if (point.side == 0 && point.key == id) components.push_back(point.component);
      if (id.channel == Channel::Rotation) {
        const RotationKey* key = rotationKey(out, id);
        std::optional<Eigen::Vector3d> angles = keyAngles(curves, id);
        if (!key || !angles) continue;
        for (int c : components) (*angles)[c] += valueOffset;
        RotationKey edited = *key;
        edited.value = rotationFromAngles(*angles, order).cast<float>();
        insertKey(out, id.handle, edited);
        continue;
      }
      withVectorKey(out, id, [&](auto& channel, std::size_t j) {
        auto edited = channel[j];
        for (int c : components) {
          const double v = edited.value[c] + valueOffset;
          // A scale stays positive however far it is dragged.
          edited.value[c] = static_cast<float>(id.channel == Channel::Scale ? std::max(v, 1e-4) : v);
        }
        insertKey(out, id.handle, edited);
      });
    }
  }
  if (frameOffset != 0.0) moveKeys(out, moved, frameOffset);
  return out;
}

std::optional<Clip> withHandleSlope(const Clip& clip, const std::vector<GraphCurve>& curves, const GraphPoint& handle,
                                    double slope, RotationOrder order) {
  const auto where = findGraphKey(curves, handle);
  if (!where || handle.side == 0 || !std::isfinite(slope) || !hasKey(clip, handle.key)) return std::nullopt;
  Clip out = clip;
  const int c = handle.component;
  if (handle.key.channel == Channel::Rotation) {
    const RotationKey* key = rotationKey(out, handle.key);
    const std::optional<Eigen::Vector3d> angles = keyAngles(curves, handle.key);
    if (!key || !angles) return std::nullopt;
    const Eigen::Matrix3d jacobian = angleJacobian(key->value.cast<double>(), *angles, order);
    const Eigen::FullPivLU<Eigen::Matrix3d> lu(jacobian);
    if (!(lu.rcond() > 1e-4)) return std::nullopt;  // gimbal lock: the angles cannot all move
    const auto& keys = out.tracks.at(handle.key.handle).rotation;
    const std::size_t j = static_cast<std::size_t>(key - keys.data());
    const auto [in, outSlope] = keySlopes(keys, j);
    Eigen::Vector3d angleIn = jacobian * in.cast<double>();
    Eigen::Vector3d angleOut = jacobian * outSlope.cast<double>();
    setSide(angleIn, angleOut, key->handles, c, handle.side, slope);
    setKeySlopes(out, handle.key, Eigen::Vector3f(lu.solve(angleIn).cast<float>()),
                 Eigen::Vector3f(lu.solve(angleOut).cast<float>()));
    return out;
  }
  withVectorKey(out, handle.key, [&](auto& channel, std::size_t j) {
    auto [in, outSlope] = keySlopes(channel, j);
    setSide(in, outSlope, channel[j].handles, c, handle.side, slope);
    setKeySlopes(out, handle.key, in, outSlope);
  });
  return out;
}

std::optional<std::pair<Eigen::Vector2d, Eigen::Vector2d>> graphBounds(const std::vector<GraphCurve>& curves,
                                                                       const std::vector<GraphPoint>& only) {
  constexpr double inf = std::numeric_limits<double>::infinity();
  Eigen::Vector2d lo(inf, inf), hi(-inf, -inf);
  const auto add = [&](const Eigen::Vector2d& p) {
    lo = lo.cwiseMin(p);
    hi = hi.cwiseMax(p);
  };
  for (const GraphCurve& curve : curves) {
    if (only.empty()) {
      for (const Eigen::Vector2d& p : curve.samples) add(p);
      continue;
    }
    for (const GraphKey& key : curve.keys)
      for (const GraphPoint& point : only)
        if (point.on(curve) && sameFrame(point.key.frame, key.frame)) {
          add(Eigen::Vector2d(key.frame, key.value));
          add(key.handlePoint(-1));
          add(key.handlePoint(+1));
        }
  }
  if (!(lo.x() <= hi.x())) return std::nullopt;
  return std::pair(lo, hi);
}

}  // namespace posemls::ui
