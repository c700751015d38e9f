#pragma once
// Timing helpers: medians of repeated runs, and the memory-bandwidth floor.

#include <cstddef>
#include <functional>

namespace posemls::bench {

/// Wall time in seconds of one call of `work`.
double secondsOf(const std::function<void()>& work);

/// Median wall time in milliseconds of `repeats` calls of `work` (after one warm-up call).
double medianMs(int repeats, const std::function<void()>& work);

/// Milliseconds to read `bytes` bytes once with `threads` threads (median of `repeats`):
/// the floor for any per-frame pass over that much data.
double readFloorMs(std::size_t bytes, int threads, int repeats);

}  // namespace posemls::bench
