// PLY meshes and point clouds, ascii and binary (io::readPly, io::readPlyHeader).
#include "fuzz_input.h"
#include "itmnav/io/ply.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string path = itmnav::fuzz::inputFile(data, size, ".ply");
  itmnav::fuzz::refuseCleanly([&] { itmnav::io::readPlyHeader(path); });
  return itmnav::fuzz::refuseCleanly([&] { itmnav::io::readPly(path); });
}
