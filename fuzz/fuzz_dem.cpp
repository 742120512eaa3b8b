// DEMs through GDAL (io::readDem): ESRI ASCII grids or GeoTIFFs, by ITMNAV_FUZZ_SUFFIX.
#include "fuzz_input.h"
#include "itmnav/io/dem_io.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string path = itmnav::fuzz::inputFile(data, size, ITMNAV_FUZZ_SUFFIX);
  return itmnav::fuzz::refuseCleanly([&] { itmnav::io::readDem(path); });
}
