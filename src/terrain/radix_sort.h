// Least-significant-digit radix sort of records by an unsigned 64-bit key (terrain-internal).
#pragma once

#include <algorithm>
#include <array>
#include <cstddef>
#include <cstdint>
#include <utility>
#include <vector>

namespace itmnav::terrain::detail {

/// Sorts `items` by `key(item)` (an unsigned integer), ties in their order before (stable):
/// least significant digit first, 11 bits a pass, one histogram pass for all digits, and a
/// pass skipped where every item has the same digit. A million points' curve keys sort several
/// times faster than std::sort does (delaunay_2d.cpp), a scan's direction keys faster than
/// tbb::parallel_sort on two threads (polar_triangulation.cpp).
template <class T, class KeyOf>
void radixSort(std::vector<T>& items, KeyOf key) {
  constexpr int kBits = 11, kBuckets = 1 << kBits, kPasses = (64 + kBits - 1) / kBits;
  std::vector<std::array<std::size_t, kBuckets>> count(kPasses);
  for (auto& c : count) c.fill(0);
  for (const T& item : items) {
    const std::uint64_t k = key(item);
    for (int pass = 0; pass < kPasses; ++pass) ++count[pass][(k >> (pass * kBits)) & (kBuckets - 1)];
  }
  std::vector<T> other(items.size());
  for (int pass = 0; pass < kPasses; ++pass) {
    auto& c = count[pass];
    if (std::find(c.begin(), c.end(), items.size()) != c.end()) continue;  // one digit for all
    std::size_t sum = 0;
    for (std::size_t& n : c) sum += std::exchange(n, sum);
    for (const T& item : items) other[c[(key(item) >> (pass * kBits)) & (kBuckets - 1)]++] = item;
    items.swap(other);
  }
}

}  // namespace itmnav::terrain::detail
