#include "gdal_runtime.h"

#include <mutex>
#include <string>

#include "itmnav/core/shared_library.h"

#ifndef ITMNAV_GDAL_SONAME
#define ITMNAV_GDAL_SONAME "libgdal.so"
#endif

namespace itmnav::io {
namespace {

GdalApi load() {
  void* lib = openSharedLibrary(ITMNAV_GDAL_SONAME, "to read or write DEMs and images", "install libgdal (Debian: libgdal32)");
  GdalApi api;
#define ITMNAV_GDAL_FUNCTION(name) resolveSymbol(lib, ITMNAV_GDAL_SONAME, api.name, #name);
#include "gdal_functions.inc"
#undef ITMNAV_GDAL_FUNCTION
  // The library stays loaded to the end of the process: GDAL keeps drivers and caches.
  api.GDALAllRegister();
  api.CPLSetErrorHandler(api.CPLQuietErrorHandler);  // errors are reported through exceptions
  return api;
}

}  // namespace

const GdalApi& gdal() {
  static std::once_flag once;
  static GdalApi api;
  std::call_once(once, [] { api = load(); });
  return api;
}

}  // namespace itmnav::io
