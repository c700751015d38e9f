#pragma once
// Private to core: large buffers on transparent huge pages. A fresh 60 MB buffer costs
// 15,000 page faults on first touch, about 180 ms on a virtual machine where a fault is
// dear (3M x 5 weights took 263 ms, nearly all of it faults), against 5 ms in 2 MB pages.
// Debian's kernels give huge pages only where asked (transparent_hugepage=madvise).

#include <sys/mman.h>

#include <cstddef>
#include <cstdint>
#include <vector>

namespace posemls::detail {

/// Asks for huge pages under the whole 2 MB pages of [data, data + bytes), before they are
/// touched; small buffers are left alone. A hint: where the kernel refuses, nothing changes.
inline void adviseHugePages(void* data, std::size_t bytes) {
  constexpr std::uintptr_t kHuge = std::uintptr_t(2) << 20;
  if (bytes < 4 * kHuge) return;
  const auto first = (reinterpret_cast<std::uintptr_t>(data) + kHuge - 1) & ~(kHuge - 1);
  const auto last = (reinterpret_cast<std::uintptr_t>(data) + bytes) & ~(kHuge - 1);
  if (last > first) (void)madvise(reinterpret_cast<void*>(first), last - first, MADV_HUGEPAGE);
}

/// v.resize(n) with fresh storage advised onto huge pages before the zeros are written.
template <class T>
void resizeOnHugePages(std::vector<T>& v, std::size_t n) {
  if (v.capacity() < n) {
    std::vector<T>().swap(v);
    v.reserve(n);
    adviseHugePages(v.data(), n * sizeof(T));
  }
  v.resize(n);
}

}  // namespace posemls::detail
