// Key handle types (auto-clamped, aligned, free, vector): sampling honours each, editing
// them keeps the curve where it should, and clip JSON round-trips them (old clips load as
// auto-clamped).

#include <gtest/gtest.h>

#include <cmath>

#include "animation/animation_json.h"
#include "posemls/animation/animation.h"
#include "posemls/base/errors.h"
#include "test_handles.h"

namespace posemls {
namespace {

using Eigen::Quaternionf;
using Eigen::Vector2f;
using Eigen::Vector3f;

std::vector<TranslationKey> line(std::initializer_list<std::pair<double, float>> points, KeyHandleType type) {
  std::vector<TranslationKey> keys;
  for (const auto& [frame, v] : points) {
    TranslationKey k{frame, Vector3f(v, 2 * v, -v)};
    k.handles = type;
    keys.push_back(k);
  }
  return keys;
}

/// The one-sided derivative of component 0 at `frame` (side -1: from the left).
double slopeAt(const std::vector<TranslationKey>& keys, double frame, int side) {
  const double e = 1e-3;
  const double a = sampleChannel(keys, frame)[0];
  const double b = sampleChannel(keys, frame + side * e)[0];
  return (b - a) / (side * e);
}

TEST(KeyHandles, NamesRoundTrip) {
  for (KeyHandleType type : {KeyHandleType::AutoClamped, KeyHandleType::Aligned, KeyHandleType::Free, KeyHandleType::Vector})
    EXPECT_EQ(keyHandleTypeFromName(keyHandleTypeName(type)), type);
  EXPECT_FALSE(keyHandleTypeFromName("auto").has_value());
}

TEST(KeyHandles, VectorHandlesPointAtTheNeighbours) {
  // Vector handles on keys in a straight line make the Bezier exactly that line.
  const auto keys = line({{0, 0.f}, {10, 10.f}, {20, 20.f}}, KeyHandleType::Vector);
  EXPECT_NEAR(sampleChannel(keys, 5)[0], 5.0, 1e-5);
  EXPECT_NEAR(sampleChannel(keys, 13)[1], 26.0, 1e-4);
  // At a peak the two sides point at different neighbours: a corner.
  const auto peak = line({{0, 0.f}, {10, 10.f}, {20, 0.f}}, KeyHandleType::Vector);
  EXPECT_NEAR(slopeAt(peak, 10, -1), 1.0, 1e-2);
  EXPECT_NEAR(slopeAt(peak, 10, +1), -1.0, 1e-2);
  const auto [in, out] = keySlopes(peak, 1);
  EXPECT_FLOAT_EQ(in[0], 1.0f);
  EXPECT_FLOAT_EQ(out[0], -1.0f);
  // The same peak auto-clamped is flat there.
  const auto flat = line({{0, 0.f}, {10, 10.f}, {20, 0.f}}, KeyHandleType::AutoClamped);
  EXPECT_NEAR(slopeAt(flat, 10, -1), 0.0, 1e-2);
}

TEST(KeyHandles, AlignedHandlesAreSmoothAndMayOvershoot) {
  auto keys = line({{0, 0.f}, {10, 1.f}}, KeyHandleType::AutoClamped);
  keys[0].handles = KeyHandleType::Aligned;
  keys[0].slopeOut = Vector3f(1, 0, 0);
  keys[0].slopeIn = Vector3f(1, 0, 0);
  // p0 = 0, p1 = 10/3, p2 = p3 = 1: at u = 1/2 the cubic is 1.75, above the last key (no clamp).
  EXPECT_NEAR(sampleChannel(keys, 5)[0], 1.75, 1e-5);
  EXPECT_NEAR(slopeAt(keys, 0, +1), 1.0, 1e-2);
  // Component 1 has slope 0 stored: flat out of the key.
  EXPECT_NEAR(sampleChannel(keys, 0.01)[1], 0.0, 1e-4);

  auto middle = line({{0, 0.f}, {10, 5.f}, {20, 0.f}}, KeyHandleType::AutoClamped);
  middle[1].handles = KeyHandleType::Aligned;
  middle[1].slopeIn = Vector3f(99, 99, 99);  // ignored: aligned uses slopeOut on both sides
  middle[1].slopeOut = Vector3f(0.5f, 0, 0);
  EXPECT_NEAR(slopeAt(middle, 10, -1), 0.5, 1e-2);
  EXPECT_NEAR(slopeAt(middle, 10, +1), 0.5, 1e-2);
}

TEST(KeyHandles, FreeHandlesBreakTheTangent) {
  auto keys = line({{0, 0.f}, {10, 5.f}, {20, 0.f}}, KeyHandleType::AutoClamped);
  keys[1].handles = KeyHandleType::Free;
  keys[1].slopeIn = Vector3f(2, 0, 0);
  keys[1].slopeOut = Vector3f(0.25f, 0, 0);
  EXPECT_NEAR(slopeAt(keys, 10, -1), 2.0, 2e-2);
  EXPECT_NEAR(slopeAt(keys, 10, +1), 0.25, 2e-2);
  EXPECT_FLOAT_EQ(sampleChannel(keys, 10)[0], 5.0f);  // still through the key
}

TEST(KeyHandles, ChangingTheTypeKeepsTheCurveWhereItShould) {
  Clip clip;
  for (double f : {0.0, 8.0, 20.0, 30.0}) {
    const float v = static_cast<float>(std::sin(f / 7.0));
    insertKey(clip, "arm", TranslationKey{f, Vector3f(v, v * v, 1)});
    insertKey(clip, "arm", ScaleKey{f, Vector2f(1 + v * 0.1f, 1)});
    insertKey(clip, "arm", RotationKey{f, Quaternionf(Eigen::AngleAxisf(v, Vector3f(1, 2, 3).normalized()))});
  }
  const Clip original = clip;
  const auto keys = allKeys(clip);
  // Auto-clamped has equal slopes on both sides: as aligned or free it samples the same.
  for (KeyHandleType type : {KeyHandleType::Aligned, KeyHandleType::Free}) {
    Clip edited = original;
    EXPECT_EQ(setHandleType(edited, keys, type), keys.size());
    EXPECT_FALSE(clipsEqual(edited, original));
    for (double f = 0; f <= 30; f += 0.7) {
      EXPECT_TRUE(
          sampleTrack(edited.tracks["arm"], f).translation.isApprox(sampleTrack(clip.tracks["arm"], f).translation, 1e-5f));
      EXPECT_TRUE(sampleTrack(edited.tracks["arm"], f).rotation.isApprox(sampleTrack(clip.tracks["arm"], f).rotation, 1e-5f));
      EXPECT_TRUE(sampleTrack(edited.tracks["arm"], f).scale.isApprox(sampleTrack(clip.tracks["arm"], f).scale, 1e-5f));
    }
  }
  // Vector then free keeps the vector curve.
  Clip vector = original;
  setHandleType(vector, keys, KeyHandleType::Vector);
  Clip freed = vector;
  setHandleType(freed, keys, KeyHandleType::Free);
  for (double f = 0; f <= 30; f += 0.7) {
    EXPECT_TRUE(
        sampleTrack(freed.tracks["arm"], f).translation.isApprox(sampleTrack(vector.tracks["arm"], f).translation, 1e-5f));
    EXPECT_TRUE(sampleTrack(freed.tracks["arm"], f).rotation.isApprox(sampleTrack(vector.tracks["arm"], f).rotation, 1e-5f));
  }
  EXPECT_FALSE(
      sampleTrack(vector.tracks["arm"], 2).translation.isApprox(sampleTrack(original.tracks.at("arm"), 2).translation, 1e-4f));
}

TEST(KeyHandles, RotationSlopesAreBodyAngularVelocities) {
  const Vector3f axis = Vector3f(0.3f, 1, -0.2f).normalized();
  std::vector<RotationKey> keys;
  for (double f : {0.0, 10.0, 20.0}) keys.push_back(RotationKey{f, Quaternionf(Eigen::AngleAxisf(0.04f * f, axis))});
  // Vector handles at a uniform turn: the uniform slerp.
  for (auto& k : keys) k.handles = KeyHandleType::Vector;
  const Quaternionf half(Eigen::AngleAxisf(0.2f, axis));
  EXPECT_TRUE(sampleChannel(keys, 5).isApprox(half, 1e-5f));
  EXPECT_TRUE(keySlopes(keys, 1).second.isApprox(axis * 0.04f, 1e-4f));
  // A free key's velocity out is the curve's: log(q^-1 q(f + e)) / e.
  keys[1].handles = KeyHandleType::Free;
  keys[1].slopeIn = axis * 0.04f;
  keys[1].slopeOut = Vector3f(0, 0, 0.1f);
  const double e = 1e-3;
  const Eigen::AngleAxisd turn((keys[1].value.conjugate() * sampleChannel(keys, 10 + e)).cast<double>());
  const Eigen::Vector3d velocity = turn.axis() * turn.angle() / e;
  EXPECT_NEAR(velocity.x(), 0.0, 2e-3);
  EXPECT_NEAR(velocity.y(), 0.0, 2e-3);
  EXPECT_NEAR(velocity.z(), 0.1, 2e-3);
  EXPECT_NEAR(sampleChannel(keys, 20).angularDistance(keys[2].value), 0.0, 1e-4);  // still hits the keys
}

TEST(KeyHandles, DraggedHandlesStopBeingComputed) {
  Clip clip;
  insertKey(clip, "arm", TranslationKey{0, Vector3f::Zero()});
  insertKey(clip, "arm", ScaleKey{0, Vector2f::Ones()});
  TranslationKey vector{10, Vector3f::Ones()};
  vector.handles = KeyHandleType::Vector;
  insertKey(clip, "arm", vector);
  setKeySlopes(clip, {"arm", Channel::Translation, 0}, Vector3f(1, 2, 3), Vector3f(4, 5, 6));
  const TranslationKey& a = clip.tracks["arm"].translation[0];
  EXPECT_EQ(a.handles, KeyHandleType::Aligned);
  EXPECT_EQ(a.slopeIn, Vector3f(4, 5, 6));
  setKeySlopes(clip, {"arm", Channel::Translation, 10}, Vector3f(1, 2, 3), Vector3f(4, 5, 6));
  const TranslationKey& b = clip.tracks["arm"].translation[1];
  EXPECT_EQ(b.handles, KeyHandleType::Free);
  EXPECT_EQ(b.slopeIn, Vector3f(1, 2, 3));
  EXPECT_EQ(test::errorOf<ProjectError>([&] {
              setKeySlopes(clip, {"arm", Channel::Scale, 0}, Vector3f(Vector3f::Zero()), Vector3f(Vector3f::Zero()));
            }),
            "clip '': track 'arm': scale key: slopes of the wrong size for the channel");
  EXPECT_EQ(test::errorOf<ProjectError>([&] {
              setKeySlopes(clip, {"arm", Channel::Scale, 0}, Vector2f(NAN, 0), Vector2f(0, 0));
            }),
            "clip '': track 'arm': scale key: slope is not finite (NaN or Inf)");
  EXPECT_EQ(test::errorOf<ProjectError>([&] {
              setKeySlopes(clip, {"arm", Channel::Scale, 3}, Vector2f(Vector2f::Zero()), Vector2f(Vector2f::Zero()));
            }),
            "clip '': track 'arm': scale key: no key at frame 3");
}

TEST(KeyHandles, JsonRoundTripsEveryType) {
  Clip clip;
  clip.name = "handles";
  const KeyHandleType types[] = {KeyHandleType::AutoClamped, KeyHandleType::Aligned, KeyHandleType::Free, KeyHandleType::Vector};
  for (int i = 0; i < 4; ++i) {
    const double f = 5.0 * i;
    TranslationKey t{f, Vector3f(0.1f * i, 1, 2)};
    RotationKey r{f, Quaternionf(Eigen::AngleAxisf(0.3f * i, Vector3f::UnitY()))};
    ScaleKey s{f, Vector2f(1 + 0.1f * i, 1)};
    t.handles = r.handles = s.handles = types[i];
    if (types[i] != KeyHandleType::AutoClamped && types[i] != KeyHandleType::Vector) {
      t.slopeIn = Vector3f(0.1f, -0.2f, 0.3f);
      r.slopeIn = Vector3f(0.01f, 0.02f, -0.03f);
      s.slopeIn = Vector2f(0.05f, 0);
      t.slopeOut = types[i] == KeyHandleType::Free ? Vector3f(1.5f, 0, 0) : t.slopeIn;
      r.slopeOut = types[i] == KeyHandleType::Free ? Vector3f(0, 0.07f, 0) : r.slopeIn;
      s.slopeOut = types[i] == KeyHandleType::Free ? Vector2f(0, 0.25f) : s.slopeIn;
    }
    insertKey(clip, "arm", t);
    insertKey(clip, "arm", r);
    insertKey(clip, "arm", s);
  }
  const nlohmann::json doc = clipToJson(clip);
  EXPECT_FALSE(doc["tracks"]["arm"]["translation"][0].contains("handles"));  // auto-clamped: as before
  EXPECT_EQ(doc["tracks"]["arm"]["rotation"][1]["handles"], "aligned");
  EXPECT_TRUE(doc["tracks"]["arm"]["scale"][2].contains("slope_in"));
  const Clip back = clipFromJson(nlohmann::json::parse(doc.dump()), "test");
  EXPECT_TRUE(clipsEqual(back, clip));
}

TEST(KeyHandles, OldClipsLoadAsAutoClampedAndBadHandlesAreRefused) {
  const char* old = R"({"name": "old", "tracks": {"arm": {"translation": [{"frame": 0, "value": [0, 0, 0]},
      {"frame": 10, "value": [1, 0, 0]}, {"frame": 20, "value": [0, 0, 0]}]}}})";
  const Clip clip = clipFromJson(nlohmann::json::parse(old), "project 'p.posemls'");
  for (const TranslationKey& k : clip.tracks.at("arm").translation) EXPECT_EQ(k.handles, KeyHandleType::AutoClamped);
  EXPECT_NEAR(sampleChannel(clip.tracks.at("arm").translation, 10.5)[0], 1.0, 1e-2);  // flat at the peak

  const auto error = [](const std::string& key) {
    const std::string text = R"({"name": "c", "tracks": {"arm": {"rotation": [)" + key + "]}}}";
    return test::errorOf<ProjectError>([&] { clipFromJson(nlohmann::json::parse(text), "project 'p.posemls'"); });
  };
  EXPECT_EQ(error(R"({"frame": 0, "value": [0, 0, 0, 1], "handles": "auto"})"),
            "project 'p.posemls': clip 'c': track 'arm': rotation key 0: field 'handles': expected \"auto_clamped\", "
            "\"aligned\", \"free\" or \"vector\"");
  EXPECT_EQ(error(R"({"frame": 0, "value": [0, 0, 0, 1], "handles": "free", "slope_in": [0, 0, 0]})"),
            "project 'p.posemls': clip 'c': track 'arm': rotation key 0: missing field 'slope_out' (\"free\" handles need it)");
  EXPECT_EQ(error(R"({"frame": 0, "value": [0, 0, 0, 1], "handles": "aligned", "slope": [0, 0]})"),
            "project 'p.posemls': clip 'c': track 'arm': rotation key 0: field 'slope': expected an array of 3 numbers");
}

}  // namespace
}  // namespace posemls
