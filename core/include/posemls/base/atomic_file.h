#pragma once
// Atomic file writes: a crash or a full disk never leaves a half-written file behind,
// and never destroys the previous version of the file.

#include <cstddef>
#include <filesystem>
#include <optional>
#include <string>
#include <string_view>

namespace posemls {

/// Writes `bytes` to `path` atomically: into a temporary file in the same folder,
/// flushed and fsync'ed, then renamed over `path`. On any failure the temporary file
/// is removed, `path` is left as it was, and posemls::Error is thrown with a message
/// "cannot write '<path>': <reason>".
/// Through a symlink (or a chain) the file it names is written so, and the link stays.
/// Temporary files of this naming (".<name>.tmp-<pid>-...") that a killed writer left
/// beside `path` are removed first, when their pid no longer runs.
void writeFileAtomically(const std::filesystem::path& path, std::string_view bytes);

/// The same, and when `readHash` is given (currentContentHash of the file as the writer
/// read it; "" for no file) it refuses, leaving the file as it is, if the file changed
/// since: "cannot write '<path>': the file changed on disk since it was read (another
/// program wrote it); nothing was written". The check and the rename hold an exclusive
/// flock on ".<name>.lock" beside the file, so two such writers cannot both pass.
void writeFileAtomically(const std::filesystem::path& path, std::string_view bytes, const std::optional<std::string>& readHash);

/// "fnv1a64:<16 hex digits>" of the file's bytes, "" if it does not exist (a FIFO or device
/// hashes as empty: it is never read). Throws posemls::Error if it cannot be read.
std::string currentContentHash(const std::filesystem::path& path);

/// Test hook: make the next writes fail after `bytes` bytes have been written
/// (as a full disk would); nullopt turns the fault off. Not thread-safe; tests only.
void setWriteFaultForTesting(std::optional<std::size_t> bytes);

}  // namespace posemls
