// Tests of writeFileAtomically: the old file survives every failure, no temporary is left.

#include <gtest/gtest.h>
#include <sys/stat.h>

#include <fstream>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include "posemls/base/atomic_file.h"
#include "posemls/base/errors.h"
#include "posemls/mesh/mesh_io.h"
#include "test_paths.h"

namespace fs = std::filesystem;

namespace {

std::string readText(const fs::path& path) {
  std::ifstream in(path, std::ios::binary);
  std::ostringstream text;
  text << in.rdbuf();
  return text.str();
}

std::size_t filesIn(const fs::path& folder) {
  return static_cast<std::size_t>(std::distance(fs::directory_iterator(folder), fs::directory_iterator()));
}

/// Turns the simulated full disk off however the test ends.
struct FaultGuard {
  explicit FaultGuard(std::size_t bytes) { posemls::setWriteFaultForTesting(bytes); }
  ~FaultGuard() { posemls::setWriteFaultForTesting(std::nullopt); }
};

/// The message of the posemls::Error `write` throws (a failure if none).
template <typename Write>
std::string errorOf(Write write) {
  try {
    write();
  } catch (const posemls::Error& e) {
    return e.what();
  }
  ADD_FAILURE() << "no posemls::Error thrown";
  return {};
}

}  // namespace

TEST(AtomicFile, WritesANewFile) {
  const fs::path folder = posemls::test::scratchDir("atomic_new");
  posemls::writeFileAtomically(folder / "a.txt", "hello\n");
  EXPECT_EQ(readText(folder / "a.txt"), "hello\n");
  EXPECT_EQ(filesIn(folder), 1u);  // no temporary left
  posemls::writeFileAtomically(folder / "empty.txt", "");
  EXPECT_TRUE(fs::exists(folder / "empty.txt"));
  EXPECT_EQ(fs::file_size(folder / "empty.txt"), 0u);
}

// Issue 37: a rename over a link would replace it by a file and leave its target stale.
TEST(AtomicFile, ThroughASymlinkItWritesTheTargetAndKeepsTheLink) {
  const fs::path folder = posemls::test::scratchDir("atomic_symlink");
  fs::create_directories(folder / "real");
  posemls::writeFileAtomically(folder / "real" / "p.txt", "old\n");
  fs::create_symlink("real/p.txt", folder / "link.txt");
  fs::create_symlink("link.txt", folder / "chain.txt");
  posemls::writeFileAtomically(folder / "chain.txt", "new\n", posemls::currentContentHash(folder / "chain.txt"));
  EXPECT_TRUE(fs::is_symlink(folder / "chain.txt"));
  EXPECT_TRUE(fs::is_symlink(folder / "link.txt"));
  EXPECT_EQ(readText(folder / "real" / "p.txt"), "new\n");
  EXPECT_EQ(filesIn(folder / "real"), 2u) << "the file and its lock, no temporary";
  // A dangling link: its target is created, the link kept.
  fs::create_symlink("real/q.txt", folder / "dangling.txt");
  posemls::writeFileAtomically(folder / "dangling.txt", "q\n");
  EXPECT_TRUE(fs::is_symlink(folder / "dangling.txt"));
  EXPECT_EQ(readText(folder / "real" / "q.txt"), "q\n");
  // A loop is an error naming the file, nothing written.
  fs::create_symlink("loop_b.txt", folder / "loop_a.txt");
  fs::create_symlink("loop_a.txt", folder / "loop_b.txt");
  EXPECT_THROW(posemls::writeFileAtomically(folder / "loop_a.txt", "x"), posemls::Error);
}

TEST(AtomicFile, ReplacesAnExistingFileAndKeepsItsPermissions) {
  const fs::path folder = posemls::test::scratchDir("atomic_replace");
  const fs::path path = folder / "a.txt";
  posemls::writeFileAtomically(path, std::string(10000, 'x'));
  ASSERT_EQ(::chmod(path.c_str(), 0640), 0);
  posemls::writeFileAtomically(path, "short");
  EXPECT_EQ(readText(path), "short");
  struct stat info {};
  ASSERT_EQ(::stat(path.c_str(), &info), 0);
  EXPECT_EQ(info.st_mode & 0777, 0640u);
  EXPECT_EQ(filesIn(folder), 1u);
}

TEST(AtomicFile, FullDiskLeavesTheOldFileIntact) {
  const fs::path folder = posemls::test::scratchDir("atomic_full_disk");
  const fs::path path = folder / "keep.txt";
  const std::string old = "the previous version\n";
  posemls::writeFileAtomically(path, old);
  for (const std::size_t limit : {std::size_t{0}, std::size_t{1}, std::size_t{4095}, std::size_t{4096}}) {
    SCOPED_TRACE(limit);
    FaultGuard fault(limit);
    const std::string message = errorOf([&] { posemls::writeFileAtomically(path, std::string(100000, 'n')); });
    EXPECT_NE(message.find("cannot write '" + path.string() + "': "), std::string::npos) << message;
    EXPECT_NE(message.find("No space left on device"), std::string::npos) << message;
    EXPECT_EQ(readText(path), old);
    EXPECT_EQ(filesIn(folder), 1u);  // the temporary was removed
  }
  // Within the limit, and after the fault is turned off, writes succeed.
  {
    FaultGuard fault(100);
    posemls::writeFileAtomically(path, "fits");
    EXPECT_EQ(readText(path), "fits");
  }
  posemls::writeFileAtomically(path, std::string(100000, 'n'));
  EXPECT_EQ(readText(path).size(), 100000u);
}

TEST(AtomicFile, FullDiskDuringSaveMeshKeepsTheOldMesh) {
  const fs::path folder = posemls::test::scratchDir("atomic_save_mesh");
  const auto cube = posemls::loadMesh(posemls::test::dataDir() / "meshes" / "cube_quads.obj");
  for (const char* name : {"cube.obj", "cube.ply"}) {
    SCOPED_TRACE(name);
    posemls::saveMesh(cube, folder / name);
    const std::string before = readText(folder / name);
    posemls::Mesh moved = cube;
    for (auto& p : moved.positions) p.x() += 1.0f;
    FaultGuard fault(50);
    try {
      posemls::saveMesh(moved, folder / name);
      ADD_FAILURE() << "saveMesh did not throw";
    } catch (const posemls::MeshIoError& e) {
      EXPECT_NE(std::string(e.what()).find(name), std::string::npos) << e.what();
    }
    posemls::setWriteFaultForTesting(std::nullopt);
    EXPECT_EQ(readText(folder / name), before);
    EXPECT_EQ(posemls::loadMesh(folder / name).positions, cube.positions);
  }
  EXPECT_EQ(filesIn(folder), 2u);
}

TEST(AtomicFile, FailuresNameThePathAndTheReason) {
  const fs::path folder = posemls::test::scratchDir("atomic_errors");
  const fs::path missing = folder / "no" / "such" / "folder" / "a.txt";
  std::string message = errorOf([&] { posemls::writeFileAtomically(missing, "x"); });
  EXPECT_EQ(message, "cannot write '" + missing.string() + "': No such file or directory");
  fs::create_directories(folder / "a_folder");
  message = errorOf([&] { posemls::writeFileAtomically(folder / "a_folder", "x"); });
  EXPECT_NE(message.find("cannot write '" + (folder / "a_folder").string() + "': "), std::string::npos) << message;
  EXPECT_TRUE(fs::is_directory(folder / "a_folder"));
  EXPECT_EQ(filesIn(folder), 1u);  // "no" was never created, no temporary is left
}

TEST(AtomicFile, ConcurrentWritersLeaveOneCompleteVersion) {
  const fs::path folder = posemls::test::scratchDir("atomic_concurrent");
  const fs::path path = folder / "shared.txt";
  std::vector<std::thread> writers;
  for (int w = 0; w < 4; ++w)
    writers.emplace_back([&, w] {
      for (int k = 0; k < 20; ++k) posemls::writeFileAtomically(path, std::string(5000, static_cast<char>('a' + w)));
    });
  for (auto& writer : writers) writer.join();
  const std::string text = readText(path);
  ASSERT_EQ(text.size(), 5000u);
  EXPECT_EQ(text, std::string(5000, text[0]));
  EXPECT_EQ(filesIn(folder), 1u);
}
