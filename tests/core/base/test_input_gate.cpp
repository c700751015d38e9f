// The input gate (base/input_file.h): every file the program reads, a FIFO or /dev/zero
// is refused at once with "not a regular file" (they used to hang every JSON loader and
// the project's mesh check), a JSON file too large or not JSON from its first byte is
// refused before it is read whole. Each case runs on a thread with a short timeout, so a
// hang fails the test instead of stopping the suite.

#include <gtest/gtest.h>
#include <sys/resource.h>
#include <sys/stat.h>
#include <unistd.h>

#include <chrono>
#include <cstdlib>
#include <fstream>
#include <functional>
#include <future>
#include <memory>
#include <thread>

#include "posemls/base/errors.h"
#include "posemls/base/input_file.h"
#include "posemls/mesh/mesh_io.h"
#include "posemls/project/project.h"
#include "posemls/project/project_mesh.h"
#include "posemls/rig/rig_io.h"
#include "test_paths.h"

namespace posemls {
namespace {

namespace fs = std::filesystem;

/// Runs `load` on a detached thread; returns its error message, or "(hung)" after 5 s
/// (the thread is left blocked: the process exits around it), or "(no error)".
std::string errorWithin5s(std::function<void()> load) {
  auto result = std::make_shared<std::promise<std::string>>();
  auto future = result->get_future();
  std::thread([load = std::move(load), result] {
    try {
      load();
      result->set_value("(no error)");
    } catch (const std::exception& e) {
      result->set_value(e.what());
    }
  }).detach();
  if (future.wait_for(std::chrono::seconds(5)) != std::future_status::ready) return "(hung)";
  return future.get();
}

bool contains(const std::string& text, const std::string& part) { return text.find(part) != std::string::npos; }

class InputGate : public ::testing::Test {
 protected:
  void SetUp() override {
    // One folder per test: ctest runs them as parallel processes, and scratchDir empties it.
    dir_ = test::scratchDir(std::string("input_gate_") + ::testing::UnitTest::GetInstance()->current_test_info()->name());
    rig_ = loadRig(test::sourceDir() / "rigs" / "armadillo.json");
  }
  fs::path fifo(const std::string& name) {
    const fs::path path = dir_ / name;
    EXPECT_EQ(::mkfifo(path.c_str(), 0600), 0);
    return path;
  }
  /// Every loader the program has for `path`, each with its error (or "(hung)").
  std::vector<std::pair<std::string, std::string>> everyLoader(const fs::path& path) {
    return {{"mesh", errorWithin5s([path] { loadMesh(path); })},
            {"rig", errorWithin5s([path] { loadRig(path); })},
            {"pose", errorWithin5s([path, rig = rig_] { loadPose(path, rig); })},
            {"project", errorWithin5s([path] { loadProject(path); })},
            {"hash", errorWithin5s([path] { fileContentHash(path); })}};
  }
  fs::path dir_;
  Rig rig_;
};

TEST_F(InputGate, FifoIsRefusedByEveryLoaderAtOnce) {
  for (const std::string name : {"a.obj", "a.ply", "a.off", "a.stl", "a.glb", "a.gltf", "a.json", "a.posemls"}) {
    const fs::path path = fifo(name);
    for (const auto& [loader, error] : everyLoader(path))
      EXPECT_TRUE(contains(error, "not a regular file")) << name << " as " << loader << ": " << error;
  }
}

TEST_F(InputGate, DevZeroIsRefusedByEveryLoaderAtOnce) {
  for (const auto& [loader, error] : everyLoader("/dev/zero"))
    EXPECT_TRUE(contains(error, "not a regular file")) << loader << ": " << error;
}

TEST_F(InputGate, ProjectWhoseMeshIsAFifoOrDevZeroFailsAtOnce) {
  const fs::path mesh = dir_ / "mesh.obj";
  std::ofstream(mesh) << "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\n";
  const fs::path projectPath = dir_ / "p.posemls";
  Project project = newProject(mesh, rig_, projectPath);
  saveProject(project, projectPath);
  fs::remove(mesh);
  fifo("mesh.obj");
  for (const fs::path& target : {fs::path("mesh.obj"), fs::path("/dev/zero")}) {
    project.mesh.path = target.string();
    const std::string check = errorWithin5s([&] { checkProjectMesh(project, projectPath); });
    EXPECT_TRUE(contains(check, "not a regular file")) << target << ": " << check;
    const std::string load = errorWithin5s([&] { loadProjectMesh(project, projectPath); });
    EXPECT_TRUE(contains(load, "not a regular file")) << target << ": " << load;
    const std::string anyway = errorWithin5s([&] { loadProjectMesh(project, projectPath, /*acceptChanged=*/true); });
    EXPECT_TRUE(contains(anyway, "not a regular file")) << target << ": " << anyway;
  }
}

TEST_F(InputGate, JsonThatStartsWithBinaryIsRefusedFromItsFirstByte) {
  const fs::path path = dir_ / "zeros.json";
  std::ofstream(path, std::ios::binary) << std::string(64, '\0');
  EXPECT_EQ(errorWithin5s([&] { loadRig(path); }), "rig 'zeros.json': not a JSON file (it starts with byte 0x00)");
  EXPECT_EQ(errorWithin5s([&] { loadProject(path); }), "project 'zeros.json': not a JSON file (it starts with byte 0x00)");
}

TEST_F(InputGate, JsonLargerThanTheLimitIsRefusedBeforeReading) {
  // Sparse: costs no disk and, if it were read, 256 MB of memory.
  const fs::path path = dir_ / "huge.json";
  std::ofstream(path) << "{";
  fs::resize_file(path, kMaxJsonFileBytes + 1);
  const std::string expected = "the file is " + std::to_string(kMaxJsonFileBytes + 1) + " bytes, more than the limit of " +
                               std::to_string(kMaxJsonFileBytes) + " bytes";
  EXPECT_EQ(errorWithin5s([&] { loadRig(path); }), "rig 'huge.json': " + expected);
  EXPECT_EQ(errorWithin5s([&] { loadProject(path); }), "project 'huge.json': " + expected);
}

/// Peak resident memory so far, in KB.
long peakRssKb() {
  rusage usage{};
  getrusage(RUSAGE_SELF, &usage);
  return usage.ru_maxrss;
}

// A 2 GB file of zeros under every mesh and JSON name: refused from its first bytes, without
// reading it whole (it used to cost 2.1 GB resident for a mesh name and 4.2 GB for JSON).
TEST_F(InputGate, LargeFileOfZerosCostsNoMemory) {
  if (!std::getenv("POSEMLS_LARGE_TESTS")) GTEST_SKIP() << "set POSEMLS_LARGE_TESTS=1 to run";
  const long before = peakRssKb();
  for (const std::string name : {"z.obj", "z.ply", "z.off", "z.stl", "z.glb", "z.gltf", "z.json", "z.posemls"}) {
    const fs::path path = dir_ / name;
    std::ofstream(path).close();
    fs::resize_file(path, std::uintmax_t{2} << 30);
    const std::string error = errorWithin5s([&] {
      if (name.ends_with(".json")) loadRig(path);
      else if (name.ends_with(".posemls"))
        loadProject(path);
      else
        loadMesh(path);
    });
    EXPECT_FALSE(contains(error, "(hung)") || contains(error, "(no error)")) << name << ": " << error;
    EXPECT_LT(peakRssKb() - before, 64 * 1024) << name << ": " << error;
    fs::remove(path);
  }
}

}  // namespace
}  // namespace posemls
