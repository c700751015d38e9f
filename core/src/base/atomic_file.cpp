// Atomic file writes (POSIX): temporary file beside the target, fsync, rename.

#include "posemls/base/atomic_file.h"

#include <fcntl.h>
#include <sys/file.h>
#include <sys/stat.h>
#include <unistd.h>

#include <atomic>
#include <cerrno>
#include <csignal>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <limits>
#include <random>
#include <string>

#include "posemls/base/errors.h"

namespace posemls {
namespace {

constexpr std::size_t kNoFault = std::numeric_limits<std::size_t>::max();

/// Bytes the next writes may put into a file before failing (kNoFault: no limit).
std::atomic<std::size_t> gWriteFault{kNoFault};

[[noreturn]] void fail(const std::filesystem::path& path, const std::string& reason) {
  throw Error("cannot write '" + path.string() + "': " + reason);
}

std::string errnoText(int error) { return std::strerror(error); }

/// A name for the temporary file, unique per process, call and attempt:
/// ".<name>.tmp-<pid>-<counter>-<random>" in the target's folder.
std::filesystem::path temporaryPath(const std::filesystem::path& path) {
  static std::atomic<unsigned long> counter{0};
  thread_local std::mt19937_64 random{std::random_device{}()};
  std::string name(1, '.');
  name.append(path.filename().string());
  name.append(".tmp-");
  name.append(std::to_string(::getpid()));
  name.append("-");
  name.append(std::to_string(counter.fetch_add(1)));
  name.append("-");
  name.append(std::to_string(random() % 1000000007ULL));
  return path.parent_path() / name;
}

/// Removes temporary files of ours for `path` that a killed process left behind: the name
/// carries the writer's pid, and a pid that no longer runs cannot finish its rename. Temps
/// of running processes (this one included) are left alone; failures are ignored.
void removeStaleTemporaries(const std::filesystem::path& path) {
  const std::string prefix = "." + path.filename().string() + ".tmp-";
  const std::filesystem::path folder = path.parent_path().empty() ? std::filesystem::path(".") : path.parent_path();
  std::error_code error;
  for (std::filesystem::directory_iterator it(folder, error), end; !error && it != end; it.increment(error)) {
    const std::string name = it->path().filename().string();
    if (name.size() <= prefix.size() || name.compare(0, prefix.size(), prefix) != 0) continue;
    char* rest = nullptr;
    const long pid = std::strtol(name.c_str() + prefix.size(), &rest, 10);
    if (pid <= 0 || rest == nullptr || *rest != '-' || pid == ::getpid()) continue;
    if (::kill(static_cast<pid_t>(pid), 0) != 0 && errno == ESRCH) ::unlink(it->path().c_str());
  }
}

/// Holds an exclusive flock on "<folder>/.<name>.lock" (created if missing) while alive,
/// so that a check of the target and the rename over it are one step for every writer.
class TargetLock {
 public:
  explicit TargetLock(const std::filesystem::path& path) {
    const std::filesystem::path lock = path.parent_path() / ("." + path.filename().string() + ".lock");
    fd_ = ::open(lock.c_str(), O_RDWR | O_CREAT | O_CLOEXEC, 0666);
    if (fd_ < 0) fail(path, "cannot create the lock file '" + lock.string() + "': " + errnoText(errno));
    while (::flock(fd_, LOCK_EX) != 0)
      if (errno != EINTR) fail(path, "cannot lock '" + lock.string() + "': " + errnoText(errno));
  }
  TargetLock(const TargetLock&) = delete;
  TargetLock& operator=(const TargetLock&) = delete;
  ~TargetLock() { ::close(fd_); }  // closing releases the lock

 private:
  int fd_ = -1;
};

/// Closes the descriptor and removes the temporary file unless released.
class TemporaryFile {
 public:
  TemporaryFile(int fd, std::filesystem::path path) : fd_(fd), path_(std::move(path)) {}
  TemporaryFile(const TemporaryFile&) = delete;
  TemporaryFile& operator=(const TemporaryFile&) = delete;
  ~TemporaryFile() {
    if (fd_ >= 0) ::close(fd_);
    if (!released_) ::unlink(path_.c_str());
  }
  int fd() const { return fd_; }
  const std::filesystem::path& path() const { return path_; }
  /// Closes the descriptor; returns 0 or the errno of a failed close.
  int close() {
    const int result = ::close(fd_);
    fd_ = -1;
    return result == 0 ? 0 : errno;
  }
  void release() { released_ = true; }

 private:
  int fd_;
  std::filesystem::path path_;
  bool released_ = false;
};

}  // namespace

void setWriteFaultForTesting(std::optional<std::size_t> bytes) { gWriteFault = bytes.value_or(kNoFault); }

std::string currentContentHash(const std::filesystem::path& path) {
  const int fd = ::open(path.c_str(), O_RDONLY | O_NONBLOCK | O_CLOEXEC);
  if (fd < 0) {
    if (errno == ENOENT) return {};
    throw Error("cannot read '" + path.string() + "': " + errnoText(errno));
  }
  struct stat info {};
  std::uint64_t hash = 0xcbf29ce484222325ull;  // FNV-1a 64
  if (::fstat(fd, &info) == 0 && S_ISREG(info.st_mode)) {
    char buffer[1 << 16];
    for (ssize_t n; (n = ::read(fd, buffer, sizeof buffer)) != 0;) {
      if (n < 0 && errno == EINTR) continue;
      if (n < 0) {
        ::close(fd);
        throw Error("cannot read '" + path.string() + "': " + errnoText(errno));
      }
      for (ssize_t i = 0; i < n; ++i) hash = (hash ^ std::uint8_t(buffer[i])) * 0x100000001b3ull;
    }
  }
  ::close(fd);
  char text[32];
  std::snprintf(text, sizeof text, "fnv1a64:%016llx", static_cast<unsigned long long>(hash));
  return text;
}

void writeFileAtomically(const std::filesystem::path& path, std::string_view bytes) {
  writeFileAtomically(path, bytes, std::nullopt);
}

namespace {

/// The file a symlink (or a chain of them) names; `path` itself when it is no link. A
/// rename over the link would replace the link by a file and leave its target stale.
std::filesystem::path followLinks(const std::filesystem::path& path) {
  std::filesystem::path at = path;
  std::error_code error;
  for (int hops = 0; std::filesystem::is_symlink(at, error); ++hops) {
    if (hops >= 40) fail(path, "too many levels of symbolic links");
    const std::filesystem::path next = std::filesystem::read_symlink(at, error);
    if (error) fail(path, error.message());
    at = next.is_absolute() ? next : at.parent_path() / next;
  }
  return at;
}

}  // namespace

void writeFileAtomically(const std::filesystem::path& given, std::string_view bytes, const std::optional<std::string>& readHash) {
  if (given.empty() || !given.has_filename()) fail(given, "not a file name");
  // Through a symlink: its target is written (beside it, atomically), the link kept.
  const std::filesystem::path path = followLinks(given);
  if (!path.has_filename()) fail(given, "not a file name");
  removeStaleTemporaries(path);

  // Create the temporary file; retry on the (unlikely) clash of names.
  int fd = -1;
  std::filesystem::path temporary;
  for (int attempt = 0; attempt < 100 && fd < 0; ++attempt) {
    temporary = temporaryPath(path);
    fd = ::open(temporary.c_str(), O_WRONLY | O_CREAT | O_EXCL | O_CLOEXEC, 0666);
    if (fd < 0 && errno != EEXIST) fail(path, errnoText(errno));
  }
  if (fd < 0) fail(path, "cannot create a unique temporary file");
  TemporaryFile file(fd, temporary);

  // Keep the permissions of the file being replaced.
  struct stat existing {};
  if (::stat(path.c_str(), &existing) == 0 && S_ISREG(existing.st_mode)) (void)::fchmod(file.fd(), existing.st_mode & 07777);

  const std::size_t limit = gWriteFault.load();
  std::size_t written = 0;
  while (written < bytes.size()) {
    if (written >= limit) fail(path, errnoText(ENOSPC) + " (simulated)");
    const std::size_t chunk = std::min(bytes.size() - written, limit - written);
    const ssize_t n = ::write(file.fd(), bytes.data() + written, chunk);
    if (n < 0) {
      if (errno == EINTR) continue;
      fail(path, errnoText(errno));
    }
    written += static_cast<std::size_t>(n);
  }
  if (::fsync(file.fd()) != 0) fail(path, errnoText(errno));
  if (const int error = file.close(); error != 0) fail(path, errnoText(error));
  {
    // Lost-update check: the target must still be what the writer read, up to the rename.
    std::optional<TargetLock> lock;
    if (readHash) {
      lock.emplace(path);
      if (currentContentHash(path) != *readHash)
        fail(path, "the file changed on disk since it was read (another program wrote it); nothing was written");
    }
    if (::rename(file.path().c_str(), path.c_str()) != 0) fail(path, errnoText(errno));
  }
  file.release();

  // Make the rename itself durable; a failure here does not undo the write.
  const std::filesystem::path folder = path.parent_path().empty() ? std::filesystem::path(".") : path.parent_path();
  const int dir = ::open(folder.c_str(), O_RDONLY | O_DIRECTORY | O_CLOEXEC);
  if (dir >= 0) {
    ::fsync(dir);
    ::close(dir);
  }
}

}  // namespace posemls
