// A rigged glTF as a rig and clips (issue 35). On the shared CesiumMan (not made for the
// test: COLLADA2GLTF's 19 unnamed joints under a Z-up-to-Y-up node, a 2 s walk): a bone
// per joint inside the body, the walk as a clip. On files built here: the samplers'
// three interpolations give the values the glTF spec defines, and broken skins and
// animations are refused with the node, channel or sampler named. (Against Blender's own
// playback of CesiumMan: scripts/check-blender.sh.)

#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>

#include "posemls/animation/pose_evaluation.h"
#include "posemls/base/errors.h"
#include "posemls/import/gltf_skin.h"
#include "posemls/mesh/mesh_io.h"
#include "posemls/mesh/mesh_queries.h"
#include "test_paths.h"

namespace posemls {
namespace {

std::filesystem::path cesiumMan() { return test::sharedMesh("../anim/CesiumMan.gltf"); }

TEST(GltfSkin, CesiumMansSkinIsARigInsideItsBodyAndItsWalkAClip) {
  if (!std::filesystem::exists(cesiumMan())) GTEST_SKIP() << "needs " << cesiumMan();
  EXPECT_TRUE(gltfHasSkin(cesiumMan()));
  const SkinImport imported = importGltfSkin(cesiumMan());
  const Rig& rig = imported.rig;
  ASSERT_EQ(rig.handles.size(), 19u);
  EXPECT_EQ(rig.name, "Armature");
  EXPECT_EQ(rig.handles[0].name, "joint_2") << "unnamed joints are named by their node";
  EXPECT_EQ(rig.handles[0].parent, -1);
  int roots = 0;
  for (const RigHandle& h : rig.handles) roots += h.parent < 0;
  EXPECT_EQ(roots, 1);
  // Every bone's middle inside the body (the file's mesh as loadMesh reads it).
  const Mesh mesh = loadMesh(cesiumMan());
  for (const RigHandle& h : rig.handles) {
    SCOPED_TRACE(h.name);
    EXPECT_GT(windingNumber(mesh, (0.5f * (h.head + h.tail)).cast<double>()), 0.5);
    EXPECT_GT(h.radius, 0.0f);
    EXPECT_GT((h.tail - h.head).norm(), 0.005f);
  }
  // The hips' bone goes up the spine; the legs' chains go down to the feet.
  EXPECT_GT(rig.handles[0].tail.y(), rig.handles[0].head.y());
  const float floor = boundingBox(mesh.positions).min.y();
  float lowest = 10.0f;
  for (const RigHandle& h : rig.handles) lowest = std::min(lowest, std::min(h.head.y(), h.tail.y()));
  EXPECT_LT(lowest - floor, 0.05f) << "a chain reaches the feet";

  ASSERT_EQ(imported.clips.size(), 1u);
  const Clip& walk = imported.clips[0];
  EXPECT_EQ(walk.name, "animation_0");
  EXPECT_EQ(walk.fps, 30.0);
  EXPECT_EQ(walk.endFrame, 60.0) << "2 s at 30 fps";
  EXPECT_EQ(walk.tracks.size(), 19u);
  // The walk moves the legs: frame 15 is another pose than frame 0, and the clip loops.
  const Pose a = evaluatePose(walk, rig, 0.0), b = evaluatePose(walk, rig, 15.0);
  float turned = 0.0f;
  for (std::size_t i = 0; i < a.locals.size(); ++i) turned = std::max(turned, a.locals[i].rotation.angularDistance(b.locals[i].rotation));
  EXPECT_GT(turned, 0.3f);
}

// A two-joint arm whose elbow turns about z over one second, written three ways.
std::string armGltf(const std::string& interpolation, const std::vector<float>& times, const std::vector<float>& rotations,
                    const std::string& channelExtra = "", int jointCount = 2) {
  // Buffer: a triangle (3 x VEC3), identity inverse bind matrices offset by the joints' rest,
  // times, rotations.
  std::vector<float> data = {0, 0, 0, 1, 0, 0, 0, 1, 0};
  const std::size_t triangleBytes = data.size() * 4;
  for (int j = 0; j < 2; ++j) {
    const float m[16] = {1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1, 0, -float(j), 0, 0, 1};  // inverse of a translation to x = j
    data.insert(data.end(), m, m + 16);
  }
  const std::size_t ibmOffset = triangleBytes, timesOffset = data.size() * 4;
  data.insert(data.end(), times.begin(), times.end());
  const std::size_t rotationsOffset = data.size() * 4;
  data.insert(data.end(), rotations.begin(), rotations.end());
  std::string bytes(data.size() * 4, '\0');
  std::memcpy(bytes.data(), data.data(), bytes.size());
  static const char* alphabet = "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";
  std::string base64;
  for (std::size_t i = 0; i < bytes.size(); i += 3) {
    const unsigned v = (unsigned char)bytes[i] << 16 | (i + 1 < bytes.size() ? (unsigned char)bytes[i + 1] << 8 : 0) |
                       (i + 2 < bytes.size() ? (unsigned char)bytes[i + 2] : 0);
    base64 += alphabet[v >> 18 & 63];
    base64 += alphabet[v >> 12 & 63];
    base64 += i + 1 < bytes.size() ? alphabet[v >> 6 & 63] : '=';
    base64 += i + 2 < bytes.size() ? alphabet[v & 63] : '=';
  }
  nlohmann::json g = {
      {"asset", {{"version", "2.0"}}},
      {"scene", 0},
      {"scenes", {{{"nodes", {0, 1}}}}},
      {"nodes",
       {{{"name", "shoulder"}, {"children", {2}}}, {{"mesh", 0}, {"skin", 0}}, {{"name", "elbow"}, {"translation", {1, 0, 0}}}}},
      {"meshes", {{{"primitives", {{{"attributes", {{"POSITION", 0}}}}}}}}},
      {"skins", {{{"joints", jointCount == 2 ? nlohmann::json{0, 2} : nlohmann::json{0, 2, 7}}, {"inverseBindMatrices", 1}}}},
      {"buffers", {{{"byteLength", bytes.size()}, {"uri", "data:application/octet-stream;base64," + base64}}}},
      {"bufferViews",
       {{{"buffer", 0}, {"byteOffset", 0}, {"byteLength", triangleBytes}},
        {{"buffer", 0}, {"byteOffset", ibmOffset}, {"byteLength", 128}},
        {{"buffer", 0}, {"byteOffset", timesOffset}, {"byteLength", times.size() * 4}},
        {{"buffer", 0}, {"byteOffset", rotationsOffset}, {"byteLength", rotations.size() * 4}}}},
      {"accessors",
       {{{"bufferView", 0}, {"componentType", 5126}, {"count", 3}, {"type", "VEC3"}, {"min", {0, 0, 0}}, {"max", {1, 1, 0}}},
        {{"bufferView", 1}, {"componentType", 5126}, {"count", 2}, {"type", "MAT4"}},
        {{"bufferView", 2}, {"componentType", 5126}, {"count", times.size()}, {"type", "SCALAR"}},
        {{"bufferView", 3}, {"componentType", 5126}, {"count", rotations.size() / 4}, {"type", "VEC4"}}}},
      {"animations",
       {{{"name", "bend"},
         {"samplers", {{{"input", 2}, {"output", 3}, {"interpolation", interpolation}}}},
         {"channels", {{{"sampler", 0}, {"target", {{"node", 2}, {"path", "rotation"}}}}}}}}}};
  if (!channelExtra.empty()) g["animations"][0]["channels"].push_back(nlohmann::json::parse(channelExtra));
  return g.dump();
}

std::filesystem::path write(const std::string& name, const std::string& text) {
  const auto path = test::scratchDir("gltf_skin") / name;
  std::ofstream(path) << text;
  return path;
}

/// The elbow's rotation angle about z in the imported clip at `frame`.
float elbowAngle(const SkinImport& imported, double frame) {
  const Pose pose = evaluatePose(imported.clips.at(0), imported.rig, frame);
  const Eigen::AngleAxisf turn(pose.locals[1].rotation);
  return turn.angle() * (turn.axis().z() < 0.0f ? -1.0f : 1.0f);
}

TEST(GltfSkin, LinearStepAndCubicSamplersGiveTheSpecsValues) {
  const float s = std::sin(float(M_PI) / 4), c = std::cos(float(M_PI) / 4);  // 90 degrees about z
  const std::vector<float> times = {0.0f, 1.0f}, ends = {0, 0, 0, 1, 0, 0, s, c};
  const SkinImport linear = importGltfSkin(write("linear.gltf", armGltf("LINEAR", times, ends)));
  ASSERT_EQ(linear.rig.handles.size(), 2u);
  EXPECT_EQ(linear.rig.handles[0].name, "shoulder");
  EXPECT_EQ(linear.rig.handles[1].name, "elbow");
  EXPECT_EQ(linear.rig.handles[1].parent, 0);
  EXPECT_LT((linear.rig.handles[0].tail - Eigen::Vector3f(1, 0, 0)).norm(), 1e-5f) << "the shoulder's bone ends at the elbow";
  ASSERT_EQ(linear.clips.size(), 1u);
  EXPECT_EQ(linear.clips[0].name, "bend");
  EXPECT_EQ(linear.clips[0].endFrame, 30.0);
  EXPECT_NEAR(elbowAngle(linear, 15.0), float(M_PI) / 4, 1e-3f) << "slerp halfway";
  EXPECT_NEAR(elbowAngle(linear, 30.0), float(M_PI) / 2, 1e-3f);
  // The posed elbow's end: turned about the elbow's joint at x = 1.
  const auto handles = poseRig(linear.rig, evaluatePose(linear.clips[0], linear.rig, 30.0));
  EXPECT_LT((handles[1].head - Eigen::Vector3f(1, 0, 0)).norm(), 1e-4f) << "the joint stays where the shoulder holds it";

  const SkinImport step = importGltfSkin(write("step.gltf", armGltf("STEP", times, ends)));
  EXPECT_NEAR(elbowAngle(step, 15.0), 0.0f, 1e-4f) << "held until the next key";
  EXPECT_NEAR(elbowAngle(step, 30.0), float(M_PI) / 2, 1e-3f);

  // Cubic spline: in-tangent, value, out-tangent per key; zero tangents ease in and out,
  // so halfway the quaternion is the normalised mean of the two (45 degrees) and at a
  // quarter it lags the linear path.
  const std::vector<float> cubic = {0, 0, 0, 0, 0, 0, 0, 1, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, s, c, 0, 0, 0, 0};
  const SkinImport spline = importGltfSkin(write("cubic.gltf", armGltf("CUBICSPLINE", times, cubic)));
  EXPECT_NEAR(elbowAngle(spline, 15.0), float(M_PI) / 4, 1e-3f);
  EXPECT_LT(elbowAngle(spline, 7.5), 0.8f * elbowAngle(linear, 7.5)) << "eased in";
}

TEST(GltfSkin, BrokenSkinsAndAnimationsAreRefusedNamingWhatIsWrong) {
  const float s = std::sin(float(M_PI) / 4), c = std::cos(float(M_PI) / 4);
  const std::vector<float> times = {0.0f, 1.0f}, ends = {0, 0, 0, 1, 0, 0, s, c};
  const auto message = [](const std::filesystem::path& path) {
    try {
      importGltfSkin(path);
    } catch (const MeshIoError& e) {
      return std::string(e.what());
    }
    return std::string("(no error)");
  };
  const auto expectMessage = [&](const std::string& name, const std::string& text, const std::string& expected) {
    const std::string got = message(write(name, text));
    EXPECT_NE(got.find(expected), std::string::npos) << name << ": " << got;
    EXPECT_NE(got.find(name), std::string::npos) << "names the file: " << got;
  };
  expectMessage("missing_node.gltf", armGltf("LINEAR", times, ends, R"({"sampler": 0, "target": {"node": 99, "path": "rotation"}})"),
                "animation 0 channel 1 aims at node 99, which does not exist");
  expectMessage("joint_outside.gltf", armGltf("LINEAR", times, ends, "", 3), "skin 0: joint 2 (node 7) is not in the scene");
  expectMessage("backwards.gltf", armGltf("LINEAR", {1.0f, 0.5f}, ends), "key time 1 is not finite, >= 0 and after the one before");
  expectMessage("bad_interpolation.gltf", armGltf("SMOOTH", times, ends), "interpolation 'SMOOTH'");
  // A sampler declaring 10^9 keys with 2 present: refused before anything is allocated.
  nlohmann::json huge = nlohmann::json::parse(armGltf("LINEAR", times, ends));
  huge["accessors"][2]["count"] = 1000000000;
  expectMessage("huge.gltf", huge.dump(), "1000000000 elements reach past the end of bufferView 2");
  nlohmann::json noSkin = nlohmann::json::parse(armGltf("LINEAR", times, ends));
  noSkin.erase("skins");
  noSkin["nodes"][1].erase("skin");
  expectMessage("no_skin.gltf", noSkin.dump(), "no skin: the file has no skeleton to use as the rig");
  EXPECT_FALSE(gltfHasSkin(write("no_skin.gltf", noSkin.dump())));
  const auto obj = test::scratchDir("gltf_skin") / "tri.obj";
  std::ofstream(obj) << "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\n";
  EXPECT_NE(message(obj).find("a skin is read from a .gltf or .glb file"), std::string::npos);
}

}  // namespace
}  // namespace posemls
