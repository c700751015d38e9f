// Rig and pose files: round trips and every error message.

#include <gtest/gtest.h>

#include <fstream>
#include <limits>

#include "posemls/errors.h"
#include "posemls/rig_io.h"
#include "test_paths.h"

namespace posemls {
namespace {

const char* kArm = R"({"format": "posemls-rig", "version": 1, "name": "arm", "handles": [
  {"name": "upper", "type": "ellipsoid", "head": [0,0,0], "tail": [1,0,0], "radius": 0.1, "parent": null},
  {"name": "forearm", "type": "ellipsoid", "head": [1,0,0], "tail": [2,0,0], "radius": 0.1, "parent": "upper"},
  {"name": "tip", "type": "point", "position": [2.5,0,0], "radius": 0.05, "parent": "forearm",
   "weight": {"size": 1.5, "alpha": 2}}]})";

std::string errorOf(const std::function<void()>& f) {
  try {
    f();
  } catch (const RigError& e) {
    return e.what();
  }
  return "(no error)";
}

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
  EXPECT_EQ(errorOf([&] { validateRig(rig, "rig 'arm'"); }), "rig 'arm': handle 1 'forearm': position is not finite (NaN or Inf)");
  rig.handles[1].head.y() = 0.0f;
  rig.handles[2].parent = 7;
  EXPECT_EQ(errorOf([&] { validateRig(rig, "rig 'arm'"); }), "rig 'arm': handle 2 'tip': parent index out of range");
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
  EXPECT_NE(errorOf([&] { poseFromJsonText(R"({"format": "posemls-pose", "version": 2})", rig, "p.json"); })
                .find("pose 'p.json': field 'version'"),
            std::string::npos);
}

}  // namespace
}  // namespace posemls
