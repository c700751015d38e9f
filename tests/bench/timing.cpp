#include "timing.h"

#include <omp.h>
#include <algorithm>
#include <chrono>
#include <cstdint>
#include <vector>

namespace posemls::bench {

double secondsOf(const std::function<void()>& work) {
  const auto start = std::chrono::steady_clock::now();
  work();
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
}

double medianMs(int repeats, const std::function<void()>& work) {
  work();  // warm caches, page in buffers, start the thread pool
  std::vector<double> times;
  for (int r = 0; r < repeats; ++r) {
    const auto start = std::chrono::steady_clock::now();
    work();
    times.push_back(std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start).count());
  }
  std::nth_element(times.begin(), times.begin() + times.size() / 2, times.end());
  return times[times.size() / 2];
}

double readFloorMs(std::size_t bytes, int threads, int repeats) {
  // Integer adds are associative, so the compiler vectorises the sum and the loop runs at
  // memory speed (a float sum would be bound by the adds' latency instead).
  const std::size_t count = bytes / sizeof(std::uint64_t);
  std::vector<std::uint64_t> data(count, 1);
  volatile std::uint64_t sink = 0;
  return medianMs(repeats, [&] {
    std::uint64_t total = 0;
    const std::uint64_t* values = data.data();  // a plain pointer: the loop must not reload the vector
    const auto n = static_cast<std::ptrdiff_t>(count);
#pragma omp parallel for simd reduction(+ : total) num_threads(threads) schedule(static)
    for (std::ptrdiff_t i = 0; i < n; ++i) total += values[i];
    sink = total;
  });
}

}  // namespace posemls::bench
