// Motion coming in, beside Blender's own importers (issue 35): the shared CMU walk (BVH)
// and CesiumMan (a glTF skin and its walk). PoseMLS reads each (loadMotion; importGltfSkin,
// its skeleton as the rig and its walk as a clip) and Blender 3.4 imports the same file
// (bpy.ops.import_anim.bvh, bpy.ops.import_scene.gltf; tools/blender-import-joints.py); the
// table gives both read times and how far apart the two put every joint at six times of
// the walk, over the skeleton's height. Blender is Debian's (installed by the test
// command); without it the Blender columns read "-".
//   posemls_bench_import [--quick] [--no-blender] [--repeats N]
// --quick (the CI smoke): one repeat, no Blender; asserts no time.

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <map>
#include <optional>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <string>

#include "posemls/animation/pose_evaluation.h"
#include "posemls/import/gltf_skin.h"
#include "posemls/import/motion_capture.h"
#include "test_paths.h"
#include "timing.h"

using namespace posemls;
using posemls::bench::medianMs;

namespace {

struct Joints {
  std::vector<std::string> names;                   ///< as Blender names the bones
  std::vector<std::vector<Eigen::Vector3f>> atTime;  ///< per time, per joint, the file's axes
  float height = 1.0f;
};

/// Blender's pose bones' heads at `times`, turned back from its +Z up (both importers
/// turn the files' +Y up to +Z); nullopt when Blender fails.
std::optional<std::pair<double, std::map<std::string, std::vector<Eigen::Vector3f>>>> blenderJoints(
    const std::filesystem::path& file, const std::vector<double>& times, const std::filesystem::path& work) {
  const auto out = work / (file.stem().string() + ".blender.json");
  std::string command = "blender -b --factory-startup --python '" + (test::sourceDir() / "tools" / "blender-import-joints.py").string() +
                        "' -- '" + file.string() + "' '" + out.string() + "'";
  for (double t : times) command += " " + std::to_string(t);
  if (std::system((command + " >'" + (work / "blender.log").string() + "' 2>&1").c_str()) != 0 || !std::filesystem::exists(out))
    return std::nullopt;
  const nlohmann::json result = nlohmann::json::parse(std::ifstream(out));
  std::map<std::string, std::vector<Eigen::Vector3f>> byName;
  const auto& bones = result["bones"];
  for (std::size_t i = 0; i < times.size(); ++i)
    for (std::size_t b = 0; b < bones.size(); ++b) {
      const auto& flat = result["frames"][i];
      byName[bones[b].get<std::string>()].push_back(
          {flat[3 * b].get<float>(), flat[3 * b + 2].get<float>(), -flat[3 * b + 1].get<float>()});
    }
  return std::make_pair(result["seconds"].get<double>(), byName);
}

/// The capture's joints (End Sites aside: Blender makes them tails) at `times`.
Joints captureJoints(const MotionCapture& motion, const std::vector<double>& times) {
  Joints out;
  float low = 1e30f, high = -1e30f;
  for (const CaptureJoint& j : motion.joints) {
    if (!j.endSite) out.names.push_back(j.name);
    low = std::min(low, j.rest.y()), high = std::max(high, j.rest.y());
  }
  out.height = std::max(high - low, 1e-6f);
  for (double t : times) {
    const std::size_t f = std::min(motion.frames - 1, std::size_t(std::lround(t * motion.fps)));
    std::vector<Eigen::Vector3f> at(motion.joints.size());
    std::vector<Eigen::Vector3f> kept;
    for (std::size_t j = 0; j < motion.joints.size(); ++j) {
      const int p = motion.joints[j].parent;
      at[j] = p < 0 ? motion.rootPositions[f]
                    : Eigen::Vector3f(at[std::size_t(p)] + motion.turnsAt(f)[std::size_t(p)] * (motion.joints[j].rest - motion.joints[std::size_t(p)].rest));
      if (!motion.joints[j].endSite) kept.push_back(at[j]);
    }
    out.atTime.push_back(kept);
  }
  return out;
}

/// A skin import's bones posed by its first clip at `times` (named as Blender names the
/// file's unnamed joints: "joint_N" is its "Node_N").
Joints skinJoints(const SkinImport& skin, const std::vector<double>& times) {
  Joints out;
  float low = 1e30f, high = -1e30f;
  for (const RigHandle& h : skin.rig.handles) {
    out.names.push_back(h.name.rfind("joint_", 0) == 0 ? "Node_" + h.name.substr(6) : h.name);
    low = std::min(low, h.head.y()), high = std::max(high, h.head.y());
  }
  out.height = std::max(high - low, 1e-6f);
  for (double t : times) {
    std::vector<Eigen::Vector3f> heads;
    for (const PosedHandle& h : poseRig(skin.rig, evaluatePose(skin.clips[0], skin.rig, t * skin.clips[0].fps))) heads.push_back(h.head);
    out.atTime.push_back(heads);
  }
  return out;
}

void row(const char* what, std::size_t frames, std::size_t joints, double ms, const Joints& ours,
         const std::optional<std::pair<double, std::map<std::string, std::vector<Eigen::Vector3f>>>>& blender) {
  if (!blender) {
    std::printf("| %-34s | %6zu x %-3zu | %10.1f | %10s | %7s | %8s | %-14s |\n", what, frames, joints, ms, "-", "-", "-", "-");
    return;
  }
  double worst = 0.0;
  std::size_t compared = 0;
  for (std::size_t j = 0; j < ours.names.size(); ++j) {
    const auto found = blender->second.find(ours.names[j]);
    if (found == blender->second.end()) continue;
    ++compared;
    for (std::size_t i = 0; i < ours.atTime.size(); ++i) worst = std::max(worst, double((ours.atTime[i][j] - found->second[i]).norm()));
  }
  char gap[32];
  std::snprintf(gap, sizeof gap, "%.2g%%", 100.0 * worst / ours.height);
  std::printf("| %-34s | %6zu x %-3zu | %10.1f | %10.1f | %7.1f | %8zu | %-14s |\n", what, frames, joints, ms, 1000.0 * blender->first,
              1000.0 * blender->first / ms, compared, compared ? gap : "no bone named");
}

}  // namespace

int main(int argc, char** argv) {
  bool quick = false, useBlender = true;
  int repeats = 5;
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    if (a == "--quick") quick = true;
    else if (a == "--no-blender")
      useBlender = false;
    else if (a == "--repeats" && i + 1 < argc)
      repeats = std::max(1, std::atoi(argv[++i]));
    else {
      std::fprintf(stderr, "usage: posemls_bench_import [--quick] [--no-blender] [--repeats N]\n");
      return 2;
    }
  }
  if (quick) repeats = 1, useBlender = false;
  const auto walk = test::sharedMesh("../anim/cmu_12_01_walk.bvh"), cesium = test::sharedMesh("../anim/CesiumMan.gltf");
  if (!std::filesystem::exists(walk) || !std::filesystem::exists(cesium)) {
    std::printf("shared motions not found: nothing to measure\n");
    return 0;
  }
  if (useBlender && std::system("blender --version >/dev/null 2>&1") != 0) {
    std::printf("Blender not found (the test command installs Debian's): its columns are left out\n");
    useBlender = false;
  }
  const std::filesystem::path work = std::filesystem::temp_directory_path() / "posemls_bench_import";
  std::filesystem::create_directories(work);
  std::printf("| %-34s | %-12s | %10s | %10s | %7s | %8s | %-14s |\n", "file", "frames x jts", "PoseMLS ms", "Blender ms", "ratio",
              "compared", "largest gap");
  std::printf("|%s|%s|%s|%s|%s|%s|%s|\n", std::string(36, '-').c_str(), std::string(14, '-').c_str(), std::string(12, '-').c_str(),
              std::string(12, '-').c_str(), std::string(9, '-').c_str(), std::string(10, '-').c_str(), std::string(16, '-').c_str());

  const std::vector<double> walkTimes = {0.0, 100 / 120.0, 200 / 120.0, 300 / 120.0, 400 / 120.0, 500 / 120.0};
  MotionCapture motion;
  const double walkMs = medianMs(repeats, [&] { motion = loadMotion(walk); });
  const std::size_t bvhJoints = std::size_t(std::count_if(motion.joints.begin(), motion.joints.end(), [](const CaptureJoint& j) { return !j.endSite; }));
  row("CMU walk (BVH)", motion.frames, bvhJoints, walkMs, captureJoints(motion, walkTimes),
      useBlender ? blenderJoints(walk, walkTimes, work) : std::nullopt);

  const std::vector<double> cesiumTimes = {0.0, 9 / 30.0, 21 / 30.0, 30 / 30.0, 42 / 30.0, 57 / 30.0};
  SkinImport skin;
  const double skinMs = medianMs(repeats, [&] { skin = importGltfSkin(cesium); });
  row("CesiumMan (glTF skin, walk)", std::size_t(skin.clips[0].endFrame + 1), skin.rig.handles.size(), skinMs, skinJoints(skin, cesiumTimes),
      useBlender ? blenderJoints(cesium, cesiumTimes, work) : std::nullopt);
  std::printf("\nratio: Blender's import time over PoseMLS's (Blender's own timer round its import call, its start-up left out). "
              "Largest gap: the farthest any joint is from where the other puts it, over the skeleton's height. "
              "Debian 12's Blender 3.4 cannot import BVH or glTF as shipped (the removed open mode 'rU', numpy.bool): "
              "tools/blender-import-joints.py patches both.\n");
  return 0;
}
