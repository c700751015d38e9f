#include "cli_args.h"

#include <charconv>
#include <limits>
#include <cmath>
#include <stdexcept>

namespace posemls::cli {

bool Args::flag(const std::string& name) {
  for (auto it = args_.begin(); it != args_.end(); ++it) {
    if (*it == name) {
      args_.erase(it);
      return true;
    }
  }
  return false;
}

std::optional<std::string> Args::option(const std::string& name) {
  for (auto it = args_.begin(); it != args_.end(); ++it) {
    if (*it == name) {
      if (it + 1 == args_.end()) throw UsageError("option " + name + " needs a value");
      std::string value = *(it + 1);
      args_.erase(it, it + 2);
      return value;
    }
    if (it->rfind(name + "=", 0) == 0) {
      std::string value = it->substr(name.size() + 1);
      args_.erase(it);
      return value;
    }
  }
  return std::nullopt;
}

std::string Args::required(const std::string& name) {
  auto value = option(name);
  if (!value) throw UsageError("missing required option " + name);
  return *value;
}

std::optional<std::vector<std::string>> Args::values(const std::string& name, int count) {
  for (auto it = args_.begin(); it != args_.end(); ++it) {
    if (*it != name) continue;
    if (args_.end() - (it + 1) < count) throw UsageError("option " + name + " needs " + std::to_string(count) + " values");
    std::vector<std::string> out(it + 1, it + 1 + count);
    args_.erase(it, it + 1 + count);
    return out;
  }
  return std::nullopt;
}

std::string Args::positional(const std::string& what) {
  // Commands read their options first, so what is left is positional.
  for (auto it = args_.begin(); it != args_.end(); ++it) {
    if (it->rfind("--", 0) == 0) continue;
    std::string value = *it;
    args_.erase(it);
    return value;
  }
  throw UsageError("missing " + what);
}

void Args::finish() const {
  if (!args_.empty()) throw UsageError("unexpected argument '" + args_.front() + "'");
}

double toNumber(const std::string& text, const std::string& option) {
  try {
    std::size_t used = 0;
    double value = std::stod(text, &used);
    if (used != text.size() || !std::isfinite(value)) throw std::invalid_argument(text);
    return value;
  } catch (const std::exception&) {
    throw UsageError("option " + option + ": '" + text + "' is not a finite number");
  }
}

float toFloat(const std::string& text, const std::string& option) {
  const double value = toNumber(text, option);
  if (std::abs(value) > double(std::numeric_limits<float>::max()))
    throw UsageError("option " + option + ": " + text + " is beyond the range of a float (about 3.4e38)");
  return float(value);
}

long long toInteger(const std::string& text, const std::string& option, long long min, long long max) {
  long long value = 0;
  const auto [end, ec] = std::from_chars(text.data(), text.data() + text.size(), value);
  const std::string range = std::to_string(min) + " to " + std::to_string(max);
  if (end != text.data() + text.size() || (ec != std::errc() && ec != std::errc::result_out_of_range))
    throw UsageError("option " + option + ": '" + text + "' is not an integer (expected " + range + ")");
  if (ec == std::errc::result_out_of_range || value < min || value > max)
    throw UsageError("option " + option + ": " + text + " is out of range (expected " + range + ")");
  return value;
}

}  // namespace posemls::cli
