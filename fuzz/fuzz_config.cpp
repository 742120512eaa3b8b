// YAML configuration and rover files (the CLI's loadConfig and loadRover).
#include "config.h"
#include "fuzz_input.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string path = itmnav::fuzz::inputFile(data, size, ".yaml");
  itmnav::fuzz::refuseCleanly([&] { itmnav::cli::loadRover(path); });
  return itmnav::fuzz::refuseCleanly([&] {
    const auto config = itmnav::cli::loadConfig(path);
    itmnav::cli::lidarOptions(config, "sick360");
  });
}
