#pragma once
// Private to core: the error, text and number helpers the mesh format checks
// (obj_check.cpp, ply_*.cpp, off_check.cpp, stl_check.cpp) read with, so that every
// check tokenises and parses numbers exactly alike, and every message has one form.

#include <cmath>
#include <cstddef>
#include <filesystem>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

namespace posemls::detail {

/// Throws MeshIoError "mesh '<path>': <problem>".
[[noreturn]] void fail(const std::filesystem::path& path, const std::string& problem);

/// "line N: ", the prefix of a message about line N (1-based).
std::string lineRef(std::size_t line);

/// `text` with ASCII letters in lower case.
std::string lowerCase(std::string text);

/// The C locale's whitespace, as std::istream (which OpenMesh reads with) skips it.
bool isSpace(char c);

/// `text` without leading and trailing whitespace.
std::string_view trim(std::string_view text);

/// Splits `line` at whitespace into `tokens` (cleared first; reused to avoid allocating).
void splitTokens(std::string_view line, std::vector<std::string_view>& tokens);

/// `token` in single quotes for a message, cut to 40 characters ("...'" when cut).
std::string quoted(std::string_view token);

/// "1 vertex", "3 vertices", "2 faces", "4 'edge' elements".
std::string plural(std::size_t count, const std::string& element);

/// Reads a text file line by line with 1-based line numbers; '\r' before '\n' is dropped.
class LineReader {
 public:
  explicit LineReader(std::string_view text) : text_(text) {}
  /// The next line, or nullopt at the end of the text.
  std::optional<std::string_view> next();
  /// The next line that is not blank (only whitespace), or nullopt.
  std::optional<std::string_view> nextNonBlank();
  std::size_t number() const { return number_; }
  /// True when the line just read is the last and has no newline: the file may be cut.
  bool lastLineCut() const { return position_ >= text_.size() && !text_.empty() && text_.back() != '\n'; }

 private:
  std::string_view text_;
  std::size_t position_ = 0;
  std::size_t number_ = 0;
};

enum class Number { Ok, Malformed, NotFinite };

/// Parses a whole token as a decimal number ([+-]digits[.digits][e[+-]digits]), the subset
/// that both this check and std::istream >> double (which OpenMesh uses) read completely
/// and identically, independent of the C locale. "nan", "inf" and overflow are NotFinite;
/// an underflow reads as zero, as it does through the stream.
Number parseReal(std::string_view token, double& value);

/// Parses a whole token as a decimal integer with an optional sign.
bool parseInteger(std::string_view token, long long& value);

/// Parses a coordinate token into a float (read as double, then rounded, like OpenMesh);
/// throws, prefixed by `where()`, if it is malformed or not finite as a float. `where` is
/// a callable so that the prefix (and its own truncation check) is built only on failure.
template <typename Where>
float parseCoordinate(const std::filesystem::path& path, const Where& where, std::string_view token) {
  double value = 0.0;
  const Number status = parseReal(token, value);
  if (status == Number::Malformed) fail(path, where() + "malformed coordinate " + quoted(token));
  const float single = static_cast<float>(value);
  if (status == Number::NotFinite || !std::isfinite(single))
    fail(path, where() + "coordinate " + quoted(token) + " is not finite (NaN, Inf or beyond float range)");
  return single;
}

}  // namespace posemls::detail
