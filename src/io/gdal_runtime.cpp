#include "gdal_runtime.h"

#include <dlfcn.h>

#include <mutex>
#include <string>

#include "itmnav/core/errors.h"

#ifndef ITMNAV_GDAL_SONAME
#define ITMNAV_GDAL_SONAME "libgdal.so"
#endif

namespace itmnav::io {
namespace {

GdalApi load() {
  void* lib = dlopen(ITMNAV_GDAL_SONAME, RTLD_NOW | RTLD_LOCAL);
  if (!lib) {
    const char* why = dlerror();
    throw Error(std::string("cannot load GDAL (" ITMNAV_GDAL_SONAME "), needed to read or write DEMs and images: ") +
                (why ? why : "unknown reason") + "; install libgdal (Debian: libgdal32)");
  }
  GdalApi api;
  const auto resolve = [lib](auto& fn, const char* name) {
    void* symbol = dlsym(lib, name);
    if (!symbol) throw Error(std::string(ITMNAV_GDAL_SONAME " lacks ") + name + ": a GDAL older than 3.6?");
    fn = reinterpret_cast<std::remove_reference_t<decltype(fn)>>(symbol);
  };
#define ITMNAV_GDAL_FUNCTION(name) resolve(api.name, #name);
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
