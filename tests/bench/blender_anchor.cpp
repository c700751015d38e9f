#include "blender_anchor.h"

#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>

#include "posemls/mesh/geometry.h"
#include "posemls/mesh/mesh_orientation.h"
#include "posemls/rig/pose.h"
#include "test_paths.h"

namespace posemls::bench {

namespace {

using nlohmann::json;

// Bone heat fails silently on small meshes (every group empty on a 0.25-unit horse): work
// at a diagonal of at least this many units.
constexpr float kBlenderDiagonal = 20.0f;

json bonesOf(const Rig& rig, float diagonal) {
  json bones = json::array();
  for (const RigHandle& h : rig.handles) {
    Eigen::Vector3f tail = h.tail;
    if ((tail - h.head).norm() < 1e-4f * diagonal) tail = h.head + Eigen::Vector3f(0, 0.02f * diagonal, 0);
    bones.push_back({{"name", h.name},
                     {"head", {h.head.x(), h.head.y(), h.head.z()}},
                     {"tail", {tail.x(), tail.y(), tail.z()}},
                     {"parent", h.parent}});
  }
  return bones;
}

std::vector<Eigen::Vector3f> positionsOf(const json& flat) {
  std::vector<Eigen::Vector3f> out(flat.size() / 3);
  for (std::size_t i = 0; i < out.size(); ++i)
    out[i] = Eigen::Vector3f(flat[3 * i].get<float>(), flat[3 * i + 1].get<float>(), flat[3 * i + 2].get<float>());
  return out;
}

}  // namespace

bool blenderAvailable() { return std::system("blender --version >/dev/null 2>&1") == 0; }

std::optional<BlenderResult> blenderAutoWeights(const Mesh& mesh, const Rig& rig, const std::vector<NamedPose>& poses,
                                                const std::string& label, const std::string& work) {
  std::filesystem::create_directories(work);
  Mesh outward = mesh;
  BlenderResult result;
  result.flippedFaces = orientOutward(outward);
  const float diagonal = boundingBox(mesh.positions).diagonal();
  result.scale = diagonal < kBlenderDiagonal ? kBlenderDiagonal / diagonal : 1.0f;

  json job;
  json& vertices = job["vertices"] = json::array();
  for (const Eigen::Vector3f& p : outward.positions) vertices.insert(vertices.end(), {p.x(), p.y(), p.z()});
  json& triangles = job["triangles"] = json::array();
  for (const Triangle& t : outward.triangles) triangles.insert(triangles.end(), {t[0], t[1], t[2]});
  job["bones"] = bonesOf(rig, diagonal);
  job["scale"] = result.scale;
  job["poses"] = json::array();
  for (const NamedPose& pose : poses) {
    json globals = json::array();
    for (const Eigen::Affine3f& g : globalTransforms(rig, pose.pose)) {
      json m = json::array();
      for (int r = 0; r < 4; ++r)
        for (int c = 0; c < 4; ++c) m.push_back(g.matrix()(r, c));
      globals.push_back(m);
    }
    job["poses"].push_back({{"name", pose.name}, {"globals", globals}});
  }
  const std::string stem = work + "/" + label;
  std::ofstream(stem + ".in.json") << job.dump();
  const std::string script = (test::sourceDir() / "tools" / "blender-autoweights.py").string();
  const std::string command = "blender -b --factory-startup --python '" + script + "' -- '" + stem + ".in.json' '" + stem +
                              ".out.json' >'" + stem + ".log' 2>&1";
  if (std::system(command.c_str()) != 0 || !std::filesystem::exists(stem + ".out.json")) {
    std::fprintf(stderr, "posemls_bench_quality: Blender failed on %s (see %s.log)\n", label.c_str(), stem.c_str());
    return std::nullopt;
  }
  const json out = json::parse(std::ifstream(stem + ".out.json"));
  result.version = out.at("blender");
  result.weighSeconds = out.at("weighSeconds");
  result.unweightedVertices = out.at("unweightedVertices");
  result.emptyGroups = out.at("emptyGroups");
  for (const json& p : out.at("poses")) {
    result.poses.push_back({p.at("name"), positionsOf(p.at("lbs")), positionsOf(p.at("dqs"))});
    if (result.poses.back().lbs.size() != mesh.positions.size()) {
      std::fprintf(stderr, "posemls_bench_quality: Blender returned another vertex count on %s\n", label.c_str());
      return std::nullopt;
    }
  }
  return result;
}

}  // namespace posemls::bench
