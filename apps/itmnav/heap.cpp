// The CLI's heap: its size, its arenas and transparent huge pages (see heap.h).
#include "heap.h"

#include <malloc.h>
#include <sys/mman.h>
#include <unistd.h>

#include <atomic>
#include <cstdint>
#include <cstdlib>
#include <new>

namespace itmnav::cli {
namespace {

/// The heap in one region of 64 MB advised for transparent huge pages: allocations of the size a
/// scan, a mesh or a plan needs come from it (not from a mapping of their own each), are reused
/// when freed (not returned to the system), and fault in 2 MB at a time instead of 4 KB. A scan
/// to ITM otherwise spends a tenth of its time in page faults and in unmapping. Without huge
/// pages (THP "never") the advice is ignored and the rest still holds.
/// Two more things keep allocations out of 4 KB pages: one arena for every thread (a TBB
/// worker's blocks otherwise come from an arena of its own, in 4 KB faults: 135 of an OS1-32
/// mesh run's 630), and a block that is never used padding the heap to the first 2 MB boundary
/// (the stretch below it is made of 4 KB pages: another 100 faults).
void* volatile heap_pad;  // see tuneHeap

constexpr std::size_t kHugePage = std::size_t{2} << 20;

/// The heap's break up to which huge pages were advised (see operator new below).
std::atomic<std::uintptr_t> advised_heap_end{0};

}  // namespace

void tuneHeap() {
  constexpr std::size_t kRegion = std::size_t{64} << 20;
  mallopt(M_MMAP_THRESHOLD, 32 << 20);  // glibc's largest
  mallopt(M_TRIM_THRESHOLD, 256 << 20);
  mallopt(M_TOP_PAD, static_cast<int>(kRegion));
  mallopt(M_ARENA_MAX, 1);
  const auto page = static_cast<std::uintptr_t>(sysconf(_SC_PAGESIZE));
  const auto before = reinterpret_cast<std::uintptr_t>(sbrk(0));
  // A block that ends just below a 2 MB boundary beyond the heap's free top: allocating it grows
  // the heap by it and the pad, and the headers malloc writes (this block's, the new top's) stay
  // in 4 KB pages below the boundary (a huge page range touched before the advice would stay in
  // 4 KB pages). The top chunk ends at the break; mallinfo2's keepcost is its size. The block
  // stays allocated and untouched: no memory.
  const std::uintptr_t top_start = before - mallinfo2().keepcost;
  const std::uintptr_t boundary = (before + page + kHugePage - 1) / kHugePage * kHugePage;
  heap_pad = std::malloc(boundary - top_start - 2048);
  const auto top = reinterpret_cast<std::uintptr_t>(sbrk(0));
  const std::uintptr_t from = (before + page - 1) / page * page;
  if (top > from) madvise(reinterpret_cast<void*>(from), top - from, MADV_HUGEPAGE);
  advised_heap_end.store(top);
}

}  // namespace itmnav::cli

// Under AddressSanitizer its own operator new stands (it pairs every new with its delete).
#if defined(__SANITIZE_ADDRESS__)
#define ITMNAV_ADVISE_LARGE_BLOCKS 0
#elif defined(__has_feature)
#if __has_feature(address_sanitizer)
#define ITMNAV_ADVISE_LARGE_BLOCKS 0
#endif
#endif
#ifndef ITMNAV_ADVISE_LARGE_BLOCKS
#define ITMNAV_ADVISE_LARGE_BLOCKS 1
#endif

#if ITMNAV_ADVISE_LARGE_BLOCKS
/// Huge pages beyond the first region, before the first touch: every block of 4 MB or more (a
/// million-point scan's arrays, its meshes; blocks of 32 MB or more are mappings of their own),
/// and each stretch the heap grows by (64 MB at a time, M_TOP_PAD). Without it a million-point
/// scan to ITM took 107,706 page faults, each several microseconds on a virtual machine. Blocks
/// are still malloc's (operator delete's default frees them); advising memory already touched
/// changes nothing. sbrk(0) reads the break malloc keeps (no system call).
void* operator new(std::size_t size) {
  constexpr std::size_t kAdviseFrom = std::size_t{4} << 20;
  void* p = std::malloc(size == 0 ? 1 : size);
  if (!p) throw std::bad_alloc();
  auto advise = [](std::uintptr_t from, std::uintptr_t to) {
    const std::uintptr_t begin = (from + itmnav::cli::kHugePage - 1) / itmnav::cli::kHugePage * itmnav::cli::kHugePage;
    const std::uintptr_t end = to / itmnav::cli::kHugePage * itmnav::cli::kHugePage;
    if (end > begin) madvise(reinterpret_cast<void*>(begin), end - begin, MADV_HUGEPAGE);
  };
  if (size >= kAdviseFrom) advise(reinterpret_cast<std::uintptr_t>(p), reinterpret_cast<std::uintptr_t>(p) + size);
  const auto top = reinterpret_cast<std::uintptr_t>(sbrk(0));
  std::uintptr_t done = itmnav::cli::advised_heap_end.load(std::memory_order_relaxed);
  if (done != 0 && top > done && itmnav::cli::advised_heap_end.compare_exchange_strong(done, top)) advise(done, top);
  return p;
}
#endif
