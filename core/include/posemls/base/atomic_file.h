#pragma once
// Atomic file writes: a crash or a full disk never leaves a half-written file behind,
// and never destroys the previous version of the file.

#include <cstddef>
#include <filesystem>
#include <optional>
#include <string_view>

namespace posemls {

/// Writes `bytes` to `path` atomically: into a temporary file in the same folder,
/// flushed and fsync'ed, then renamed over `path`. On any failure the temporary file
/// is removed, `path` is left as it was, and posemls::Error is thrown with a message
/// "cannot write '<path>': <reason>".
void writeFileAtomically(const std::filesystem::path& path, std::string_view bytes);

/// Test hook: make the next writes fail after `bytes` bytes have been written
/// (as a full disk would); nullopt turns the fault off. Not thread-safe; tests only.
void setWriteFaultForTesting(std::optional<std::size_t> bytes);

}  // namespace posemls
