#include "plain_threads.h"

#include <sched.h>

#include <algorithm>
#include <atomic>
#include <thread>
#include <vector>

#include <tbb/global_control.h>

namespace itmnav::io {

std::size_t availableThreads() {
  cpu_set_t set;
  CPU_ZERO(&set);
  std::size_t n = sched_getaffinity(0, sizeof set, &set) == 0 ? static_cast<std::size_t>(CPU_COUNT(&set))
                                                              : std::max(1u, std::thread::hardware_concurrency());
  n = std::min(n, tbb::global_control::active_value(tbb::global_control::max_allowed_parallelism));
  return std::max<std::size_t>(1, n);
}

void forEachOnPlainThreads(std::size_t n, const std::function<void(std::size_t)>& work) {
  std::atomic<std::size_t> next{0};
  auto drain = [&] {
    for (std::size_t i; (i = next.fetch_add(1)) < n;) work(i);
  };
  std::vector<std::thread> helpers;
  const std::size_t extra = std::min(availableThreads(), n) - (n > 0 ? 1 : 0);
  helpers.reserve(extra);
  for (std::size_t t = 0; t < extra; ++t) helpers.emplace_back(drain);
  drain();
  for (std::thread& h : helpers) h.join();
}

}  // namespace itmnav::io
