// No data loss: every save (saveProject, saveMesh, saveRig, savePose, exportGltf as .glb
// and as .gltf + .bin) is cut off at random points, by the simulated full disk
// (setWriteFaultForTesting), by a real full disk (a small tmpfs, where one can be
// mounted) and by SIGKILL. Every time, the previous file is intact, byte for byte; after
// a failure no temporary file remains (after a kill the target is still one whole
// version). Fixed seeds.

#include <gtest/gtest.h>
#include <sched.h>
#include <signal.h>
#include <sys/mount.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <cstdlib>
#include <fstream>
#include <functional>
#include <map>
#include <random>
#include <sstream>
#include <thread>

#include "posemls/base/atomic_file.h"
#include "posemls/base/errors.h"
#include "posemls/export/gltf_export.h"
#include "posemls/mesh/mesh_io.h"
#include "posemls/mls/deformer.h"
#include "posemls/project/project.h"
#include "posemls/rig/rig_io.h"
#include "test_clips.h"
#include "test_handles.h"
#include "test_meshes.h"
#include "test_paths.h"

namespace posemls {
namespace {

namespace fs = std::filesystem;
using Snapshot = std::map<std::string, std::string>;  ///< file name -> bytes

std::string readBytes(const fs::path& path) {
  std::ifstream in(path, std::ios::binary);
  std::ostringstream bytes;
  bytes << in.rdbuf();
  return bytes.str();
}

/// Every file in `folder` with its bytes (temporary files included: they must not exist).
Snapshot snapshot(const fs::path& folder) {
  Snapshot files;
  for (const auto& entry : fs::directory_iterator(folder)) files[entry.path().filename().string()] = readBytes(entry.path());
  return files;
}

std::string names(const Snapshot& files) {
  std::string list;
  for (const auto& [name, bytes] : files) list += " " + name + " (" + std::to_string(bytes.size()) + " B)";
  return list;
}

struct FaultGuard {
  explicit FaultGuard(std::size_t bytes) { setWriteFaultForTesting(bytes); }
  ~FaultGuard() { setWriteFaultForTesting(std::nullopt); }
};

/// A small scene: a bar mesh, a three-handle rig, a clip, all deterministic.
struct Scene {
  Mesh mesh = test::barMesh(1.0f, 0.1f, 8);
  Rig rig;
  Scene() {
    rig.name = "bar";
    rig.handles = {test::bone("root", {0, 0, 0}, {0.5f, 0, 0}, -1), test::bone("tip", {0.5f, 0, 0}, {1, 0, 0}, 0),
                   test::point("end", {1, 0, 0}, 1)};
  }
  Project project(int variant) const {
    Project p;
    p.mesh.builtinFigure = true;
    p.mesh.figureResolution = 64 + variant;
    p.rig = rig;
    p.clips.push_back(test::swingClip(rig, 10 + 5 * variant, unsigned(variant)));
    p.currentFrame = variant;
    return p;
  }
};

/// Saves `writeOld` (no fault), then `writeNew` cut off at `cases` random byte counts
/// below `newBytes` (the largest file it writes): each attempt must throw E and leave the
/// folder exactly as it was. Finally `writeNew` succeeds and `check` reads it.
template <class E>
void sweepFaults(const std::string& name, const std::function<void(const fs::path&)>& writeOld,
                 const std::function<void(const fs::path&)>& writeNew, const std::function<void(const fs::path&)>& check,
                 int cases, unsigned seed) {
  SCOPED_TRACE(name);
  // The size of the new output, learnt from a write elsewhere.
  std::size_t newBytes = 0;
  {
    const fs::path probe = test::scratchDir("data_loss_probe_" + name);
    writeNew(probe);
    for (const auto& [file, bytes] : snapshot(probe)) newBytes = std::max(newBytes, bytes.size());
    fs::remove_all(probe);
  }
  ASSERT_GT(newBytes, 0u);
  const fs::path folder = test::scratchDir("data_loss_" + name);
  writeOld(folder);
  Snapshot before = snapshot(folder);
  ASSERT_FALSE(before.empty());
  std::mt19937 random(seed);
  std::uniform_int_distribution<std::size_t> at(0, newBytes - 1);
  int failures = 0;
  for (int c = 0; c < cases; ++c) {
    const std::size_t cut = c == 0 ? 0 : c == 1 ? newBytes - 1 : at(random);
    bool threw = false;
    {
      FaultGuard fault(cut);
      try {
        writeNew(folder);
      } catch (const E& e) {
        threw = true;
        EXPECT_NE(std::string(e.what()).find("(simulated)"), std::string::npos) << e.what();
      }
    }
    const Snapshot after = snapshot(folder);
    if (threw) {
      ++failures;
      EXPECT_EQ(after, before) << "cut after " << cut << " bytes: before" << names(before) << "; after" << names(after);
    } else {
      before = after;  // every file fitted below the cut: a complete new version
    }
  }
  EXPECT_GT(failures, cases / 2);
  writeNew(folder);
  check(folder);
}

TEST(DataLoss, InterruptedProjectSavesKeepThePreviousProject) {
  const Scene scene;
  sweepFaults<ProjectError>(
      "project", [&](const fs::path& f) { saveProject(scene.project(0), f / "shot.posemls"); },
      [&](const fs::path& f) { saveProject(scene.project(1), f / "shot.posemls"); },
      [&](const fs::path& f) { EXPECT_EQ(loadProject(f / "shot.posemls").currentFrame, 1.0); }, 60, 1);
}

TEST(DataLoss, InterruptedMeshSavesKeepThePreviousMesh) {
  const Mesh a = test::sphereMesh(12, 16), b = test::sphereMesh(20, 24, 2.0f);
  for (const char* extension : {".obj", ".ply"}) {
    const std::string file = std::string("mesh") + extension;
    sweepFaults<MeshIoError>(
        std::string("mesh_") + (extension + 1), [&](const fs::path& f) { saveMesh(a, f / file); },
        [&](const fs::path& f) { saveMesh(b, f / file); },
        [&](const fs::path& f) { EXPECT_EQ(loadMesh(f / file).vertexCount(), b.vertexCount()); }, 40, 2);
  }
}

TEST(DataLoss, InterruptedRigAndPoseSavesKeepThePreviousFile) {
  const Scene scene;
  Rig other = scene.rig;
  other.handles[1].radius = 0.2f;
  other.name = "other";
  sweepFaults<RigError>(
      "rig", [&](const fs::path& f) { saveRig(scene.rig, f / "rig.json"); },
      [&](const fs::path& f) { saveRig(other, f / "rig.json"); },
      [&](const fs::path& f) { EXPECT_EQ(loadRig(f / "rig.json").handles[1].radius, 0.2f); }, 40, 3);
  Pose pose = Pose::rest(scene.rig.handles.size());
  pose.locals[1].translation = {0.1f, 0.2f, 0.3f};
  sweepFaults<RigError>(
      "pose", [&](const fs::path& f) { savePose(Pose::rest(3), scene.rig, f / "pose.json"); },
      [&](const fs::path& f) { savePose(pose, scene.rig, f / "pose.json"); },
      [&](const fs::path& f) {
        EXPECT_TRUE(loadPose(f / "pose.json", scene.rig).locals[1].translation.isApprox(pose.locals[1].translation));
      },
      40, 4);
}

TEST(DataLoss, InterruptedExportsKeepThePreviousExport) {
  const Scene scene;
  DeformOptions options;
  options.threads = 2;
  const Deformer deformer(scene.mesh, scene.rig.deformationHandles(), options);
  const Clip oldClip = test::swingClip(scene.rig, 6, 5), newClip = test::swingClip(scene.rig, 9, 6);
  GltfExportOptions exportOptions;
  exportOptions.targets = TargetEncoding::PerFrame;
  for (const char* file : {"shot.glb", "shot.gltf"}) {
    // The .gltf case once lost data: the new .bin replaced the old one before the new JSON
    // was written, so a failure in between left the old JSON over the new buffer.
    sweepFaults<ExportError>(
        std::string("export_") + (std::string(file).substr(5)),
        [&](const fs::path& f) { exportGltf(scene.mesh, deformer, scene.rig, oldClip, f / file, exportOptions); },
        [&](const fs::path& f) { exportGltf(scene.mesh, deformer, scene.rig, newClip, f / file, exportOptions); },
        [&](const fs::path& f) {
          EXPECT_EQ(loadMesh(f / file).vertexCount(), scene.mesh.vertexCount());
          EXPECT_EQ(snapshot(f).size(), std::string(file).ends_with(".gltf") ? 2u : 1u) << names(snapshot(f));
        },
        30, 7);
  }
}

/// Alternate exports to one .gltf: each leaves exactly the .gltf and the buffer it uses.
TEST(DataLoss, RepeatedGltfExportsLeaveOneBufferBesideTheJson) {
  const Scene scene;
  const Deformer deformer(scene.mesh, scene.rig.deformationHandles());
  const fs::path folder = test::scratchDir("data_loss_gltf_repeat");
  for (int k = 0; k < 4; ++k) {
    const ExportReport report =
        exportGltf(scene.mesh, deformer, scene.rig, test::swingClip(scene.rig, 5 + k, unsigned(k)), folder / "a.gltf");
    ASSERT_EQ(report.files.size(), 2u);
    const Snapshot files = snapshot(folder);
    EXPECT_EQ(files.size(), 2u) << names(files);
    EXPECT_TRUE(files.count(report.files[1].filename().string()));
    EXPECT_EQ(loadMesh(folder / "a.gltf").vertexCount(), scene.mesh.vertexCount());
  }
}

// ---- SIGKILL at random points -------------------------------------------------------------

TEST(DataLoss, KilledProjectSavesLeaveOneWholeVersion) {
  const Scene scene;
  const fs::path folder = test::scratchDir("data_loss_kill");
  const fs::path file = folder / "shot.posemls";
  // Two versions, large enough (a long clip) that a save takes a while.
  std::vector<Project> versions = {scene.project(0), scene.project(1)};
  for (auto& p : versions) p.clips.push_back(test::swingClip(scene.rig, 2000, 9, 35.0f, 1));
  saveProject(versions[0], file);
  std::mt19937 random(11);
  std::uniform_int_distribution<int> delayUs(0, 30000);
  int kills = 0, leftovers = 0;
  for (int round = 0; round < 12; ++round) {
    const pid_t pid = fork();
    ASSERT_GE(pid, 0);
    if (pid == 0) {
      // The child saves the two versions in turn until it is killed (no OpenMP here).
      for (int k = 0;; ++k) saveProject(versions[std::size_t(k % 2)], file);
    }
    std::this_thread::sleep_for(std::chrono::microseconds(delayUs(random)));
    kill(pid, SIGKILL);
    int status = 0;
    waitpid(pid, &status, 0);
    kills += WIFSIGNALED(status);
    const Project loaded = loadProject(file);  // whole: one version or the other
    EXPECT_TRUE(loaded.currentFrame == 0.0 || loaded.currentFrame == 1.0);
    // A kill cannot clean up its temporary file: it is the only thing left behind.
    for (const auto& entry : fs::directory_iterator(folder))
      if (entry.path() != file) {
        EXPECT_NE(entry.path().filename().string().find(".tmp-"), std::string::npos) << entry.path();
        fs::remove(entry.path());
        ++leftovers;
      }
  }
  EXPECT_EQ(kills, 12);
  std::printf("  12 saves killed at random points: the project loaded every time (%d temporary files left by the kills)\n",
              leftovers);
}

// ---- a real full disk: a small tmpfs ------------------------------------------------------

/// Runs in a child process (the test below starts it): mounts a small tmpfs in a private
/// mount namespace, saves, fills the disk to random levels and saves again. Reports
/// through its exit code and stdout; skips when the namespace or the mount is refused.
TEST(DataLossTmpfsChild, SavesOnAFullTmpfs) {
  const char* dir = std::getenv("POSEMLS_DATA_LOSS_TMPFS");
  if (!dir) GTEST_SKIP() << "run by DataLoss.FullTmpfsKeepsThePreviousFiles";
  const fs::path folder = dir;
  if (unshare(CLONE_NEWNS) != 0 && unshare(CLONE_NEWUSER | CLONE_NEWNS) != 0)
    GTEST_SKIP() << "no mount namespace (" << std::strerror(errno) << ")";
  mount(nullptr, "/", nullptr, MS_REC | MS_PRIVATE, nullptr);
  if (mount("tmpfs", folder.c_str(), "tmpfs", 0, "size=256k") != 0)
    GTEST_SKIP() << "cannot mount a tmpfs (" << std::strerror(errno) << ")";
  const Scene scene;
  const Deformer deformer(scene.mesh, scene.rig.deformationHandles());
  const Mesh big = test::sphereMesh(60, 60);
  Project large = scene.project(1);
  large.clips.push_back(test::swingClip(scene.rig, 400, 3, 35.0f, 1));
  struct Case {
    std::string file;
    std::function<void()> writeOld, writeNew;
  };
  const std::vector<Case> cases = {
      {"shot.posemls", [&] { saveProject(scene.project(0), folder / "shot.posemls"); },
       [&] { saveProject(large, folder / "shot.posemls"); }},
      {"mesh.ply", [&] { saveMesh(test::sphereMesh(8, 8), folder / "mesh.ply"); }, [&] { saveMesh(big, folder / "mesh.ply"); }},
      {"rig.json", [&] { saveRig(scene.rig, folder / "rig.json"); },
       [&] {
         Rig many = scene.rig;
         for (int k = 0; k < 300; ++k) many.handles.push_back(test::point("p" + std::to_string(k), {0, float(k), 0}, 0));
         saveRig(many, folder / "rig.json");
       }},
      {"a.gltf", [&] { exportGltf(scene.mesh, deformer, scene.rig, test::swingClip(scene.rig, 4, 1), folder / "a.gltf"); },
       [&] {
         GltfExportOptions o;
         o.targets = TargetEncoding::PerFrame;
         exportGltf(big, Deformer(big, scene.rig.deformationHandles()), scene.rig, test::swingClip(scene.rig, 30, 2),
                    folder / "a.gltf", o);
       }},
  };
  std::mt19937 random(13);
  int failures = 0;
  for (const Case& c : cases) {
    for (const auto& entry : fs::directory_iterator(folder)) fs::remove_all(entry.path());
    c.writeOld();
    const Snapshot before = snapshot(folder);
    for (int round = 0; round < 8; ++round) {
      // Fill the disk up to a random level with a filler file, then try the bigger save.
      fs::remove(folder / "filler");
      const auto space = fs::space(folder);
      const std::size_t fill = std::uniform_int_distribution<std::size_t>(space.available / 2, space.available)(random);
      { std::ofstream(folder / "filler", std::ios::binary) << std::string(fill, 'x'); }
      bool threw = false;
      try {
        c.writeNew();
      } catch (const Error& e) {
        threw = true;
        EXPECT_NE(std::string(e.what()).find("No space left"), std::string::npos) << e.what();
      }
      fs::remove(folder / "filler");
      if (!threw) break;  // it fitted: nothing more to test at this level
      ++failures;
      EXPECT_EQ(snapshot(folder), before) << c.file << " after a full disk: " << names(snapshot(folder));
    }
  }
  // The .gltf case that lost data: room for the new buffer but not for the new JSON. The
  // buffer is written, the JSON fails: the old JSON must still have its old buffer.
  {
    for (const auto& entry : fs::directory_iterator(folder)) fs::remove_all(entry.path());
    GltfExportOptions o;
    o.targets = TargetEncoding::PerFrame;
    exportGltf(scene.mesh, deformer, scene.rig, test::swingClip(scene.rig, 4, 1), folder / "a.gltf", o);
    const Snapshot before = snapshot(folder);
    const fs::path probe = "/dev/shm/posemls-data-loss-probe";
    fs::create_directories(probe);
    const Clip clip = test::swingClip(scene.rig, 12, 2);
    exportGltf(scene.mesh, deformer, scene.rig, clip, probe / "a.gltf", o);
    const std::size_t binBytes = fs::file_size(probe / "a.bin"), jsonBytes = fs::file_size(probe / "a.gltf");
    fs::remove_all(probe);
    ASSERT_GT(jsonBytes, 4096u) << "the JSON must need more than the page left over";
    const auto space = fs::space(folder);
    const std::size_t room = (binBytes + 4095) / 4096 * 4096 + 4096;  // the buffer's pages and one more
    ASSERT_GT(space.available, room);
    { std::ofstream(folder / "filler", std::ios::binary) << std::string(space.available - room, 'x'); }
    std::string message;
    try {
      exportGltf(scene.mesh, deformer, scene.rig, clip, folder / "a.gltf", o);
    } catch (const Error& e) {
      message = e.what();
    }
    fs::remove(folder / "filler");
    EXPECT_NE(message.find("a.gltf': No space left"), std::string::npos) << "the JSON write should fail: " << message;
    EXPECT_EQ(snapshot(folder), before) << names(snapshot(folder));
    EXPECT_EQ(loadMesh(folder / "a.gltf").vertexCount(), scene.mesh.vertexCount());
    ++failures;
  }
  EXPECT_GT(failures, 8);
  std::printf("  %d saves hit a full 256 KB tmpfs; the previous files were intact every time\n", failures);
}

TEST(DataLoss, FullTmpfsKeepsThePreviousFiles) {
  const fs::path folder = test::scratchDir("data_loss_tmpfs");
  // The child runs this binary's DataLossTmpfsChild test with the folder in its environment.
  const std::string command = "POSEMLS_DATA_LOSS_TMPFS='" + folder.string() + "' /proc/" + std::to_string(getpid()) +
                              "/exe --gtest_filter=DataLossTmpfsChild.* 2>&1";
  FILE* pipe = popen(command.c_str(), "r");
  ASSERT_NE(pipe, nullptr);
  std::string output;
  char buffer[4096];
  while (std::size_t n = std::fread(buffer, 1, sizeof buffer, pipe)) output.append(buffer, n);
  const int status = pclose(pipe);
  if (output.find("[  SKIPPED ]") != std::string::npos) {
    const auto reason = output.find("Skipped");
    GTEST_SKIP() << "no small tmpfs on this machine: " << output.substr(reason == std::string::npos ? 0 : reason, 200);
  }
  EXPECT_TRUE(WIFEXITED(status) && WEXITSTATUS(status) == 0) << output;
  const auto report = output.find("saves hit a full");
  if (report != std::string::npos) std::printf(" %s", output.substr(report - 4, output.find('\n', report) - report + 5).c_str());
}

}  // namespace
}  // namespace posemls
