#include "timing.h"

#include <algorithm>
#include <chrono>
#include <omp.h>
#include <vector>

namespace posemls::bench {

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
  const std::size_t count = bytes / sizeof(float);
  std::vector<float> data(count, 1.0f);
  volatile float sink = 0.0f;
  return medianMs(repeats, [&] {
    float total = 0.0f;
    const auto n = static_cast<std::ptrdiff_t>(count);
#pragma omp parallel for reduction(+ : total) num_threads(threads) schedule(static)
    for (std::ptrdiff_t i = 0; i < n; ++i) total += data[i];
    sink = total;
  });
}

}  // namespace posemls::bench
