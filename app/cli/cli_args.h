#pragma once
// A small argument reader for posemls-cli: positional arguments and --options.

#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

namespace posemls::cli {

/// Thrown for a command line that does not parse; main() prints it with the usage.
struct UsageError : std::runtime_error {
  using std::runtime_error::runtime_error;
};

/// The arguments after the command name. Options are taken out as they are read;
/// `finish()` then rejects anything left over, so a typo is an error, not ignored.
class Args {
 public:
  explicit Args(std::vector<std::string> args) : args_(std::move(args)) {}

  /// True (and consumed) if the flag `name` (e.g. "--json") is present.
  bool flag(const std::string& name);
  /// The value after `name` (also accepts `name=value`), consumed; nullopt if absent.
  std::optional<std::string> option(const std::string& name);
  /// Like option() but throws UsageError when absent.
  std::string required(const std::string& name);
  /// `count` values after `name` (e.g. `--rotate-deg 0 0 45`), consumed; nullopt if absent.
  std::optional<std::vector<std::string>> values(const std::string& name, int count);
  /// The next positional argument (not starting with "--"), consumed; throws if missing.
  /// Read options and flags first: a positional is whatever they left.
  std::string positional(const std::string& what);
  /// Throws UsageError if any argument was not consumed.
  void finish() const;

 private:
  std::vector<std::string> args_;
};

/// Parses a double or throws UsageError naming the option.
double toNumber(const std::string& text, const std::string& option);
/// Parses a number a float holds (finite, within +-FLT_MAX) or throws UsageError naming the option.
float toFloat(const std::string& text, const std::string& option);
/// Parses an integer in [min, max] or throws UsageError naming the option and the range
/// (digits beyond the range are refused, never wrapped).
long long toInteger(const std::string& text, const std::string& option, long long min, long long max);

}  // namespace posemls::cli
