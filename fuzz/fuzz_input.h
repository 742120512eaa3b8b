// Shared by the libFuzzer harnesses: the input becomes a file (the readers' real entry point),
// and only itmnav's own errors count as a clean refusal. Anything else -- another exception,
// an abort, a sanitizer report, a leak, more than -rss_limit_mb -- is a finding.
#pragma once

#include <unistd.h>

#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <string>

#include "itmnav/core/errors.h"

namespace itmnav::fuzz {

/// Writes `prefix` + the input to a per-process file ending in `suffix` (in /dev/shm when it
/// exists: tmpfs keeps a run at tens of thousands of inputs a second) and returns its path.
inline std::string inputFile(const std::uint8_t* data, std::size_t size, const char* suffix, const std::string& prefix = "") {
  static const std::string dir = access("/dev/shm", W_OK) == 0 ? "/dev/shm" : "/tmp";
  const std::string path = dir + "/itmnav_fuzz_" + std::to_string(getpid()) + suffix;
  FILE* f = std::fopen(path.c_str(), "wb");
  if (!f) std::abort();
  std::fwrite(prefix.data(), 1, prefix.size(), f);
  std::fwrite(data, 1, size, f);
  std::fclose(f);
  return path;
}

/// Runs `read` on the input; itmnav::Error is the expected way to refuse it.
template <class Read>
int refuseCleanly(Read&& read) {
  try {
    read();
  } catch (const itmnav::Error&) {
  }
  return 0;
}

}  // namespace itmnav::fuzz
