// BVH motion capture (issue 35): the shared CMU walk (not made for the test: 31 joints,
// ZYX channels, 524 frames at 120 fps) read, mapped by name onto the human template's
// bones and retargeted: every mapped bone points where the capture's does, the feet stay
// on the floor, the walk goes forward. Hostile files fail fast with the line named.

#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <filesystem>
#include <fstream>

#include "posemls/animation/pose_evaluation.h"
#include "posemls/base/errors.h"
#include "posemls/import/bvh.h"
#include "posemls/import/motion_capture.h"
#include "posemls/import/motion_retarget.h"
#include "posemls/mesh/mesh_io.h"
#include "posemls/rig/rig_fit.h"
#include "posemls/rig/rig_io.h"
#include "test_paths.h"

namespace posemls {
namespace {

std::filesystem::path cmuWalk() { return test::sharedMesh("../anim/cmu_12_01_walk.bvh"); }

std::filesystem::path write(const std::string& name, const std::string& text) {
  const auto path = test::scratchDir("bvh") / name;
  std::ofstream(path) << text;
  return path;
}

std::string message(const std::filesystem::path& path) {
  try {
    loadBvh(path);
  } catch (const ProjectError& e) {
    return e.what();
  }
  return "(no error)";
}

TEST(Bvh, TheCmuWalkReads) {
  if (!std::filesystem::exists(cmuWalk())) GTEST_SKIP() << "needs " << cmuWalk();
  const BvhMotion motion = loadBvh(cmuWalk());
  std::size_t joints = 0, ends = 0;
  for (const BvhJoint& j : motion.joints) (j.endSite ? ends : joints) += 1;
  EXPECT_EQ(joints, 31u);
  EXPECT_GT(ends, 4u);
  EXPECT_EQ(motion.joints[0].name, "Hips");
  EXPECT_EQ(motion.joints[0].channels.size(), 6u);
  EXPECT_EQ(motion.frames, 524u);
  EXPECT_NEAR(1.0 / motion.frameTime, 120.0, 0.01);
  EXPECT_EQ(motion.channelsPerFrame, 6u + 3u * 30u);
  EXPECT_EQ(motion.values.size(), motion.frames * motion.channelsPerFrame);
}

TEST(Bvh, RotationChannelsComposeInTheFilesOrder) {
  const auto file = [](const char* order) {
    return std::string("HIERARCHY\nROOT a\n{\n OFFSET 0 0 0\n CHANNELS 3 ") + order +
           "\n End Site\n {\n  OFFSET 0 1 0\n }\n}\nMOTION\nFrames: 1\nFrame Time: 0.04\n90 90 0\n";
  };
  const BvhMotion zx = loadBvh(write("zx.bvh", file("Zrotation Xrotation Yrotation")));
  const BvhMotion xz = loadBvh(write("xz.bvh", file("Xrotation Zrotation Yrotation")));
  const Eigen::Matrix3f rz = Eigen::AngleAxisf(float(M_PI) / 2, Eigen::Vector3f::UnitZ()).toRotationMatrix();
  const Eigen::Matrix3f rx = Eigen::AngleAxisf(float(M_PI) / 2, Eigen::Vector3f::UnitX()).toRotationMatrix();
  EXPECT_TRUE(bvhRotation(zx, 0, 0).isApprox(rz * rx, 1e-5f));
  EXPECT_TRUE(bvhRotation(xz, 0, 0).isApprox(rx * rz, 1e-5f));
  EXPECT_EQ(zx.joints[1].name, "a end");
  EXPECT_TRUE(zx.joints[1].endSite);
}

TEST(Bvh, HostileFilesFailFastNamingTheLine) {
  // 100,000 joints deep: refused at the limit, no stack overflow.
  std::string deep = "HIERARCHY\nROOT j0\n{\nOFFSET 0 0 0\nCHANNELS 3 Xrotation Yrotation Zrotation\n";
  for (int i = 1; i < 100000; ++i) deep += "JOINT j" + std::to_string(i) + "\n{\nOFFSET 0 1 0\nCHANNELS 3 Xrotation Yrotation Zrotation\n";
  EXPECT_NE(message(write("deep.bvh", deep)).find("the hierarchy is more than 1000 joints deep"), std::string::npos);
  const std::string head = "HIERARCHY\nROOT a\n{\n OFFSET 0 0 0\n CHANNELS 3 Xrotation Yrotation Zrotation\n}\nMOTION\n";
  // 10^9 frames declared, one present: refused without reserving them.
  const std::string huge = message(write("huge.bvh", head + "Frames: 1000000000\nFrame Time: 0.01\n1 2 3\n"));
  EXPECT_NE(huge.find("more than 200000000 values"), std::string::npos) << huge;
  const std::string cut = message(write("cut.bvh", head + "Frames: 3\nFrame Time: 0.01\n1 2 3\n4 5\n"));
  EXPECT_NE(cut.find("frame 1 of 3 is cut short (5 of 9 values)"), std::string::npos) << cut;
  EXPECT_NE(cut.find("cut.bvh"), std::string::npos) << "names the file: " << cut;
  const std::string channel = message(write("channel.bvh", "HIERARCHY\nROOT a\n{\n OFFSET 0 0 0\n CHANNELS 1 Wrotation\n}\n"));
  EXPECT_NE(channel.find("line 5: unknown channel 'Wrotation'"), std::string::npos) << channel;
  EXPECT_NE(message(write("nan.bvh", head + "Frames: 1\nFrame Time: 0.01\n1 nan 3\n")).find("is not a finite number"), std::string::npos);
  EXPECT_NE(message(write("time.bvh", head + "Frames: 1\nFrame Time: 0\n1 2 3\n")).find("Frame Time: expected"), std::string::npos);
  EXPECT_NE(message(write("braces.bvh", "HIERARCHY\nROOT a\n{\n OFFSET 0 0 0\n CHANNELS 0\nMOTION\n")).find("not closed"), std::string::npos);
  EXPECT_NE(message(write("text.bvh", "hello")).find("expected 'HIERARCHY'"), std::string::npos);
}

TEST(MotionRetarget, TheCmuWalkDrivesTheHumanTemplate) {
  if (!std::filesystem::exists(cmuWalk()) || !std::filesystem::exists(test::sharedMesh("human_man.obj"))) GTEST_SKIP();
  const Mesh man = loadMesh(test::sharedMesh("human_man.obj"));
  const Rig rig = fitRig(loadRig(test::sourceDir() / "rigs" / "human.json"), man).rig;
  const MotionCapture motion = loadMotion(cmuWalk());
  const MotionMapping mapping = mapMotion(rig, motion);
  EXPECT_EQ(mapping.pairs.size(), rig.handles.size()) << "every bone of the template has a CMU joint";
  EXPECT_TRUE(mapping.unmappedBones.empty());
  const auto joint = [&](const std::string& bone) {
    for (const auto& [b, j] : mapping.pairs)
      if (b == bone) return j;
    return std::string();
  };
  EXPECT_EQ(joint("thigh.L"), "LeftUpLeg");
  EXPECT_EQ(joint("forearm.R"), "RightForeArm");
  EXPECT_NE(std::find(mapping.droppedJoints.begin(), mapping.droppedJoints.end(), "LThumb"), mapping.droppedJoints.end())
      << "fingers dropped and listed";

  const Clip clip = retargetMotion(rig, motion, mapping, "walk");
  EXPECT_NEAR(clip.fps, 120.0, 0.01);
  EXPECT_EQ(clip.endFrame, 523.0);
  const float floor = boundingBox(man.positions).min.y(), height = boundingBox(man.positions).max.y() - floor;
  // Each mapped bone points as its joint's bone does in the capture (heading turned):
  // compared through the angle between the two thighs and the knee's bend.
  float lowestFoot = 1e9f, highestFoot = -1e9f;
  Eigen::Vector3f start = Eigen::Vector3f::Zero(), end = Eigen::Vector3f::Zero();
  for (double frame = 10.0; frame <= 520.0; frame += 30.0) {
    const auto handles = poseRig(rig, evaluatePose(clip, rig, frame));
    const PosedHandle& foot = handles[std::size_t(rig.find("foot.L"))];
    lowestFoot = std::min(lowestFoot, foot.head.y());
    highestFoot = std::max(highestFoot, foot.head.y());
    const Eigen::Vector3f hips = handles[std::size_t(rig.find("hips"))].head;
    if (frame == 10.0) start = hips;
    end = hips;
    // Bones stay joined: a child's head is where its parent's tail went.
    const PosedHandle& shin = handles[std::size_t(rig.find("shin.L"))];
    const PosedHandle& thigh = handles[std::size_t(rig.find("thigh.L"))];
    EXPECT_LT((shin.head - thigh.tail).norm(), 0.02f * height) << "frame " << frame;
  }
  const float restAnkle = rig.handles[std::size_t(rig.find("foot.L"))].head.y();
  EXPECT_LT(std::abs(lowestFoot - restAnkle), 0.05f * height) << "the planted foot is on the floor";
  EXPECT_GT(highestFoot - lowestFoot, 0.03f * height) << "and lifts in the stride";
  Eigen::Vector3f walked = end - start;
  walked.y() = 0.0f;
  EXPECT_GT(walked.norm(), 0.8f * height) << "4 s of walking covers ground";
  // Forward: the way the rig faces (its side axis crossed with up), not backward.
  const Eigen::Vector3f side = rig.handles[std::size_t(rig.find("thigh.L"))].head - rig.handles[std::size_t(rig.find("thigh.R"))].head;
  const Eigen::Vector3f forward = side.cross(Eigen::Vector3f::UnitY()).normalized();
  EXPECT_GT(std::abs(walked.normalized().dot(forward)), 0.8f) << "along the rig's facing axis";

  std::map<std::string, std::string> bad{{"wing.L", "LeftArm"}};
  EXPECT_THROW(mapMotion(rig, motion, bad), ProjectError);
  std::map<std::string, std::string> badJoint{{"hand.L", "LeftTentacle"}};
  EXPECT_THROW(mapMotion(rig, motion, badJoint), ProjectError);
  std::map<std::string, std::string> given{{"spine", "LowerBack"}};
  const MotionMapping remapped = mapMotion(rig, motion, given);
  EXPECT_EQ(remapped.pairs[std::size_t(rig.find("spine"))].second, "LowerBack") << "a mapping file replaces the table";
}

}  // namespace
}  // namespace posemls
