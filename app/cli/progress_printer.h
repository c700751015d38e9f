#pragma once
// Progress on stderr for long work: a line that updates in place on a terminal, and a
// few plain lines otherwise. Quiet for work that ends within a second.

#include <unistd.h>
#include <chrono>
#include <csignal>
#include <cstdio>
#include <string>

#include "posemls/base/progress.h"

namespace posemls::cli {

/// Set by the SIGINT handler main() installs: long work stops at its next progress report
/// (Cancelled, exit 130 with "cancelled") instead of the process dying mid-write.
inline volatile std::sig_atomic_t gInterrupted = 0;

class ProgressPrinter {
 public:
  explicit ProgressPrinter(std::string label) : label_(std::move(label)), start_(std::chrono::steady_clock::now()) {}

  /// A callback for core's long operations; it cancels after Ctrl+C.
  ProgressCallback callback() {
    return [this](double fraction) {
      report(fraction);
      return gInterrupted == 0;
    };
  }

  void report(double fraction) {
    const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start_).count();
    if (seconds < 1.0) return;  // nothing to show for short work
    const int percent = static_cast<int>(fraction * 100.0);
    if (percent == lastPercent_ || (!isatty(STDERR_FILENO) && percent < lastPercent_ + 10)) return;
    lastPercent_ = percent;
    std::fprintf(stderr, isatty(STDERR_FILENO) ? "\r%s: %3d%% (%.1f s)" : "%s: %3d%% (%.1f s)\n", label_.c_str(), percent,
                 seconds);
    shown_ = true;
  }

  /// Ends the progress line, if one was shown.
  void done() {
    if (shown_ && isatty(STDERR_FILENO)) std::fputc('\n', stderr);
    shown_ = false;
  }

 private:
  std::string label_;
  std::chrono::steady_clock::time_point start_;
  int lastPercent_ = -1;
  bool shown_ = false;
};

}  // namespace posemls::cli
