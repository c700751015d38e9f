// Clip JSON (rigs/SCHEMA.md "Animation clip"): round trips and every error message.

#include <gtest/gtest.h>

#include <fstream>
#include <functional>
#include <random>
#include <sstream>

#include "animation/animation_json.h"
#include "posemls/base/errors.h"
#include "test_handles.h"
#include "test_paths.h"

namespace posemls {
namespace {

std::string errorOf(const std::function<void()>& f) { return test::errorOf<ProjectError>(f); }

using Eigen::Quaternionf;
using Eigen::Vector2f;
using Eigen::Vector3f;
using nlohmann::json;

const char* kWave = R"({"name": "wave", "fps": 24, "start": 1, "end": 49, "loop": true, "tracks": {
  "forearm.L": {
    "translation": [{"frame": 1, "value": [0, 0, 0], "interpolation": "linear"},
                    {"frame": 25, "value": [0, 0.1, 0]}],
    "rotation": [{"frame": 1, "value": [0, 0, 0, 1]},
                 {"frame": 13, "value": [0, 0, 0.3827, 0.9239], "interpolation": "bezier"},
                 {"frame": 25.5, "value": [0, 0, -0.3827, 0.9239], "interpolation": "constant"},
                 {"frame": 49, "value": [0, 0, 0, 2]}],
    "scale": [{"frame": 1, "value": [1, 1]}, {"frame": 20, "value": 1.5}]
  },
  "hand.L": {}
}})";

/// The error reading kWave with `from` replaced by `to`.
std::string waveError(const std::string& from, const std::string& to) {
  std::string text = kWave;
  const std::size_t at = text.find(from);
  if (at == std::string::npos) return "(test bug: '" + from + "' not in kWave)";
  text.replace(at, from.size(), to);
  return errorOf([&] { clipFromJson(json::parse(text), "project 'wave.posemls'"); });
}

Rig waveRig() {
  Rig rig;
  RigHandle forearm;
  forearm.name = "forearm.L";
  forearm.type = HandleType::Ellipsoid;
  forearm.tail = Vector3f(1, 0, 0);
  RigHandle hand;
  hand.name = "hand.L";
  hand.head = hand.tail = Vector3f(1.2f, 0, 0);
  hand.parent = 0;
  rig.handles = {forearm, hand};
  return rig;
}

Clip randomClip(std::uint32_t seed) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<float> value(-3.0f, 3.0f);
  std::uniform_real_distribution<float> positive(0.1f, 3.0f);
  std::uniform_real_distribution<double> gap(0.1, 9.0);
  std::uniform_int_distribution<int> mode(0, 2);
  Clip clip;
  clip.name = "random " + std::to_string(seed);
  clip.fps = 29.97;
  clip.startFrame = -2.5;
  clip.endFrame = 80.125;
  clip.loop = seed % 2 == 0;
  for (const char* handle : {"forearm.L", "hand.L"}) {
    double frame = -5;
    for (int k = 0; k < 6; ++k) {
      frame += gap(rng);
      const auto interpolation = static_cast<Interpolation>(mode(rng));
      insertKey(clip, handle, TranslationKey{frame, Vector3f(value(rng), value(rng), value(rng)), interpolation});
      insertKey(clip, handle, RotationKey{frame, Quaternionf(value(rng), value(rng), value(rng), value(rng)), interpolation});
      insertKey(clip, handle, ScaleKey{frame + 0.25, Vector2f(positive(rng), positive(rng)), interpolation});
    }
  }
  return clip;
}

TEST(ClipJson, ReadsTheDocumentedExample) {
  const Clip clip = clipFromJson(json::parse(kWave), "project 'wave.posemls'");
  EXPECT_EQ(clip.name, "wave");
  EXPECT_DOUBLE_EQ(clip.fps, 24);
  EXPECT_DOUBLE_EQ(clip.startFrame, 1);
  EXPECT_DOUBLE_EQ(clip.endFrame, 49);
  EXPECT_TRUE(clip.loop);
  ASSERT_EQ(clip.tracks.size(), 2u);
  EXPECT_TRUE(clip.tracks.at("hand.L").empty());
  const HandleTrack& t = clip.tracks.at("forearm.L");
  ASSERT_EQ(t.translation.size(), 2u);
  EXPECT_EQ(t.translation[0].interpolation, Interpolation::Linear);
  EXPECT_EQ(t.translation[1].interpolation, Interpolation::Bezier);  // the default
  ASSERT_EQ(t.rotation.size(), 4u);
  EXPECT_NEAR(t.rotation[1].value.z(), 0.38269f, 1e-5f);  // x, y, z, w order, normalised
  EXPECT_NEAR(t.rotation[1].value.norm(), 1.0f, 1e-6f);
  EXPECT_EQ(t.rotation[3].value.coeffs(), Quaternionf::Identity().coeffs());  // [0,0,0,2] normalised
  EXPECT_EQ(t.rotation[2].interpolation, Interpolation::Constant);
  EXPECT_EQ(t.scale[1].value, Vector2f(1.5f, 1.5f));  // a number: uniform
}

TEST(ClipJson, ReadsTheSchemaExample) {
  // The example in rigs/SCHEMA.md "Animation clip" is valid.
  std::ifstream in(test::sourceDir() / "rigs" / "SCHEMA.md");
  std::stringstream text;
  text << in.rdbuf();
  const std::string schema = text.str();
  const std::size_t section = schema.find("## Animation clip");
  ASSERT_NE(section, std::string::npos);
  const std::size_t open = schema.find("```json\n", section);
  const std::size_t close = schema.find("```", open + 8);
  ASSERT_NE(close, std::string::npos);
  const Clip clip = clipFromJson(json::parse(schema.substr(open + 8, close - open - 8)), "SCHEMA.md");
  EXPECT_EQ(clip.name, "wave");
  EXPECT_EQ(clip.tracks.at("forearm.L").rotation.size(), 4u);
  EXPECT_EQ(clip.tracks.at("hand.L").scale[0].value, Vector2f(1.2f, 1.2f));
}

TEST(ClipJson, RoundTripGivesIdenticalSamples) {
  const Rig rig = waveRig();
  for (std::uint32_t seed = 1; seed <= 5; ++seed) {
    const Clip clip = randomClip(seed);
    const std::string text = clipToJson(clip).dump(2);
    const Clip again = clipFromJson(json::parse(text), "test");
    EXPECT_EQ(again.name, clip.name);
    EXPECT_EQ(again.fps, clip.fps);
    EXPECT_EQ(again.startFrame, clip.startFrame);
    EXPECT_EQ(again.endFrame, clip.endFrame);
    EXPECT_EQ(again.loop, clip.loop);
    EXPECT_EQ(allKeys(again), allKeys(clip));
    for (double frame = -10; frame <= 90; frame += 0.37) {
      const Pose a = sampleClip(clip, rig, frame);
      const Pose b = sampleClip(again, rig, frame);
      for (std::size_t i = 0; i < a.locals.size(); ++i) {
        ASSERT_EQ(a.locals[i].translation, b.locals[i].translation) << seed << " " << frame;
        ASSERT_EQ(a.locals[i].rotation.coeffs(), b.locals[i].rotation.coeffs()) << seed << " " << frame;
        ASSERT_EQ(a.locals[i].scale, b.locals[i].scale) << seed << " " << frame;
      }
    }
    // Writing what was read gives the same text.
    EXPECT_EQ(clipToJson(again).dump(2), text);
  }
}

TEST(ClipJson, WritesShortNumbersAndTheDocumentedLayout) {
  Clip clip;
  clip.name = "short";
  insertKey(clip, "a", TranslationKey{2, Vector3f(0.1f, -2.5f, 0), Interpolation::Linear});
  insertKey(clip, "a", ScaleKey{2.5, Vector2f(1.2f, 1)});
  const json out = clipToJson(clip);
  EXPECT_EQ(out.dump(), R"({"end":60,"fps":30,"loop":false,"name":"short","start":0,"tracks":{"a":{"scale":[)"
                        R"({"frame":2.5,"interpolation":"bezier","value":[1.2,1]}],"translation":[)"
                        R"({"frame":2,"interpolation":"linear","value":[0.1,-2.5,0]}]}}})");
}

TEST(ClipJson, DefaultsForOptionalFields) {
  const Clip clip = clipFromJson(json::parse(R"({"name": "empty"})"), "test");
  EXPECT_DOUBLE_EQ(clip.fps, 30);
  EXPECT_DOUBLE_EQ(clip.startFrame, 0);
  EXPECT_DOUBLE_EQ(clip.endFrame, 60);
  EXPECT_FALSE(clip.loop);
  EXPECT_TRUE(clip.tracks.empty());
}

TEST(ClipJson, WritingAnInvalidClipThrows) {
  Clip clip;
  clip.name = "broken";
  insertKey(clip, "a", TranslationKey{0, Vector3f::Zero()});
  clip.tracks.at("a").translation[0].value.x() = std::numeric_limits<float>::quiet_NaN();
  EXPECT_EQ(errorOf([&] { clipToJson(clip); }), "clip 'broken': track 'a': translation key 0: value is not finite (NaN or Inf)");
}

TEST(ClipJson, ErrorsNameTheClipTrackKeyAndField) {
  const std::string p = "project 'wave.posemls': ";
  // Exact messages.
  EXPECT_EQ(waveError(R"("frame": 13)", R"("frame": "13")"),
            p + "clip 'wave': track 'forearm.L': rotation key 1: field 'frame': expected a number");
  EXPECT_EQ(waveError(R"("frame": 25.5)", R"("frame": 12)"),
            p + "clip 'wave': track 'forearm.L': rotation key 2: field 'frame': 12 is not after the previous key's "
                "frame 13 (keys must be in increasing frame order)");
  EXPECT_EQ(waveError(R"("interpolation": "constant")", R"("interpolation": "cubic")"),
            p + "clip 'wave': track 'forearm.L': rotation key 2: field 'interpolation': expected \"constant\", "
                "\"linear\" or \"bezier\", got \"cubic\"");
  EXPECT_EQ(waveError(R"([0, 0, 0, 2])", R"([0, 0, 0, 0])"),
            p + "clip 'wave': track 'forearm.L': rotation key 3: field 'value': quaternion has zero length");
  EXPECT_EQ(waveError(R"("fps": 24)", R"("fps": 0)"), p + "clip 'wave': field 'fps': must be from 0.1 to 1000, got 0");
  EXPECT_EQ(waveError(R"("end": 49)", R"("end": 0)"), p + "clip 'wave': field 'end': 0 is before the start frame 1");

  // The rest by substring.
  auto has = [](const std::string& message, const std::string& part) {
    return message.find(part) != std::string::npos ? ::testing::AssertionSuccess() : ::testing::AssertionFailure() << message;
  };
  EXPECT_TRUE(has(waveError(R"("name": "wave")", R"("name": 3)"), p + "clip: field 'name': expected a string"));
  EXPECT_TRUE(has(waveError(R"("fps": 24)", R"("fps": "fast")"), "clip 'wave': field 'fps': expected a number"));
  EXPECT_TRUE(has(waveError(R"("fps": 24)", R"("fps": -24)"), "field 'fps': must be from 0.1 to 1000, got -24"));
  EXPECT_TRUE(has(waveError(R"("start": 1)", R"("start": [1])"), "clip 'wave': field 'start': expected a number"));
  EXPECT_TRUE(has(waveError(R"("loop": true)", R"("loop": 1)"), "clip 'wave': field 'loop': expected true or false"));
  EXPECT_TRUE(has(waveError(R"("tracks": {)", R"("tracks": [], "x": {)"),
                  "clip 'wave': field 'tracks': expected an object of handle names"));
  EXPECT_TRUE(has(waveError(R"("hand.L": {})", R"("hand.L": [])"), "clip 'wave': track 'hand.L': expected an object"));
  EXPECT_TRUE(has(waveError(R"("hand.L": {})", R"("": {})"), "clip 'wave': track '': handle name is empty"));
  EXPECT_TRUE(has(waveError(R"("hand.L": {})", R"("hand.L": {"rotaton": []})"),
                  "track 'hand.L': unknown field 'rotaton' (expected \"translation\", \"rotation\" or \"scale\")"));
  EXPECT_TRUE(has(waveError(R"("hand.L": {})", R"("hand.L": {"scale": {}})"),
                  "track 'hand.L': field 'scale': expected an array of keys"));
  EXPECT_TRUE(has(waveError(R"({"frame": 20, "value": 1.5})", R"(7)"), "track 'forearm.L': scale key 1: expected an object"));
  EXPECT_TRUE(has(waveError(R"({"frame": 20, "value": 1.5})", R"({"value": 1.5})"),
                  "track 'forearm.L': scale key 1: missing field 'frame'"));
  EXPECT_TRUE(has(waveError(R"({"frame": 20, "value": 1.5})", R"({"frame": 20})"),
                  "track 'forearm.L': scale key 1: missing field 'value'"));
  EXPECT_TRUE(has(waveError(R"("value": 1.5)", R"("value": -1.5)"),
                  "track 'forearm.L': scale key 1: field 'value': scale must be positive"));
  EXPECT_TRUE(has(waveError(R"("value": 1.5)", R"("value": [1, 2, 3])"),
                  "scale key 1: field 'value': expected a number or an array of 2 numbers"));
  EXPECT_TRUE(has(waveError(R"([1, 1])", R"([1, 0])"), "track 'forearm.L': scale key 0: field 'value': scale must be positive"));
  EXPECT_TRUE(has(waveError(R"([0, 0.1, 0])", R"([0, 0.1])"),
                  "track 'forearm.L': translation key 1: field 'value': expected an array of 3 numbers"));
  EXPECT_TRUE(
      has(waveError(R"([0, 0.1, 0])", R"([0, 1e300, 0])"), "translation key 1: field 'value': value 1e+300 is too large"));
  EXPECT_TRUE(has(waveError(R"([0, 0, 0, 1])", R"([0, 0, 1])"),
                  "track 'forearm.L': rotation key 0: field 'value': expected an array of 4 numbers"));
  EXPECT_TRUE(has(waveError(R"("interpolation": "linear")", R"("interpolation": 1)"),
                  "translation key 0: field 'interpolation': expected a string"));
  EXPECT_TRUE(has(waveError(R"("frame": 49)", R"("frame": 25.5)"), "rotation key 3: field 'frame': 25.5 is not after"));
  EXPECT_TRUE(has(errorOf([] { clipFromJson(json::array(), "project 'x'"); }), "project 'x': clip: expected an object"));

  // JSON text has no NaN, but a document built in code can: it is refused, not read.
  json doc = json::parse(kWave);
  doc["tracks"]["forearm.L"]["rotation"][3]["frame"] = std::numeric_limits<double>::quiet_NaN();
  EXPECT_EQ(errorOf([&] { clipFromJson(doc, "project 'wave.posemls'"); }),
            p + "clip 'wave': track 'forearm.L': rotation key 3: field 'frame': value is not finite (NaN or Inf)");
  doc = json::parse(kWave);
  doc["start"] = std::numeric_limits<double>::infinity();
  EXPECT_TRUE(has(errorOf([&] { clipFromJson(doc, "p"); }), "p: clip 'wave': field 'start': value is not finite"));
}

}  // namespace
}  // namespace posemls
