#include "bench_cases.h"

#include <filesystem>
#include <random>

#include "posemls/mesh/mesh_io.h"
#include "posemls/rig/rig_io.h"
#include "test_paths.h"

namespace posemls::bench {

namespace {

// A pose that turns each handle a little about a random axis and shifts it: every
// vertex sees a non-trivial fit, as in a real frame.
Pose benchPose(const Rig& rig, unsigned seed) {
  std::mt19937 rng(seed);
  std::normal_distribution<float> n(0.0f, 1.0f);
  Pose pose = Pose::rest(rig.handles.size());
  for (auto& l : pose.locals) {
    l.rotation = Eigen::AngleAxisf(0.5f, Eigen::Vector3f(n(rng), n(rng), n(rng)).normalized());
    l.translation = 0.05f * Eigen::Vector3f(n(rng), n(rng), n(rng));
  }
  return pose;
}

}  // namespace

Case syntheticCase(std::size_t count, int handles) {
  Case c;
  c.label = std::to_string(count / 1000) + "k x " + std::to_string(handles);
  if (count >= 1000000) c.label = std::to_string(count / 1000000) + "M x " + std::to_string(handles);
  if (count % 1000 != 0) c.label = std::to_string(count) + " x " + std::to_string(handles);
  // Fibonacci points on an ellipsoid with semi-axes 1, 2, 0.7: even spacing, deterministic.
  c.mesh.positions.resize(count);
  const float golden = float(M_PI) * (3.0f - std::sqrt(5.0f));
  for (std::size_t i = 0; i < count; ++i) {
    const float y = 1.0f - 2.0f * (float(i) + 0.5f) / float(count);
    const float r = std::sqrt(std::max(0.0f, 1.0f - y * y));
    const float phi = golden * float(i);
    c.mesh.positions[i] = {r * std::cos(phi), 2.0f * y, 0.7f * r * std::sin(phi)};
  }
  std::mt19937 rng(7);
  std::uniform_int_distribution<std::size_t> pick(0, count - 1);
  for (int h = 0; h < handles; ++h) {
    RigHandle handle;
    handle.name = "p" + std::to_string(h);
    handle.head = handle.tail = 0.8f * c.mesh.positions[pick(rng)];
    handle.radius = 0.3f;
    c.rig.handles.push_back(handle);
  }
  c.pose = benchPose(c.rig, 11);
  c.topological = count <= 500000;
  return c;
}

bool meshCase(const std::string& meshName, const std::string& rigName, Case& out) {
  const auto meshPath = test::sharedMesh(meshName);
  const auto rigPath = test::sourceDir() / "rigs" / rigName;
  if (!std::filesystem::exists(meshPath) || !std::filesystem::exists(rigPath)) return false;
  out.mesh = loadMesh(meshPath);
  out.rig = loadRig(rigPath);
  out.label = std::filesystem::path(meshName).stem().string() + " x " + std::to_string(out.rig.handles.size());
  out.pose = benchPose(out.rig, 5);
  return true;
}

std::vector<Case> allCases(bool quick) {
  std::vector<Case> cases;
  const std::vector<std::pair<std::size_t, int>> sizes =
      quick ? std::vector<std::pair<std::size_t, int>>{{10000, 5}, {20000, 5}, {20000, 10}}
            : std::vector<std::pair<std::size_t, int>>{{10000, 5},  {20000, 5},  {40000, 5},  {80000, 5},
                                                       {80000, 10}, {80000, 15}, {437645, 5}, {3000000, 5}};
  for (const auto& [count, handles] : sizes) cases.push_back(syntheticCase(count, handles));
  Case armadillo;
  if (meshCase(quick ? "armadillo_14k.obj" : "armadillo.obj", "armadillo.json", armadillo)) cases.push_back(std::move(armadillo));
  return cases;
}

}  // namespace posemls::bench
