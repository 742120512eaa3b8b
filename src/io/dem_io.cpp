#include "itmnav/io/dem_io.h"

#include <cpl_conv.h>
#include <cpl_error.h>
#include <gdal_priv.h>

#include <filesystem>
#include <limits>
#include <memory>
#include <mutex>

#include "itmnav/core/errors.h"
#include "itmnav/io/atomic_file.h"

namespace itmnav::io {
namespace {
/// No planet's surface lies farther than this from its datum (Olympus Mons: +21.9 km; the
/// Mariana trench: -11 km): a larger value is not an elevation, and would overflow the
/// single-precision ray casting the worlds are built on.
constexpr double kMaxElevation = 100000;
}  // namespace
namespace {

constexpr double kNoData = -3.4028234663852886e+38;  // lowest float, as HiRISE products use

void initGdal() {
  static std::once_flag once;
  std::call_once(once, [] {
    GDALAllRegister();
    CPLSetErrorHandler(CPLQuietErrorHandler);  // errors are reported through exceptions
  });
}

struct DatasetCloser {
  void operator()(GDALDataset* d) const { GDALClose(d); }
};
using DatasetPtr = std::unique_ptr<GDALDataset, DatasetCloser>;

DatasetPtr openRaster(const std::string& path) {
  initGdal();
  if (!std::filesystem::exists(path)) throw FileError(path, "cannot open file (missing)");
  CPLErrorReset();
  DatasetPtr ds(static_cast<GDALDataset*>(GDALOpenEx(path.c_str(), GDAL_OF_RASTER | GDAL_OF_READONLY, nullptr, nullptr, nullptr)));
  return ds;
}

}  // namespace

std::string demDriverName(const std::string& path) {
  const auto ds = openRaster(path);
  if (!ds || !ds->GetDriver()) return {};
  return ds->GetDriver()->GetDescription();
}

Dem readDem(const std::string& path) {
  const auto ds = openRaster(path);
  if (!ds) {
    const std::string why = CPLGetLastErrorMsg();
    throw ParseError({path, std::nullopt, std::nullopt}, "raster",
                     "a DEM GDAL can read (ESRI ASCII grid, GeoTIFF, PDS)", why.empty() ? "unrecognized content" : why);
  }
  if (ds->GetRasterCount() < 1) throw ParseError({path, std::nullopt, std::nullopt}, "bands", "at least one raster band", "none");
  double gt[6];
  const bool has_transform = ds->GetGeoTransform(gt) == CE_None;
  if (!has_transform) {  // pixel grid: 1 m cells, row 0 on top, lower-left corner at (0, 0)
    const double fallback[6] = {0, 1, 0, static_cast<double>(ds->GetRasterYSize()), 0, -1};
    std::copy(fallback, fallback + 6, gt);
  }
  if (has_transform && (gt[2] != 0 || gt[4] != 0)) {
    throw ParseError({path, std::nullopt, std::nullopt}, "geotransform", "a north-up grid (no rotation terms)",
                     std::to_string(gt[2]) + ", " + std::to_string(gt[4]));
  }
  if (gt[1] <= 0 || gt[5] == 0) {
    throw ParseError({path, std::nullopt, std::nullopt}, "geotransform", "positive cell sizes", std::to_string(gt[1]) + ", " + std::to_string(gt[5]));
  }
  Dem dem;
  dem.cols = ds->GetRasterXSize();
  dem.rows = ds->GetRasterYSize();
  dem.cell_x = gt[1];
  dem.cell_y = std::abs(gt[5]);
  dem.origin_x = gt[0];
  dem.origin_y = gt[5] < 0 ? gt[3] : gt[3] + dem.rows * gt[5];
  if (const char* wkt = ds->GetProjectionRef()) dem.projection_wkt = wkt;
  dem.z.resize(static_cast<std::size_t>(dem.cols) * dem.rows);
  GDALRasterBand* band = ds->GetRasterBand(1);
  CPLErrorReset();
  if (band->RasterIO(GF_Read, 0, 0, dem.cols, dem.rows, dem.z.data(), dem.cols, dem.rows, GDT_Float64, 0, 0) != CE_None) {
    throw ParseError({path, std::nullopt, std::nullopt}, "raster data", "readable elevation values", CPLGetLastErrorMsg());
  }
  int has_nodata = 0;
  const double nodata = band->GetNoDataValue(&has_nodata);
  for (std::size_t i = 0; i < dem.z.size(); ++i) {
    double& v = dem.z[i];
    if ((has_nodata && (v == nodata || (std::isnan(nodata) && std::isnan(v)))) || !std::isfinite(v)) {
      v = std::numeric_limits<double>::quiet_NaN();
    } else if (std::abs(v) > kMaxElevation) {
      throw ParseError({path, std::nullopt, std::nullopt}, "elevation",
                       "heights within +-" + std::to_string(static_cast<int>(kMaxElevation)) + " m (or the nodata value)",
                       std::to_string(v) + " at row " + std::to_string(i / dem.cols) + ", column " + std::to_string(i % dem.cols));
    }
  }
  if (gt[5] > 0) {  // south-up: flip so that row 0 is the top row
    for (int r = 0; r < dem.rows / 2; ++r) {
      for (int c = 0; c < dem.cols; ++c) std::swap(dem.at(r, c), dem.at(dem.rows - 1 - r, c));
    }
  }
  return dem;
}

void writeDemGeoTiff(const std::string& path, const Dem& dem) {
  initGdal();
  if (dem.cols <= 0 || dem.rows <= 0 || dem.z.size() != static_cast<std::size_t>(dem.cols) * dem.rows) {
    throw InvalidArgument(path + ": DEM has " + std::to_string(dem.z.size()) + " values for a " +
                          std::to_string(dem.rows) + "x" + std::to_string(dem.cols) + " grid");
  }
  GDALDriver* driver = GetGDALDriverManager()->GetDriverByName("GTiff");
  if (!driver) throw FileError(path, "GDAL has no GTiff driver");
  const auto tmp = temporarySibling(path);
  {
    char** create_options = nullptr;
    create_options = CSLSetNameValue(create_options, "COMPRESS", "DEFLATE");
    DatasetPtr ds(driver->Create(tmp.c_str(), dem.cols, dem.rows, 1, GDT_Float32, create_options));
    CSLDestroy(create_options);
    if (!ds) throw FileError(path, std::string("cannot create GeoTIFF: ") + CPLGetLastErrorMsg());
    double gt[6] = {dem.origin_x, dem.cell_x, 0, dem.origin_y, 0, -dem.cell_y};
    ds->SetGeoTransform(gt);
    if (!dem.projection_wkt.empty()) ds->SetProjection(dem.projection_wkt.c_str());
    GDALRasterBand* band = ds->GetRasterBand(1);
    band->SetNoDataValue(kNoData);
    std::vector<float> values(dem.z.size());
    for (std::size_t i = 0; i < values.size(); ++i) {
      values[i] = std::isnan(dem.z[i]) ? static_cast<float>(kNoData) : static_cast<float>(dem.z[i]);
    }
    if (band->RasterIO(GF_Write, 0, 0, dem.cols, dem.rows, values.data(), dem.cols, dem.rows, GDT_Float32, 0, 0) != CE_None) {
      ds.reset();
      std::filesystem::remove(tmp);
      throw FileError(path, std::string("GeoTIFF write failed: ") + CPLGetLastErrorMsg());
    }
  }
  commitTemporary(tmp, path);
}

}  // namespace itmnav::io
