// Random soak: random rigs (point and ellipsoid handles, random hierarchies, degenerate
// ones: zero-length ellipsoids, coincident handles, handles on a vertex, tiny radii,
// alpha 0 and 4, meshes scaled by 1e-3 and 1e3) and random clips (random keys, every
// interpolation, huge and tiny scales, loops) on the shared meshes and the bundled
// figure. Each case deforms at random frames, bakes and exports (glb or gltf, per-frame
// or compressed targets, with or without normals and handles): no NaN or Inf anywhere,
// and the Khronos validator passes the exports (all of them in the long run, a sample in
// the short one: one node process per batch of files).
//
// Short (the normal suite): 240 cases (24 under sanitizers, on the human and the figure). Long: POSEMLS_SOAK_CASES=5000. Fixed
// seeds: case k is the same in every run (POSEMLS_SOAK_SEED changes the base).

#include <gtest/gtest.h>

#include <sys/wait.h>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <mutex>
#include <nlohmann/json.hpp>
#include <random>
#include <thread>

#include "posemls/animation/animation.h"
#include "posemls/animation/bake.h"
#include "posemls/animation/pose_evaluation.h"
#include "posemls/base/errors.h"
#include "posemls/export/gltf_export.h"
#include "posemls/figure/figure.h"
#include "posemls/mesh/mesh_io.h"
#include "posemls/mls/deformer.h"
#include "posemls/project/project.h"
#include "test_clips.h"
#include "test_handles.h"
#include "test_meshes.h"
#include "test_paths.h"

#if defined(__SANITIZE_ADDRESS__) || defined(__SANITIZE_THREAD__)
#define POSEMLS_SOAK_SANITIZED 1
#elif defined(__has_feature)
#if __has_feature(address_sanitizer) || __has_feature(thread_sanitizer)
#define POSEMLS_SOAK_SANITIZED 1
#endif
#endif
#ifndef POSEMLS_SOAK_SANITIZED
#define POSEMLS_SOAK_SANITIZED 0
#endif

namespace posemls {
namespace {

namespace fs = std::filesystem;

/// Cases of the short run: fewer under sanitizers (a Debug build, 10-50 times slower).
constexpr int kShortCases = POSEMLS_SOAK_SANITIZED ? 24 : 240;

int envInt(const char* name, int fallback) {
  const char* value = std::getenv(name);
  return value && *value ? std::atoi(value) : fallback;
}

/// The meshes the cases rotate through, loaded once.
const std::vector<std::pair<std::string, Mesh>>& soakMeshes() {
  static const auto meshes = [] {
    std::vector<std::pair<std::string, Mesh>> out;
    // Under sanitizers only the smallest (a Debug build reads and weighs the others slowly).
    const std::vector<std::string> names = POSEMLS_SOAK_SANITIZED
                                               ? std::vector<std::string>{"human_man.obj"}
                                               : std::vector<std::string>{"human_man.obj", "armadillo_14k.obj", "bunny.obj"};
    for (const std::string& name : names)
      if (fs::exists(test::sharedMesh(name))) out.emplace_back(name, loadMesh(test::sharedMesh(name)));
    FigureOptions figure;
    figure.resolution = 64;
    out.emplace_back("figure(64)", makeFigure(figure));
    return out;
  }();
  return meshes;
}

struct SoakCase {
  std::string description;
  Mesh mesh;
  Rig rig;
  Clip clip;
  DeformOptions options;
  GltfExportOptions exportOptions;
  std::string exportFile;
};

/// Case `k`: everything drawn from one generator seeded by (seed, k).
SoakCase makeCase(unsigned seed, int k) {
  std::mt19937 random(seed * 7919u + unsigned(k));
  const auto uniform = [&](float lo, float hi) { return std::uniform_real_distribution<float>(lo, hi)(random); };
  const auto integer = [&](int lo, int hi) { return std::uniform_int_distribution<int>(lo, hi)(random); };
  const auto chance = [&](double p) { return std::bernoulli_distribution(p)(random); };

  SoakCase c;
  const auto& meshes = soakMeshes();
  const auto& [meshName, source] = meshes[std::size_t(k) % meshes.size()];
  c.mesh = source;
  // Huge and tiny meshes (float precision at both ends of the scale).
  const float meshScale = chance(0.15) ? (chance(0.5) ? 1e-3f : 1e3f) : 1.0f;
  if (meshScale != 1.0f)
    for (auto& p : c.mesh.positions) p *= meshScale;
  const BoundingBox box = boundingBox(c.mesh.positions);
  const float diagonal = box.diagonal();
  const auto anywhere = [&] {
    const Eigen::Vector3f centre = box.center(), half = 0.6f * (box.max - box.min);
    return Eigen::Vector3f(centre + Eigen::Vector3f(uniform(-1, 1), uniform(-1, 1), uniform(-1, 1)).cwiseProduct(half));
  };
  const auto direction = [&] {
    Eigen::Vector3f d(uniform(-1, 1), uniform(-1, 1), uniform(-1, 1));
    return d.norm() > 1e-3f ? Eigen::Vector3f(d.normalized()) : Eigen::Vector3f(Eigen::Vector3f::UnitX());
  };

  // The rig.
  const int handles = integer(1, 12);
  std::string kinds;
  for (int i = 0; i < handles; ++i) {
    RigHandle h;
    h.name = "h" + std::to_string(i);
    h.type = chance(0.5) ? HandleType::Ellipsoid : HandleType::Point;
    const double where = uniform(0, 1);
    if (i > 0 && where < 0.1) {
      h.head = c.rig.handles[std::size_t(integer(0, i - 1))].head;  // coincident with another handle
      kinds += 'c';
    } else if (where < 0.3) {
      h.head = c.mesh.positions[std::size_t(integer(0, int(c.mesh.positions.size()) - 1))];  // on a vertex
      kinds += 'v';
    } else {
      h.head = anywhere();
    }
    h.tail = h.head;
    if (h.type == HandleType::Ellipsoid && !chance(0.1))  // else a zero-length ellipsoid
      h.tail = h.head + direction() * uniform(0.01f, 0.4f) * diagonal;
    h.radius = (chance(0.05) ? 1e-6f : uniform(0.005f, 0.1f)) * diagonal;
    if (chance(0.2)) h.influence = uniform(0.2f, 5.0f);
    if (chance(0.25)) h.alpha = std::vector<float>{0.0f, 0.5f, 1.0f, 4.0f}[std::size_t(integer(0, 3))];
    h.parent = i > 0 && chance(0.8) ? integer(0, i - 1) : -1;
    kinds += h.type == HandleType::Point ? 'p' : h.tail == h.head ? 'z' : 'e';
    c.rig.handles.push_back(h);
  }
  // Shuffle the order of the handles (parents after children too), fixing parent indices.
  std::vector<int> order(static_cast<std::size_t>(handles));
  for (int i = 0; i < handles; ++i) order[std::size_t(i)] = i;
  std::shuffle(order.begin(), order.end(), random);
  std::vector<int> where(static_cast<std::size_t>(handles));
  for (int i = 0; i < handles; ++i) where[std::size_t(order[std::size_t(i)])] = i;
  std::vector<RigHandle> shuffled;
  for (int i = 0; i < handles; ++i) {
    RigHandle h = c.rig.handles[std::size_t(order[std::size_t(i)])];
    if (h.parent >= 0) h.parent = where[std::size_t(h.parent)];
    shuffled.push_back(h);
  }
  c.rig.handles = shuffled;
  c.rig.name = "soak" + std::to_string(k);

  // The clip.
  c.clip.name = "soak";
  c.clip.fps = std::vector<double>{24, 30, 60}[std::size_t(integer(0, 2))];
  c.clip.startFrame = chance(0.3) ? uniform(-10, 10) : 0.0;
  c.clip.endFrame = c.clip.startFrame + integer(0, 12);
  c.clip.loop = chance(0.3);
  const auto interpolation = [&] { return Interpolation(integer(0, 2)); };
  const auto frame = [&] { return double(uniform(float(c.clip.startFrame) - 2, float(c.clip.endFrame) + 2)); };
  for (const RigHandle& h : c.rig.handles) {
    if (chance(0.2)) continue;  // not animated
    for (int n = integer(0, 4); n > 0; --n) {
      const Eigen::Vector3f axis = direction();
      const float angle = chance(0.2) ? uniform(-6.3f, 6.3f) : uniform(-1.2f, 1.2f);
      Eigen::Quaternionf q(Eigen::AngleAxisf(angle, axis));
      if (chance(0.3)) q.coeffs() = -q.coeffs();  // the same rotation, the other sign
      insertKey(c.clip, h.name, RotationKey{frame(), q, interpolation()});
    }
    for (int n = integer(0, 3); n > 0; --n)
      insertKey(c.clip, h.name, TranslationKey{frame(), direction() * uniform(0, 0.3f) * diagonal, interpolation()});
    for (int n = integer(0, 2); n > 0; --n) {
      const float s = chance(0.1) ? (chance(0.5) ? 1e-3f : 1e3f) : uniform(0.3f, 2.5f);  // huge and tiny scales
      insertKey(c.clip, h.name, ScaleKey{frame(), Eigen::Vector2f(s, chance(0.5) ? s : uniform(0.3f, 2.5f)), interpolation()});
    }
  }

  // Deformation and export settings.
  c.options.mode = TransformMode(integer(0, 3));
  c.options.weights.alpha = std::vector<float>{0.0f, 0.5f, 1.0f, 2.0f, 4.0f}[std::size_t(integer(0, 4))];
  c.options.weights.distance = chance(0.25) ? DistanceType::Topological : DistanceType::Euclidean;
  c.options.frameWeight = chance(0.2) ? uniform(0, 4) : 1.0f;
  c.exportOptions.targets = chance(0.5) ? TargetEncoding::Compressed : TargetEncoding::PerFrame;
  c.exportOptions.frameStep = integer(1, 3);
  c.exportOptions.normals = chance(0.8);
  c.exportOptions.handles = chance(0.3);
  c.exportOptions.maxError = std::vector<double>{1e-2, 1e-3, 1e-4}[std::size_t(integer(0, 2))];
  c.exportFile = "case" + std::to_string(k) + (chance(0.7) ? ".glb" : ".gltf");

  char text[256];
  std::snprintf(text, sizeof text, "case %d: %s x%g, %d handles [%s], %s, %s alpha %g, %zu tracks, frames %g..%g%s, %s %s", k,
                meshName.c_str(), double(meshScale), handles, kinds.c_str(), modeName(c.options.mode),
                distanceName(c.options.weights.distance), double(c.options.weights.alpha), c.clip.tracks.size(),
                c.clip.startFrame, c.clip.endFrame, c.clip.loop ? " loop" : "", targetEncodingName(c.exportOptions.targets),
                c.exportFile.c_str());
  c.description = text;
  return c;
}

bool allFinite(std::span<const Eigen::Vector3f> points) {
  for (const auto& p : points)
    if (!p.allFinite()) return false;
  return true;
}

/// Runs one case; returns "" or what went wrong. The export is left in `folder`.
std::string runCase(const SoakCase& c, const fs::path& folder, std::mt19937& random) {
  try {
    const Deformer deformer(c.mesh, c.rig.deformationHandles(), c.options);
    for (float w : deformer.weights().weights)
      if (!std::isfinite(w)) return "a weight is not finite";
    std::vector<Eigen::Vector3f> out(c.mesh.vertexCount());
    for (int f = 0; f < 3; ++f) {
      const double frame = std::uniform_real_distribution<double>(c.clip.startFrame - 3, c.clip.endFrame + 3)(random);
      const auto posed = poseRig(c.rig, sampleClip(c.clip, c.rig, frame));
      for (const auto& h : posed)
        if (!h.head.allFinite() || !h.tail.allFinite() || !h.rotation.allFinite()) return "a posed handle is not finite";
      deformer.deform(posed, out);
      if (!allFinite(out)) return "deform: a position is not finite at frame " + std::to_string(frame);
    }
    BakeOptions bake;
    bake.frameStep = c.exportOptions.frameStep;
    const BakedAnimation baked = bakeClip(deformer, c.rig, c.mesh.triangles, c.clip, bake);
    if (!allFinite(baked.positions)) return "bake: a position is not finite";
    if (!allFinite(baked.normals)) return "bake: a normal is not finite";
    const ExportReport report = exportGltf(c.mesh, deformer, c.rig, c.clip, folder / c.exportFile, c.exportOptions);
    if (!std::isfinite(report.maxError)) return "export: the error reached is not finite";
    if (!allFinite(loadMesh(folder / c.exportFile).positions)) return "export: the file reads back non-finite";
  } catch (const std::exception& e) {
    return std::string("threw: ") + e.what();
  }
  return "";
}

/// Validates `files` in one node process: the files with errors or warnings, with the report.
std::vector<std::string> validateBatch(const std::vector<fs::path>& files) {
  if (files.empty()) return {};
  std::string command = "node '" + (test::sourceDir() / "tools" / "validate-gltf.js").string() + "'";
  for (const auto& f : files) command += " '" + f.string() + "'";
  command += " 2>&1";
  FILE* pipe = popen(command.c_str(), "r");
  if (!pipe) return {"cannot run node"};
  std::string output;
  char buffer[4096];
  while (std::size_t n = std::fread(buffer, 1, sizeof buffer, pipe)) output.append(buffer, n);
  const int status = pclose(pipe);
  const int code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  if (code == 0) return {};
  const auto json = nlohmann::json::parse(output, nullptr, false);
  if (code != 1 || json.is_discarded())
    return {"the validator failed (exit " + std::to_string(code) + "): " + output.substr(0, 500)};
  std::vector<std::string> bad;
  const auto add = [&](const nlohmann::json& report, const std::string& file) {
    if (report.value("errors", 0) || report.value("warnings", 0)) bad.push_back(file + ": " + report.dump().substr(0, 600));
  };
  if (json.is_array())
    for (const auto& report : json) add(report, report.value("file", std::string("?")));
  else
    add(json, files[0].string());
  return bad;
}

TEST(Soak, RandomRigsAndClipsDeformBakeAndExportCleanly) {
  ASSERT_FALSE(soakMeshes().empty());
  const int cases = envInt("POSEMLS_SOAK_CASES", kShortCases);
  const unsigned seed = unsigned(envInt("POSEMLS_SOAK_SEED", 1));
  // Validate every export in the long run; in the short one, one in three (the validator
  // costs about as much as a case).
  const int validateEvery = envInt("POSEMLS_SOAK_VALIDATE_EVERY", std::getenv("POSEMLS_SOAK_CASES") ? 1 : 3);
  const fs::path folder = test::scratchDir("soak");
  std::mt19937 random(seed);
  const auto start = std::chrono::steady_clock::now();
  int passed = 0, validated = 0, invalid = 0;
  std::vector<std::string> failures;
  std::vector<fs::path> batch;
  const auto flush = [&] {
    for (const std::string& bad : validateBatch(batch)) {
      ++invalid;
      if (failures.size() < 20) failures.push_back("invalid export: " + bad);
    }
    validated += int(batch.size());
    for (const auto& f : batch) {
      fs::remove(f);
      fs::path bin = f;
      fs::remove(bin.replace_extension(".bin"));
      fs::remove(bin.replace_extension(".1.bin"));
    }
    batch.clear();
  };
  for (int k = 0; k < cases; ++k) {
    const SoakCase c = makeCase(seed, k);
    const std::string problem = runCase(c, folder, random);
    if (!problem.empty()) {
      if (failures.size() < 20) failures.push_back(c.description + ": " + problem);
      continue;
    }
    ++passed;
    if (k % validateEvery == 0) {
      batch.push_back(folder / c.exportFile);
      if (batch.size() >= 25) flush();
    } else {
      for (const auto& entry : fs::directory_iterator(folder))
        if (entry.path().stem().string() == fs::path(c.exportFile).stem().string() ||
            entry.path().filename().string().rfind(fs::path(c.exportFile).stem().string() + ".", 0) == 0)
          fs::remove(entry.path());
    }
    if (cases >= 1000 && (k + 1) % 500 == 0) std::printf("  soak: %d / %d cases, %d passed\n", k + 1, cases, passed);
  }
  flush();
  const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  std::printf(
      "  soak (seed %u): %d cases, %d passed (no NaN or Inf in weights, poses, deformations, bakes, exports); "
      "%d exports validated, %d invalid; %.1f s\n",
      seed, cases, passed, validated, invalid, seconds);
  for (const std::string& f : failures) ADD_FAILURE() << f;
  EXPECT_EQ(passed, cases);
  EXPECT_EQ(invalid, 0);
  fs::remove_all(folder);
}

// ---- the threaded evaluation (what the "tsan" preset runs) ------------------------------

/// Deform, weights (both distances), bake, compression and export on all cores agree with
/// one thread, and meshes load from several threads at once. Under ThreadSanitizer this
/// is the race check of every parallel loop in core.
TEST(Threaded, EvaluationOnAllCoresMatchesOneThread) {
  const Mesh mesh = test::gridMesh(48, 48, [](float s, float t) { return Eigen::Vector3f(s, t, 0.2f * std::sin(3 * s) * t); });
  Rig rig;
  rig.handles = {test::bone("a", {0.1f, 0.1f, 0}, {0.5f, 0.2f, 0}, -1), test::bone("b", {0.5f, 0.2f, 0}, {0.9f, 0.6f, 0}, 0),
                 test::point("c", {0.5f, 0.9f, 0}, 0), test::point("d", {0.9f, 0.9f, 0}, 1),
                 test::bone("e", {0.2f, 0.6f, 0}, {0.2f, 0.6f, 0}, 2)};
  const Clip clip = test::swingClip(rig, 9, 4, 40.0f, 2);
  for (const DistanceType distance : {DistanceType::Euclidean, DistanceType::Topological}) {
    DeformOptions one, all;
    one.threads = 1;
    one.weights.distance = all.weights.distance = distance;
    const Deformer single(mesh, rig.deformationHandles(), one), parallel(mesh, rig.deformationHandles(), all);
    EXPECT_EQ(single.weights().weights, parallel.weights().weights);
    EXPECT_EQ(single.weights().lambdas, parallel.weights().lambdas);
    for (const TransformMode mode :
         {TransformMode::Rigid, TransformMode::RigidFast, TransformMode::Similarity, TransformMode::Affine}) {
      Deformer a = single, b = parallel;
      a.setMode(mode);
      b.setMode(mode);
      std::vector<Eigen::Vector3f> outA(mesh.vertexCount()), outB(mesh.vertexCount());
      evaluateFrame(a, rig, clip, 3.5, outA);
      evaluateFrame(b, rig, clip, 3.5, outB);
      EXPECT_EQ(outA, outB) << modeName(mode);
    }
    const BakedAnimation baked = bakeClip(parallel, rig, mesh.triangles, clip);
    for (std::size_t f = 0; f < baked.frameCount(); ++f) {
      std::vector<Eigen::Vector3f> expected(mesh.vertexCount());
      evaluateFrame(single, rig, clip, baked.frames[f], expected);
      const auto at = baked.positionsAt(f);
      EXPECT_TRUE(std::equal(at.begin(), at.end(), expected.begin())) << "frame " << baked.frames[f];
    }
    const fs::path folder = test::scratchDir(std::string("threaded_") + distanceName(distance));
    GltfExportOptions options;
    options.targets = TargetEncoding::Compressed;
    const ExportReport report = exportGltf(mesh, parallel, rig, clip, folder / "a.glb", options);
    EXPECT_LE(report.maxError, report.errorBound * 1.0001);
  }
  // Loads from several threads at once (OpenMesh's readers are serialised inside).
  const fs::path folder = test::scratchDir("threaded_loads");
  saveMesh(mesh, folder / "a.obj");
  saveMesh(mesh, folder / "b.ply");
  std::vector<Mesh> loaded(4);
  {
    std::vector<std::jthread> threads;
    for (int t = 0; t < 4; ++t)
      threads.emplace_back([&, t] { loaded[std::size_t(t)] = loadMesh(folder / (t % 2 ? "b.ply" : "a.obj")); });
  }
  for (const Mesh& m : loaded) EXPECT_EQ(m.positions, mesh.positions);
}

}  // namespace
}  // namespace posemls
