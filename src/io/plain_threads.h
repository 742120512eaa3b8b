// (internal to io) Parallel work for what a command runs first, on threads of its own instead of TBB's.
// TBB's one-time start-up (2 ms on a small virtual machine) is begun in the background when
// `itmnav` starts; a reader that used TBB would wait for it, one on plain threads does not.
// Later stages use TBB.
#pragma once

#include <cstddef>
#include <functional>

namespace itmnav::io {

/// The threads this process may run on: its CPU affinity, capped by an active
/// tbb::global_control limit (a campaign's --threads).
std::size_t availableThreads();

/// Runs work(i) for every i in [0, n): on this thread and up to availableThreads() - 1 more,
/// each taking the next i in order. work must not throw (catch inside and record it).
void forEachOnPlainThreads(std::size_t n, const std::function<void(std::size_t)>& work);

}  // namespace itmnav::io
