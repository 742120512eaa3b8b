#include "embree_runtime.h"

#include <mutex>

#include "itmnav/core/shared_library.h"

#ifndef ITMNAV_EMBREE_SONAME
#define ITMNAV_EMBREE_SONAME "libembree3.so.3"
#endif

namespace itmnav::detail {

const EmbreeApi& embree() {
  static std::once_flag once;
  static EmbreeApi api;
  std::call_once(once, [] {
    void* lib = openSharedLibrary(ITMNAV_EMBREE_SONAME, "to cast LIDAR rays and measure distances to meshes",
                                  "install Embree 3 (Debian: libembree3-3)");
    EmbreeApi loaded;
#define ITMNAV_EMBREE_FUNCTION(name) resolveSymbol(lib, ITMNAV_EMBREE_SONAME, loaded.name, #name);
#include "embree_functions.inc"
#undef ITMNAV_EMBREE_FUNCTION
    api = loaded;
  });
  return api;
}

}  // namespace itmnav::detail
