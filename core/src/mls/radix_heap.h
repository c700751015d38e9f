#pragma once
// Private to core: the radix heap of Dijkstra's shortest paths. Keys only grow from one pop
// to the next (a path's length plus a non-negative edge), so an entry is filed by the
// highest bit where its key differs from the last popped one: 33 plain arrays, appended to
// and emptied in order, where a binary heap of millions of entries misses the cache at
// every level. Keys are non-negative floats, compared as their bit patterns (same order).

#include <algorithm>
#include <array>
#include <bit>
#include <cstdint>
#include <utility>
#include <vector>

namespace posemls::mls_detail {

class RadixHeap {
 public:
  /// `key` must be at least the last popped key (and not negative).
  void push(float key, std::uint32_t value) {
    const std::uint32_t bits = std::bit_cast<std::uint32_t>(key);
    buckets_[bucketOf(bits)].push_back({bits, value});
    ++size_;
  }
  bool empty() const { return size_ == 0; }
  /// An entry of the smallest key (any, among equal keys).
  std::pair<float, std::uint32_t> pop() {
    if (buckets_[0].empty()) {
      std::size_t i = 1;
      while (buckets_[i].empty()) ++i;
      // Every entry of the lowest non-empty bucket refiles under its minimum, which makes
      // them all land in lower buckets: each entry moves at most 32 times in all.
      std::uint32_t lowest = buckets_[i].front().key;
      for (const Entry& e : buckets_[i]) lowest = std::min(lowest, e.key);
      last_ = lowest;
      for (const Entry& e : buckets_[i]) buckets_[bucketOf(e.key)].push_back(e);
      buckets_[i].clear();
    }
    const Entry e = buckets_[0].back();
    buckets_[0].pop_back();
    --size_;
    return {std::bit_cast<float>(e.key), e.value};
  }

 private:
  struct Entry {
    std::uint32_t key, value;
  };
  std::size_t bucketOf(std::uint32_t key) const { return key == last_ ? 0 : 32 - std::size_t(std::countl_zero(key ^ last_)); }

  std::array<std::vector<Entry>, 33> buckets_;
  std::uint32_t last_ = 0;
  std::size_t size_ = 0;
};

}  // namespace posemls::mls_detail
