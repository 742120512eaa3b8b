// Polar scans through io::readScan. The format is fixed per binary by ITMNAV_FUZZ_PREFIX so
// that each reader is fuzzed in depth: "" (CSV: itmnav, Ouster, Velodyne), "ITMSCAN1" (binary),
// "ply\n" (PLY scans and point clouds).
#include "fuzz_input.h"
#include "itmnav/io/scan_io.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string path = itmnav::fuzz::inputFile(data, size, ".scan", ITMNAV_FUZZ_PREFIX);
  return itmnav::fuzz::refuseCleanly([&] { itmnav::io::readScan(path); });
}
