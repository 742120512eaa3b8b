// DEMs through GDAL: ESRI ASCII grid, GeoTIFF, PDS and anything else GDAL reads; GeoTIFF out.
#pragma once

#include <string>

#include "itmnav/core/dem.h"

namespace itmnav::io {

/// Reads band 1. NODATA becomes NaN. Rotated (non north-up) grids are rejected.
/// Throws FileError when missing, ParseError when GDAL cannot read it.
Dem readDem(const std::string& path);

/// Writes a Float32 GeoTIFF (NaN written as NODATA), atomically.
void writeDemGeoTiff(const std::string& path, const Dem& dem);

/// GDAL's short driver name of a readable raster ("AAIGrid", "GTiff", "PDS", ...), else empty.
std::string demDriverName(const std::string& path);

}  // namespace itmnav::io
