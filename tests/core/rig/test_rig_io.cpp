// Rig and pose files: round trips and every error message.

#include <gtest/gtest.h>

#include <fstream>
#include <functional>
#include <limits>

#include "posemls/base/errors.h"
#include "posemls/mls/weights.h"
#include "posemls/rig/rig_io.h"
#include "test_handles.h"
#include "test_paths.h"

namespace posemls {
namespace {

std::string errorOf(const std::function<void()>& f) { return test::errorOf<RigError>(f); }

const char* kArm = R"({"format": "posemls-rig", "version": 1, "name": "arm", "handles": [
  {"name": "upper", "type": "ellipsoid", "head": [0,0,0], "tail": [1,0,0], "radius": 0.1, "parent": null},
  {"name": "forearm", "type": "ellipsoid", "head": [1,0,0], "tail": [2,0,0], "radius": 0.1, "parent": "upper"},
  {"name": "tip", "type": "point", "position": [2.5,0,0], "radius": 0.05, "parent": "forearm",
   "weight": {"size": 1.5, "alpha": 2}}]})";

std::string rigError(const std::string& text) {
  return errorOf([&] { rigFromJsonText(text, "arm.json"); });
}

TEST(RigIo, ParsesHandlesAndParents) {
  const Rig rig = rigFromJsonText(kArm, "arm.json");
  ASSERT_EQ(rig.handles.size(), 3u);
  EXPECT_EQ(rig.name, "arm");
  EXPECT_EQ(rig.handles[1].parent, 0);
  EXPECT_EQ(rig.handles[2].type, HandleType::Point);
  EXPECT_EQ(rig.handles[2].head, rig.handles[2].tail);
  EXPECT_FLOAT_EQ(rig.handles[2].influence, 1.5f);
  EXPECT_FLOAT_EQ(*rig.handles[2].alpha, 2.0f);
}

TEST(RigIo, RoundTripThroughAFile) {
  const Rig rig = rigFromJsonText(kArm, "arm.json");
  const auto path = test::scratchDir("rig_io") / "arm.json";
  saveRig(rig, path);
  const Rig again = loadRig(path);
  ASSERT_EQ(again.handles.size(), rig.handles.size());
  for (std::size_t i = 0; i < rig.handles.size(); ++i) {
    EXPECT_EQ(again.handles[i].name, rig.handles[i].name);
    EXPECT_EQ(again.handles[i].head, rig.handles[i].head);
    EXPECT_EQ(again.handles[i].tail, rig.handles[i].tail);
    EXPECT_EQ(again.handles[i].radius, rig.handles[i].radius);
    EXPECT_EQ(again.handles[i].parent, rig.handles[i].parent);
  }
}

TEST(RigIo, ErrorsNameTheFileAndTheHandle) {
  std::string text = kArm;
  auto with = [&](const std::string& from, const std::string& to) {
    std::string t = text;
    t.replace(t.find(from), from.size(), to);
    return rigError(t);
  };
  EXPECT_EQ(with("\"parent\": \"upper\"", "\"parent\": \"uper\""),
            "rig 'arm.json': handle 1 'forearm': parent 'uper' does not exist");
  EXPECT_NE(with("\"parent\": null", "\"parent\": \"tip\"").find("rig 'arm.json': handle 0 'upper': parent chain forms a cycle"),
            std::string::npos);
  EXPECT_NE(with("\"name\": \"tip\"", "\"name\": \"upper\"").find("handle 2 'upper': duplicate name"), std::string::npos);
  EXPECT_NE(with("\"radius\": 0.05", "\"radius\": -0.05").find("handle 2 'tip': radius must be positive"), std::string::npos);
  // JSON has no NaN: an overflowing number or a NaN token fails in the parser, naming the file.
  EXPECT_NE(with("[2.5,0,0]", "[2.5,1e999,0]").find("rig 'arm.json': not valid JSON: number overflow"), std::string::npos);
  EXPECT_NE(with("[2.5,0,0]", "[2.5,NaN,0]").find("rig 'arm.json': not valid JSON"), std::string::npos);
  EXPECT_NE(with("\"type\": \"point\"", "\"type\": \"blob\"").find("handle 2 'tip': field 'type'"), std::string::npos);
  EXPECT_NE(with("\"head\": [0,0,0]", "\"head\": [0,0]").find("handle 0 'upper': field 'head': expected an array of 3 numbers"),
            std::string::npos);
  EXPECT_NE(with("posemls-rig", "posemls-pose").find("rig 'arm.json': field 'format'"), std::string::npos);
  EXPECT_NE(with("\"version\": 1", "\"version\": 7").find("field 'version': version 7 is not supported"), std::string::npos);
  EXPECT_NE(rigError("{\"format\": ").find("rig 'arm.json': not valid JSON"), std::string::npos);
  EXPECT_NE(rigError(std::string(100000, '[')).find("nested more than 64 levels"), std::string::npos);
  EXPECT_NE(errorOf([] { loadRig("/nonexistent/arm.json"); }).find("rig 'arm.json': cannot open file"), std::string::npos);
}

TEST(RigIo, ValidationOfARigBuiltInCode) {
  Rig rig = rigFromJsonText(kArm, "arm.json");
  rig.handles[1].head.y() = std::numeric_limits<float>::quiet_NaN();
  EXPECT_EQ(errorOf([&] { validateRig(rig, "rig 'arm'"); }),
            "rig 'arm': handle 1 'forearm': position is not finite (NaN or Inf)");
  rig.handles[1].head.y() = 0.0f;
  rig.handles[2].parent = 7;
  EXPECT_EQ(errorOf([&] { validateRig(rig, "rig 'arm'"); }), "rig 'arm': handle 2 'tip': parent index out of range");
}

// A version 1 rig using every field added since the first format: mirrors (by name and
// explicit), colours, a symmetry plane and rig settings.
const char* kSided = R"({"format": "posemls-rig", "version": 1, "name": "sided",
  "symmetry": {"normal": [0, 0, 1], "offset": 0.5},
  "settings": {"alpha": 1.5, "distance": "topological"},
  "handles": [
  {"name": "spine", "type": "ellipsoid", "head": [0,0,0.5], "tail": [0,1,0.5], "radius": 0.1, "parent": null,
   "color": [0.5, 0.5, 0.5]},
  {"name": "arm.L", "type": "ellipsoid", "head": [0,1,0.7], "tail": [0,1,1.2], "radius": 0.05, "parent": "spine"},
  {"name": "arm.R", "type": "ellipsoid", "head": [0,1,0.3], "tail": [0,1,-0.2], "radius": 0.05, "parent": "spine",
   "color": [1, 0, 0.25]},
  {"name": "ear_front", "type": "point", "position": [0,1.5,0.7], "radius": 0.02, "parent": "spine", "mirror": "ear_back"},
  {"name": "ear_back", "type": "point", "position": [0,1.5,0.3], "radius": 0.02, "parent": "spine", "mirror": "ear_front"}]})";

TEST(RigIo, ReadsTheNewFieldsAndTheirDefaults) {
  const Rig rig = rigFromJsonText(kSided, "sided.json");
  EXPECT_EQ(rig.symmetry.normal, Eigen::Vector3f(0, 0, 1));
  EXPECT_FLOAT_EQ(rig.symmetry.offset, 0.5f);
  EXPECT_FLOAT_EQ(*rig.settings.alpha, 1.5f);
  EXPECT_EQ(*rig.settings.distance, DistanceType::Topological);
  EXPECT_EQ(rig.handles[3].mirror, "ear_back");
  EXPECT_EQ(*rig.handles[0].color, Eigen::Vector3f(0.5f, 0.5f, 0.5f));
  EXPECT_FALSE(rig.handles[1].color.has_value());
  EXPECT_EQ(mirrorOf(rig, 1), 2);  // by name
  EXPECT_EQ(mirrorOf(rig, 4), 3);  // explicit
  EXPECT_EQ(mirrorOf(rig, 0), -1);
  // A rig of the first format without them gets the defaults: the plane x = 0, no settings.
  const Rig arm = rigFromJsonText(kArm, "arm.json");
  EXPECT_EQ(arm.symmetry, SymmetryPlane{});
  EXPECT_TRUE(arm.settings.empty());
  EXPECT_TRUE(arm.handles[0].mirror.empty());
  EXPECT_FALSE(arm.handles[0].color.has_value());
}

TEST(RigIo, RoundTripOfEveryNewField) {
  const Rig rig = rigFromJsonText(kSided, "sided.json");
  const auto path = test::scratchDir("rig_io_sided") / "sided.json";
  saveRig(rig, path);
  const Rig again = loadRig(path);
  EXPECT_EQ(again.symmetry, rig.symmetry);
  EXPECT_EQ(again.settings.alpha, rig.settings.alpha);
  EXPECT_EQ(again.settings.distance, rig.settings.distance);
  ASSERT_EQ(again.handles.size(), rig.handles.size());
  for (std::size_t i = 0; i < rig.handles.size(); ++i) {
    EXPECT_EQ(again.handles[i].mirror, rig.handles[i].mirror) << i;
    EXPECT_EQ(again.handles[i].color, rig.handles[i].color) << i;
    EXPECT_EQ(again.handles[i].head, rig.handles[i].head) << i;
  }
  // Defaults are left out of the file, so a first-format rig is written as it was.
  const std::string text = rigToJsonText(rigFromJsonText(kArm, "arm.json"));
  for (const char* field : {"symmetry", "settings", "mirror", "color"}) EXPECT_EQ(text.find(field), std::string::npos) << field;
  EXPECT_NE(text.find("\"version\": 1"), std::string::npos);
}

TEST(RigIo, NewFieldErrorsNameTheFileAndTheHandle) {
  auto with = [&](const std::string& from, const std::string& to) {
    std::string t = kSided;
    t.replace(t.find(from), from.size(), to);
    return errorOf([&] { rigFromJsonText(t, "sided.json"); });
  };
  EXPECT_EQ(with("\"mirror\": \"ear_back\"", "\"mirror\": \"ear_bak\""),
            "rig 'sided.json': handle 3 'ear_front': mirror 'ear_bak' does not exist");
  EXPECT_EQ(with("\"mirror\": \"ear_back\"", "\"mirror\": \"ear_front\""),
            "rig 'sided.json': handle 3 'ear_front': mirror names the handle itself (leave 'mirror' out for a handle on "
            "the plane)");
  EXPECT_EQ(with("\"mirror\": \"ear_front\"", "\"mirror\": \"spine\""),
            "rig 'sided.json': handle 3 'ear_front': mirror 'ear_back' names 'spine' as its mirror, not 'ear_front'");
  EXPECT_EQ(with("\"mirror\": \"ear_back\"", "\"mirror\": 3"),
            "rig 'sided.json': handle 3 'ear_front': field 'mirror': expected a handle name or null");
  EXPECT_EQ(with("\"normal\": [0, 0, 1]", "\"normal\": [0, 0, 0]"), "rig 'sided.json': symmetry: normal has zero length");
  EXPECT_EQ(with("\"normal\": [0, 0, 1]", "\"normal\": [0, 0, 2]"),
            "rig 'sided.json': symmetry: normal must have unit length, got [0, 0, 2] of length 2.000000");
  EXPECT_EQ(with("\"normal\": [0, 0, 1]", "\"normal\": [0, 1]"),
            "rig 'sided.json': field 'symmetry.normal': expected an array of 3 numbers");
  EXPECT_EQ(with("\"symmetry\": {\"normal\": [0, 0, 1], \"offset\": 0.5}", "\"symmetry\": 1"),
            "rig 'sided.json': field 'symmetry': expected an object");
  EXPECT_EQ(with("\"color\": [1, 0, 0.25]", "\"color\": [1, 0, 1.5]"),
            "rig 'sided.json': handle 2 'arm.R': color must be 3 numbers in [0, 1], got [1, 0, 1.5]");
  EXPECT_EQ(with("\"color\": [1, 0, 0.25]", "\"color\": \"red\""),
            "rig 'sided.json': handle 2 'arm.R': field 'color': expected an array of 3 numbers");
  EXPECT_EQ(with("\"distance\": \"topological\"", "\"distance\": \"geodesic\""),
            "rig 'sided.json': field 'settings.distance': expected \"euclidean\" or \"topological\", got \"geodesic\"");
  EXPECT_EQ(with("\"alpha\": 1.5", "\"alpha\": -1"), "rig 'sided.json': settings: alpha must be a number >= 0");
  EXPECT_EQ(with("\"alpha\": 1.5", "\"alpha\": \"2\""), "rig 'sided.json': field 'settings.alpha': expected a number");
}

TEST(RigIo, TheSchemaExampleIsValid) {
  // The example in rigs/SCHEMA.md "Rig" reads, with the fields it shows.
  std::ifstream in(test::sourceDir() / "rigs" / "SCHEMA.md");
  const std::string schema((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  const std::size_t section = schema.find("## Rig (");
  const std::size_t open = schema.find("```json", section), close = schema.find("```", open + 7);
  ASSERT_NE(section, std::string::npos);
  ASSERT_NE(close, std::string::npos);
  const Rig rig = rigFromJsonText(schema.substr(open + 7, close - open - 7), "SCHEMA.md");
  ASSERT_EQ(rig.handles.size(), 5u);
  EXPECT_EQ(mirrorOf(rig, 3), 4);
  EXPECT_TRUE(rig.handles[2].color.has_value());
  EXPECT_EQ(rig.settings.distance, DistanceType::Euclidean);
}

TEST(RigIo, MirrorsThatDisagreeInCode) {
  Rig rig = rigFromJsonText(kSided, "sided.json");
  rig.handles[1].mirror = "ear_back";  // ear_back is already ear_front's mirror
  EXPECT_EQ(errorOf([&] { validateRig(rig, "rig 'sided'"); }),
            "rig 'sided': handle 1 'arm.L': mirror 'ear_back' names 'ear_front' as its mirror, not 'arm.L'");
  rig.handles[1].mirror.clear();
  rig.handles[4].mirror.clear();
  rig.handles[1].mirror = "ear_back";
  EXPECT_EQ(errorOf([&] { validateRig(rig, "rig 'sided'"); }),
            "rig 'sided': handle 3 'ear_front': mirror 'ear_back' is already the mirror of 'arm.L'");
}

TEST(PoseIo, ParsesAndRoundTrips) {
  const Rig rig = rigFromJsonText(kArm, "arm.json");
  const Pose pose = poseFromJsonText(R"({"format": "posemls-pose", "version": 1, "handles": {
      "forearm": {"rotation": [0, 0, 0.7071068, 0.7071068], "scale": [1.5, 0.5]},
      "tip": {"translation": [0, 1, 0], "scale": 2}}})",
                                     rig, "p.json");
  EXPECT_TRUE(pose.locals[0].isIdentity());
  EXPECT_NEAR(pose.locals[1].rotation.z(), 0.7071068f, 1e-6f);
  EXPECT_EQ(pose.locals[1].scale, Eigen::Vector2f(1.5f, 0.5f));
  EXPECT_EQ(pose.locals[2].scale, Eigen::Vector2f(2.0f, 2.0f));
  EXPECT_EQ(pose.locals[2].translation, Eigen::Vector3f(0, 1, 0));

  const auto path = test::scratchDir("pose_io") / "p.json";
  savePose(pose, rig, path);
  const Pose again = loadPose(path, rig);
  for (std::size_t i = 0; i < 3; ++i) {
    EXPECT_TRUE(again.locals[i].translation.isApprox(pose.locals[i].translation));
    EXPECT_TRUE(again.locals[i].rotation.isApprox(pose.locals[i].rotation));
    EXPECT_EQ(again.locals[i].scale, pose.locals[i].scale);
  }
}

TEST(PoseIo, ErrorsNameTheFileAndTheHandle) {
  const Rig rig = rigFromJsonText(kArm, "arm.json");
  auto poseError = [&](const std::string& handles) {
    return errorOf([&] {
      poseFromJsonText("{\"format\": \"posemls-pose\", \"version\": 1, \"handles\": {" + handles + "}}", rig, "p.json");
    });
  };
  EXPECT_EQ(poseError(R"("elbow": {})"), "pose 'p.json': handle 'elbow': not in the rig 'arm'");
  EXPECT_EQ(poseError(R"("tip": {"rotation": [0, 0, 0, 0]})"),
            "pose 'p.json': handle 'tip': field 'rotation': quaternion has zero length");
  EXPECT_NE(poseError(R"("tip": {"translation": [0, 1e999, 0]})").find("pose 'p.json': not valid JSON: number overflow"),
            std::string::npos);
  EXPECT_NE(poseError(R"("tip": {"scale": -1})").find("field 'scale': must be positive"), std::string::npos);
  EXPECT_NE(errorOf([&] {
              poseFromJsonText(R"({"format": "posemls-pose", "version": 2})", rig, "p.json");
            }).find("pose 'p.json': field 'version'"),
            std::string::npos);
}

}  // namespace
}  // namespace posemls
