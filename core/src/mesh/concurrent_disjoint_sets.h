#pragma once
// Private to core: union-find that threads unite into at once (the orientation's pieces).
// A root is hooked under the smaller of the two roots by compare-and-swap, so a set's root
// is always its smallest element whatever the order of the unions, and finds halve paths
// with plain relaxed stores: whatever a racing thread writes there is still an ancestor.

#include <atomic>
#include <cstdint>
#include <memory>
#include <utility>

namespace posemls::mesh_detail {

class ConcurrentDisjointSets {
 public:
  explicit ConcurrentDisjointSets(std::size_t count) : parent_(new std::atomic<std::uint32_t>[count]) {
#pragma omp parallel for schedule(static) if (count > 100000)
    for (std::int64_t i = 0; i < std::int64_t(count); ++i)
      parent_[std::size_t(i)].store(std::uint32_t(i), std::memory_order_relaxed);
  }

  /// The set's root: its smallest element.
  std::uint32_t find(std::uint32_t x) const {
    std::uint32_t parent = load(x);
    while (parent != x) {
      const std::uint32_t grand = load(parent);
      if (grand != parent) parent_[x].store(grand, std::memory_order_relaxed);  // path halving
      x = parent;
      parent = grand;
    }
    return x;
  }

  void unite(std::uint32_t a, std::uint32_t b) {
    for (;;) {
      a = find(a);
      b = find(b);
      if (a == b) return;
      if (a < b) std::swap(a, b);
      std::uint32_t expected = a;
      // Fails when another thread hooked `a` meanwhile: find its new root and try again.
      if (parent_[a].compare_exchange_weak(expected, b, std::memory_order_relaxed)) return;
    }
  }

  /// Asks for x's parent ahead of a find (the finds' cache misses are most of the cost).
  void prefetch(std::uint32_t x) const { __builtin_prefetch(&parent_[x]); }

 private:
  std::uint32_t load(std::uint32_t x) const { return parent_[x].load(std::memory_order_relaxed); }

  std::unique_ptr<std::atomic<std::uint32_t>[]> parent_;
};

}  // namespace posemls::mesh_detail
