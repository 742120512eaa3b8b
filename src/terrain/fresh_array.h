// Internal to terrain: vectors of plain values that are not zeroed when sized, so that their
// first touch (a fresh page's fault: on a virtual machine up to ten times slower than writing it)
// is the parallel fill that follows, on every thread, instead of a serial zeroing before it.
#pragma once

#include <cstddef>
#include <memory>
#include <new>
#include <utility>
#include <vector>

#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>

namespace itmnav::terrain::detail {

/// std::allocator whose value-initialization (vector::resize) leaves plain values unset.
template <class T>
struct NoZeroAllocator : std::allocator<T> {
  template <class U>
  struct rebind {
    using other = NoZeroAllocator<U>;
  };
  NoZeroAllocator() = default;
  template <class U>
  NoZeroAllocator(const NoZeroAllocator<U>&) noexcept {}
  template <class U>
  void construct(U* p) noexcept {
    ::new (static_cast<void*>(p)) U;
  }
  template <class U, class... Args>
  void construct(U* p, Args&&... args) {
    ::new (static_cast<void*>(p)) U(std::forward<Args>(args)...);
  }
};

template <class T>
using FreshArray = std::vector<T, NoZeroAllocator<T>>;

/// `n` elements, element i set to value(i), on all threads.
template <class T, class Value>
void fillInParallel(FreshArray<T>& out, std::size_t n, Value&& value) {
  out.resize(n);
  tbb::parallel_for(tbb::blocked_range<std::size_t>(0, n, 1 << 16), [&](const tbb::blocked_range<std::size_t>& r) {
    for (std::size_t i = r.begin(); i != r.end(); ++i) out[i] = value(i);
  });
}

}  // namespace itmnav::terrain::detail
