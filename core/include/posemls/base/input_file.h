#pragma once
// The one gate every file the program reads goes through: it must be a regular file
// (a FIFO, a device such as /dev/zero or a folder would hang or fill memory), no larger
// than the reader's limit, and it is opened without blocking so that a FIFO swapped in
// after the check cannot hang the reader either.

#include <cstdint>
#include <filesystem>
#include <optional>
#include <string>
#include <string_view>

namespace posemls {

/// Largest JSON input (rig, pose, project, template) read: 256 MiB. A real project is a
/// few MB; nlohmann's document takes about ten times the text's size in memory.
inline constexpr std::uintmax_t kMaxJsonFileBytes = std::uintmax_t{256} << 20;

/// An opened input file (read-only, regular, size known). Move-only; closes on destruction.
class InputFile {
 public:
  /// Opens `path`; throws posemls::Error "<where>: <problem>" with problem one of
  /// "cannot open file: <reason>", "not a regular file" or
  /// "the file is N bytes, more than the limit of M bytes".
  InputFile(const std::filesystem::path& path, const std::string& where, std::uintmax_t maxBytes);
  InputFile(InputFile&& other) noexcept;
  InputFile(const InputFile&) = delete;
  InputFile& operator=(const InputFile&) = delete;
  InputFile& operator=(InputFile&&) = delete;
  ~InputFile();

  std::uintmax_t size() const { return size_; }
  /// Up to `count` bytes from the start (for deciding from the first bytes).
  std::string head(std::size_t count) const;
  /// The whole file (at most the limit given to the constructor).
  std::string readAll() const;
  /// Calls `consume(data, size)` for consecutive chunks of the file.
  template <class F>
  void forEachChunk(F&& consume) const {
    char buffer[1 << 16];
    for (std::uintmax_t offset = 0;;) {
      const std::size_t n = readAt(offset, buffer, sizeof buffer);
      if (n == 0) break;
      consume(buffer, n);
      offset += n;
    }
  }

 private:
  std::size_t readAt(std::uintmax_t offset, char* buffer, std::size_t count) const;
  int fd_ = -1;
  std::uintmax_t size_ = 0;
  std::string where_;
};

/// The first non-blank byte of `head` when it cannot open a JSON value (binary data,
/// zeros), else nullopt. A byte-order mark or an empty head passes (the parser says more).
std::optional<unsigned char> nonJsonFirstByte(std::string_view head);

/// "0x0a": a byte as messages show it.
std::string byteText(unsigned char byte);

/// Reads a JSON input through the gate: at most kMaxJsonFileBytes, and a file whose first
/// non-blank byte cannot start JSON is refused before it is read whole
/// ("not a JSON file (it starts with byte 0x00)"). Throws posemls::Error naming `where`.
std::string readJsonInputFile(const std::filesystem::path& path, const std::string& where);

/// Rethrows posemls::Error as E (keeping the message), for loaders with typed errors.
template <class E, class F>
auto withErrorType(F&& f) -> decltype(f()) {
  try {
    return f();
  } catch (const E&) {
    throw;
  } catch (const std::exception& e) {
    throw E(e.what());
  }
}

}  // namespace posemls
