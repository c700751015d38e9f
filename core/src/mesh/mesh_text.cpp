// The helpers of mesh_text.h. The number grammar is deliberately narrower than
// std::from_chars or strtod: only what OpenMesh's stream reading agrees with passes.

#include "mesh/mesh_text.h"

#include <algorithm>
#include <cctype>
#include <charconv>
#include <system_error>

#include "posemls/base/errors.h"

namespace posemls::detail {
namespace {

bool isDigit(char c) { return c >= '0' && c <= '9'; }

}  // namespace

void fail(const std::filesystem::path& path, const std::string& problem) {
  throw MeshIoError("mesh '" + path.string() + "': " + problem);
}

std::string lineRef(std::size_t line) { return "line " + std::to_string(line) + ": "; }

std::string lowerCase(std::string text) {
  std::transform(text.begin(), text.end(), text.begin(), [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  return text;
}

bool isSpace(char c) { return c == ' ' || c == '\t' || c == '\r' || c == '\n' || c == '\v' || c == '\f'; }

std::string_view trim(std::string_view text) {
  while (!text.empty() && isSpace(text.front())) text.remove_prefix(1);
  while (!text.empty() && isSpace(text.back())) text.remove_suffix(1);
  return text;
}

void splitTokens(std::string_view line, std::vector<std::string_view>& tokens) {
  tokens.clear();
  std::size_t i = 0;
  while (i < line.size()) {
    while (i < line.size() && isSpace(line[i])) ++i;
    const std::size_t start = i;
    while (i < line.size() && !isSpace(line[i])) ++i;
    if (i > start) tokens.push_back(line.substr(start, i - start));
  }
}

std::string quoted(std::string_view token) {
  constexpr std::size_t kMax = 40;
  std::string text(1, '\'');
  text.append(token.substr(0, kMax));
  text.append(token.size() > kMax ? "...'" : "'");
  return text;
}

std::string plural(std::size_t count, const std::string& element) {
  if (element == "vertex") return std::to_string(count) + (count == 1 ? " vertex" : " vertices");
  if (element == "face") return std::to_string(count) + (count == 1 ? " face" : " faces");
  return std::to_string(count) + " '" + element + "' element" + (count == 1 ? "" : "s");
}

std::optional<std::string_view> LineReader::next() {
  if (position_ >= text_.size()) return std::nullopt;
  const std::size_t end = std::min(text_.find('\n', position_), text_.size());
  std::string_view line = text_.substr(position_, end - position_);
  if (!line.empty() && line.back() == '\r') line.remove_suffix(1);
  position_ = end + 1;
  ++number_;
  return line;
}

std::optional<std::string_view> LineReader::nextNonBlank() {
  while (auto line = next())
    if (!trim(*line).empty()) return line;
  return std::nullopt;
}

Number parseReal(std::string_view token, double& value) {
  std::size_t i = 0;
  const bool negative = !token.empty() && token[0] == '-';
  if (!token.empty() && (token[0] == '+' || token[0] == '-')) ++i;
  if (i < token.size() && (token[i] == 'n' || token[i] == 'N' || token[i] == 'i' || token[i] == 'I')) {
    const std::string rest = lowerCase(std::string(token.substr(i, 16)));
    if (rest == "nan" || rest == "inf" || rest == "infinity" || rest.rfind("nan(", 0) == 0) return Number::NotFinite;
    return Number::Malformed;
  }
  // The decimal exponent of the leading digit, to tell overflow from underflow.
  long leading = 0;
  bool seenNonZero = false;
  std::size_t digits = 0;
  for (; i < token.size() && isDigit(token[i]); ++i, ++digits) {
    if (token[i] != '0') seenNonZero = true;
    if (seenNonZero) ++leading;
  }
  if (i < token.size() && token[i] == '.') {
    for (++i; i < token.size() && isDigit(token[i]); ++i, ++digits) {
      if (!seenNonZero && token[i] == '0') --leading;
      if (token[i] != '0') seenNonZero = true;
    }
  }
  if (digits == 0) return Number::Malformed;
  long exponent = 0;
  if (i < token.size() && (token[i] == 'e' || token[i] == 'E')) {
    ++i;
    const bool negativeExponent = i < token.size() && token[i] == '-';
    if (i < token.size() && (token[i] == '+' || token[i] == '-')) ++i;
    std::size_t exponentDigits = 0;
    for (; i < token.size() && isDigit(token[i]); ++i, ++exponentDigits)
      exponent = std::min(exponent * 10 + (token[i] - '0'), 100000L);
    if (exponentDigits == 0) return Number::Malformed;
    if (negativeExponent) exponent = -exponent;
  }
  if (i != token.size()) return Number::Malformed;
  std::string_view number = token;
  if (number[0] == '+') number.remove_prefix(1);
  const auto [end, error] = std::from_chars(number.data(), number.data() + number.size(), value);
  if (error == std::errc::result_out_of_range) {
    if (leading + exponent > 0) return Number::NotFinite;
    value = negative ? -0.0 : 0.0;
    return Number::Ok;
  }
  if (error != std::errc() || end != number.data() + number.size()) return Number::Malformed;
  return Number::Ok;
}

bool parseInteger(std::string_view token, long long& value) {
  if (!token.empty() && token[0] == '+') token.remove_prefix(1);
  if (token.empty() || token[0] == '+') return false;
  const auto [end, error] = std::from_chars(token.data(), token.data() + token.size(), value);
  return error == std::errc() && end == token.data() + token.size();
}

}  // namespace posemls::detail
