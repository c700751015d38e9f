// The input-file gate (POSIX): open without blocking, fstat, refuse what is not a regular file.

#include "posemls/base/input_file.h"

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <cstdio>
#include <cstring>

#include "posemls/base/errors.h"

namespace posemls {

InputFile::InputFile(const std::filesystem::path& path, const std::string& where, std::uintmax_t maxBytes) : where_(where) {
  // O_NONBLOCK: opening a FIFO with no writer would otherwise wait forever.
  fd_ = ::open(path.c_str(), O_RDONLY | O_NONBLOCK | O_CLOEXEC);
  if (fd_ < 0) {
    throw Error(where + ": cannot open file: " + std::strerror(errno));
  }
  struct stat info {};
  if (::fstat(fd_, &info) != 0 || !S_ISREG(info.st_mode)) {
    ::close(fd_);
    fd_ = -1;
    throw Error(where + ": not a regular file");
  }
  size_ = static_cast<std::uintmax_t>(info.st_size);
  if (size_ > maxBytes) {
    ::close(fd_);
    fd_ = -1;
    throw Error(where + ": the file is " + std::to_string(size_) + " bytes, more than the limit of " + std::to_string(maxBytes) +
                " bytes");
  }
}

InputFile::InputFile(InputFile&& other) noexcept : fd_(other.fd_), size_(other.size_), where_(std::move(other.where_)) {
  other.fd_ = -1;
}

InputFile::~InputFile() {
  if (fd_ >= 0) ::close(fd_);
}

std::size_t InputFile::readAt(std::uintmax_t offset, char* buffer, std::size_t count) const {
  for (;;) {
    const ssize_t n = ::pread(fd_, buffer, count, static_cast<off_t>(offset));
    if (n >= 0) return static_cast<std::size_t>(n);
    if (errno != EINTR) throw Error(where_ + ": cannot read the file: " + std::strerror(errno));
  }
}

std::string InputFile::head(std::size_t count) const {
  std::string bytes(static_cast<std::size_t>(std::min<std::uintmax_t>(count, size_)), '\0');
  std::size_t done = 0;
  while (done < bytes.size()) {
    const std::size_t n = readAt(done, bytes.data() + done, bytes.size() - done);
    if (n == 0) break;
    done += n;
  }
  bytes.resize(done);
  return bytes;
}

std::string InputFile::readAll() const {
  // The size was checked against the limit; a file that grows meanwhile is read only that far.
  return head(static_cast<std::size_t>(size_));
}

std::optional<unsigned char> nonJsonFirstByte(std::string_view head) {
  const std::size_t first = head.find_first_not_of(" \t\r\n");
  if (first == std::string_view::npos || head.compare(first, 3, "\xEF\xBB\xBF") == 0) return std::nullopt;  // UTF-8 BOM
  const char c = head[first];
  if (c != '\0' && std::strchr("{[\"-0123456789tfn", c) != nullptr) return std::nullopt;
  return static_cast<unsigned char>(c);
}

std::string byteText(unsigned char byte) {
  char text[8];
  std::snprintf(text, sizeof text, "0x%02x", byte);
  return text;
}

std::string readJsonInputFile(const std::filesystem::path& path, const std::string& where) {
  const InputFile file(path, where, kMaxJsonFileBytes);
  if (const auto byte = nonJsonFirstByte(file.head(4096)))
    throw Error(where + ": not a JSON file (it starts with byte " + byteText(*byte) + ")");
  return file.readAll();
}

}  // namespace posemls
