// posemls-cli refuses, writing nothing and exiting non-zero, what used to wreck the user's
// files while exiting 0: NaN results, clip values the project cannot read back, an fps that
// merges keys, outputs that are the project's own inputs, an unrelated .bin beside a .gltf,
// an export too large to make; and two concurrent `key` commands never lose an edit silently.
// A FIFO as a JSON input fails at once instead of hanging.

#include <gtest/gtest.h>
#include <sys/stat.h>

#include <fstream>
#include <thread>

#include "cli_runner.h"
#include "posemls/base/atomic_file.h"
#include "posemls/mesh/mesh_io.h"
#include "posemls/project/project.h"
#include "test_meshes.h"

namespace posemls {
namespace {

namespace fs = std::filesystem;

std::string quoted(const fs::path& p) { return "'" + p.string() + "'"; }

class CliReliability : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = test::scratchDir("cli_reliability_" + std::string(::testing::UnitTest::GetInstance()->current_test_info()->name()));
    saveMesh(test::barMesh(4.0f, 0.25f, 20), dir_ / "bar.obj");
    writeRig("1", "0.2");
    project_ = dir_ / "bar.posemls";
    const auto r = test::runCli("new-project " + quoted(dir_ / "bar.obj") + " --rig " + quoted(dir_ / "bar.json") + " -o " +
                                quoted(project_));
    ASSERT_EQ(r.exitCode, 0) << r.output;
  }
  void writeRig(const std::string& x, const std::string& radius) {
    std::ofstream(dir_ / "bar.json") << R"({"format": "posemls-rig", "version": 1, "name": "bar", "handles": [
      {"name": "left", "type": "ellipsoid", "head": [0,0,0], "tail": [2,0,0], "radius": 0.2, "parent": null},
      {"name": "right", "type": "ellipsoid", "head": [)"
                                     << x << R"(,0,0], "tail": [4,0,0], "radius": )" << radius << R"(, "parent": "left"}]})";
  }
  test::CliResult run(const std::string& args) { return test::runCli(args); }
  std::string projectBytes() {
    std::ifstream in(project_, std::ios::binary);
    return std::string(std::istreambuf_iterator<char>(in), {});
  }
  fs::path dir_, project_;
};

TEST_F(CliReliability, NonFiniteDeformationFailsInsteadOfWritingNaN) {
  ASSERT_EQ(run("key " + quoted(project_) + " --handle right --frame 0 --scale 3e38").exitCode, 0);  // 4 x 3e38 overflows float
  const auto out = dir_ / "nan.obj";
  const auto r = run("sample " + quoted(project_) + " --frame 0 -o " + quoted(out));
  EXPECT_NE(r.exitCode, 0) << r.output;
  EXPECT_NE(r.output.find("finite"), std::string::npos) << r.output;
  EXPECT_FALSE(fs::exists(out));
  const auto e = run("export " + quoted(project_) + " -o " + quoted(dir_ / "nan.glb"));
  EXPECT_NE(e.exitCode, 0) << e.output;
  EXPECT_FALSE(fs::exists(dir_ / "nan.glb"));
}

TEST_F(CliReliability, ClipValuesBeyondWhatCanBeReadBackAreRefused) {
  for (int f = 0; f < 33; ++f)
    ASSERT_EQ(run("key " + quoted(project_) + " --handle right --frame " + std::to_string(f) + " --translate 0 0.01 0").exitCode,
              0);
  const std::string before = projectBytes();
  for (const std::string args :
       {"--fps 1e-6", "--fps 1e300", "--fps 1e-300", "--current-frame 1e300", "--end 1e9", "--start -1e300"}) {
    const auto r = run("clip " + quoted(project_) + " " + args);
    EXPECT_NE(r.exitCode, 0) << args << ": " << r.output;
    EXPECT_EQ(projectBytes(), before) << args;
  }
  EXPECT_NO_THROW(loadProject(project_));
  const auto fine = run("clip " + quoted(project_) + " --fps 30 --current-frame 12");
  EXPECT_EQ(fine.exitCode, 0) << fine.output;
  EXPECT_NE(run("key " + quoted(project_) + " --handle right --frame 1e300 --translate 0 1 0").exitCode, 0);
}

TEST_F(CliReliability, OutputsThatAreInputsOfTheProjectAreRefused) {
  const std::string projectBefore = projectBytes();
  std::ifstream in(dir_ / "bar.obj", std::ios::binary);
  const std::string meshBefore(std::istreambuf_iterator<char>(in), {});
  const std::string p = quoted(project_), mesh = quoted(dir_ / "bar.obj");
  for (const std::string& args :
       {"sample " + p + " --frame 0 -o " + mesh, "export " + p + " -o " + mesh, "export " + p + " -o " + p,
        "sample " + p + " --frame 0 -o " + quoted(dir_ / "." / "bar.obj")}) {
    const auto r = run(args);
    EXPECT_NE(r.exitCode, 0) << args << ": " << r.output;
    EXPECT_NE(r.output.find("an input of the project"), std::string::npos) << r.output;
  }
  std::ifstream check(dir_ / "bar.obj", std::ios::binary);
  EXPECT_EQ(std::string(std::istreambuf_iterator<char>(check), {}), meshBefore);
  EXPECT_EQ(projectBytes(), projectBefore);
}

TEST_F(CliReliability, GltfExportDoesNotOverwriteAnUnrelatedBin) {
  std::ofstream(dir_ / "out.bin") << "someone else's data";
  const auto r = run("export " + quoted(project_) + " -o " + quoted(dir_ / "out.gltf"));
  EXPECT_NE(r.exitCode, 0) << r.output;
  EXPECT_NE(r.output.find("not this .gltf's buffer"), std::string::npos) << r.output;
  std::ifstream in(dir_ / "out.bin");
  EXPECT_EQ(std::string(std::istreambuf_iterator<char>(in), {}), "someone else's data");
  // Exporting again over its own .gltf and .bin is still fine.
  fs::remove(dir_ / "out.bin");
  EXPECT_EQ(run("export " + quoted(project_) + " -o " + quoted(dir_ / "out.gltf")).exitCode, 0);
  EXPECT_EQ(run("export " + quoted(project_) + " -o " + quoted(dir_ / "out.gltf")).exitCode, 0);
}

TEST_F(CliReliability, ExportTooLargeIsRefusedBeforeStarting) {
  // 1e7 frames x 84 vertices x 12 bytes = 10 GB: refused at once, not at bad_alloc.
  ASSERT_EQ(run("clip " + quoted(project_) + " --end 10000000").exitCode, 0);
  const auto r = run("export " + quoted(project_) + " -o " + quoted(dir_ / "huge.glb"));
  EXPECT_NE(r.exitCode, 0) << r.output;
  EXPECT_NE(r.output.find("more than GLB's limit of 4 GiB"), std::string::npos) << r.output;
}

TEST_F(CliReliability, ConcurrentKeyCommandsNeverLoseAnEditSilently) {
  // Pairs of writers at once: each either lands its key or fails saying the file changed.
  for (int pair = 0; pair < 6; ++pair) {
    test::CliResult a, b;
    const std::string frameA = std::to_string(100 + 2 * pair), frameB = std::to_string(101 + 2 * pair);
    std::thread ta([&] { a = run("key " + quoted(project_) + " --handle right --frame " + frameA + " --translate 0 1 0"); });
    std::thread tb([&] { b = run("key " + quoted(project_) + " --handle left --frame " + frameB + " --translate 0 1 0"); });
    ta.join();
    tb.join();
    const Project p = loadProject(project_);
    const Clip& clip = p.clip();
    auto keyed = [&](const std::string& handle, const std::string& frame) {
      const auto it = clip.tracks.find(handle);
      if (it == clip.tracks.end()) return false;
      for (const auto& k : it->second.translation)
        if (k.frame == std::stod(frame)) return true;
      return false;
    };
    for (const auto& [result, handle, frame] : {std::tuple{&a, "right", frameA}, std::tuple{&b, "left", frameB}}) {
      if (result->exitCode == 0) EXPECT_TRUE(keyed(handle, frame)) << "exit 0 but the key at " << frame << " was lost";
      else
        EXPECT_NE(result->output.find("changed on disk since it was read"), std::string::npos) << result->output;
    }
  }
}

TEST_F(CliReliability, FifoAsARigFailsAtOnce) {
  const auto fifo = dir_ / "fifo.json";
  ASSERT_EQ(::mkfifo(fifo.c_str(), 0600), 0);
  // timeout(1) ends a hang after 10 s (exit 124) instead of stopping the suite.
  const std::string command = "timeout 10 '" + test::cliPath().string() + "' new-project " + quoted(dir_ / "bar.obj") +
                              " --rig " + quoted(fifo) + " -o " + quoted(dir_ / "x.posemls") + " 2>&1";
  FILE* pipe = popen(command.c_str(), "r");
  ASSERT_NE(pipe, nullptr);
  std::string output;
  char buffer[4096];
  while (const std::size_t n = std::fread(buffer, 1, sizeof buffer, pipe)) output.append(buffer, n);
  const int status = pclose(pipe);
  EXPECT_EQ(WEXITSTATUS(status), 1) << output;
  EXPECT_NE(output.find("not a regular file"), std::string::npos) << output;
  EXPECT_FALSE(fs::exists(dir_ / "x.posemls"));
}

}  // namespace
}  // namespace posemls
