// writeFileAtomically's housekeeping and lost-update check: temporary files a killed writer
// left behind (our own naming, a pid that no longer runs) are removed on the next write of
// the same target, others' are kept; a write given the hash of what it read refuses when
// the file changed meanwhile, and two guarded writers at once never both pass.

#include <gtest/gtest.h>
#include <sys/wait.h>
#include <unistd.h>

#include <atomic>
#include <fstream>
#include <thread>

#include "posemls/base/atomic_file.h"
#include "posemls/base/errors.h"
#include "test_paths.h"

namespace posemls {
namespace {

namespace fs = std::filesystem;

std::string read(const fs::path& path) {
  std::ifstream in(path, std::ios::binary);
  return std::string(std::istreambuf_iterator<char>(in), {});
}

/// A pid that has exited: a child reaped at once.
pid_t deadPid() {
  const pid_t child = ::fork();
  if (child == 0) ::_exit(0);
  ::waitpid(child, nullptr, 0);
  return child;
}

TEST(AtomicFileGuard, StaleTemporariesOfDeadWritersAreRemoved) {
  const auto dir = test::scratchDir("atomic_stale");
  const fs::path target = dir / "scene.glb";
  const fs::path stale = dir / (".scene.glb.tmp-" + std::to_string(deadPid()) + "-0-123");
  const fs::path live = dir / (".scene.glb.tmp-" + std::to_string(::getppid()) + "-0-456");  // a running process
  const fs::path other = dir / (".other.glb.tmp-" + std::to_string(deadPid()) + "-0-789");   // another target
  const fs::path unrelated = dir / ".scene.glb.tmp-notapid";
  for (const fs::path& p : {stale, live, other, unrelated}) std::ofstream(p) << "partial";
  writeFileAtomically(target, "new");
  EXPECT_EQ(read(target), "new");
  EXPECT_FALSE(fs::exists(stale));
  EXPECT_TRUE(fs::exists(live));
  EXPECT_TRUE(fs::exists(other));
  EXPECT_TRUE(fs::exists(unrelated));
}

TEST(AtomicFileGuard, WriteRefusesWhenTheFileChangedSinceItWasRead) {
  const auto dir = test::scratchDir("atomic_guard");
  const fs::path target = dir / "p.posemls";
  writeFileAtomically(target, "version 1");
  const std::string readHash = currentContentHash(target);
  writeFileAtomically(target, "version 2 by someone else");
  try {
    writeFileAtomically(target, "my version", readHash);
    FAIL() << "no error";
  } catch (const Error& e) {
    EXPECT_EQ(std::string(e.what()),
              "cannot write '" + target.string() +
                  "': the file changed on disk since it was read (another program wrote it); nothing was written");
  }
  EXPECT_EQ(read(target), "version 2 by someone else");
  writeFileAtomically(target, "my version", currentContentHash(target));
  EXPECT_EQ(read(target), "my version");
  // "" stands for no file: creating succeeds once, then the file is there.
  const fs::path fresh = dir / "fresh.posemls";
  EXPECT_EQ(currentContentHash(fresh), "");
  writeFileAtomically(fresh, "a", std::string());
  EXPECT_THROW(writeFileAtomically(fresh, "b", std::string()), Error);
  EXPECT_EQ(read(fresh), "a");
}

TEST(AtomicFileGuard, TwoGuardedWritersNeverBothPass) {
  const auto dir = test::scratchDir("atomic_guard_race");
  const fs::path target = dir / "p.posemls";
  for (int round = 0; round < 20; ++round) {
    writeFileAtomically(target, "base " + std::to_string(round));
    const std::string readHash = currentContentHash(target);
    int passed = 0;
    std::atomic<int> ok{0};
    std::thread a([&] {
      try {
        writeFileAtomically(target, "a", readHash);
        ++ok;
      } catch (const Error&) {}
    });
    std::thread b([&] {
      try {
        writeFileAtomically(target, "b", readHash);
        ++ok;
      } catch (const Error&) {}
    });
    a.join();
    b.join();
    passed = ok;
    EXPECT_EQ(passed, 1) << "round " << round;
  }
}

}  // namespace
}  // namespace posemls
