// GDAL's C API, loaded when a DEM or an image is first read or written, not when the program
// starts. libgdal pulls in about 110 shared libraries whose loading and initialisers cost
// 55-65 ms on this kind of machine (measured: an empty program linked to it against one linked to
// nothing), which every itmnav command paid, even those that touch no raster. The header gives
// the declarations (decltype of GDAL's own prototypes, so a type mismatch is a compile error);
// the library is opened with dlopen by its SONAME, found at configure time.
#pragma once

#include <cpl_error.h>
#include <cpl_string.h>
#include <gdal.h>

namespace itmnav::io {

struct GdalApi {
#define ITMNAV_GDAL_FUNCTION(name) decltype(&::name) name = nullptr;
#include "gdal_functions.inc"
#undef ITMNAV_GDAL_FUNCTION
};

/// GDAL, loaded and registered on first use (all drivers; errors kept quiet, since itmnav
/// reports them through its own exceptions). Thread safe. Throws itmnav::Error naming the
/// library and the loader's message when it cannot be loaded.
const GdalApi& gdal();

}  // namespace itmnav::io
