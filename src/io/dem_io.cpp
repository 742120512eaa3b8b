#include "itmnav/io/dem_io.h"

#include <cpl_conv.h>
#include <cpl_error.h>
#include <gdal_priv.h>

#include <cctype>
#include <cmath>
#include <filesystem>
#include <limits>
#include <memory>
#include <mutex>

#include "itmnav/core/errors.h"
#include "itmnav/io/atomic_file.h"
#include "itmnav/io/text_parsing.h"

namespace itmnav::io {
namespace {
/// No planet's surface lies farther than this from its datum (Olympus Mons: +21.9 km; the
/// Mariana trench: -11 km): a larger value is not an elevation, and would overflow the
/// single-precision ray casting the worlds are built on.
constexpr double kMaxElevation = 100000;
/// 2^26 cells (a 8192 x 8192 grid, 512 MB as doubles): the largest DEM read whole. Larger ones
/// are cropped or resampled with gdal_translate first.
constexpr double kMaxDemCells = 67108864;
constexpr int kMaxDemBands = 16;

/// GDAL's ESRI ASCII reader takes values in sequence whatever the lines, so a header that
/// disagrees with its data is re-flowed without a word. The rule here: after the header, one
/// line per row, each of exactly ncols numbers.
void checkEsriAsciiLayout(const std::string& path) {
  const std::string text = readWholeFile(path);
  LineReader lines(path, text);
  std::string_view line;
  std::int64_t ncols = -1, nrows = -1, data_rows = 0;
  std::vector<std::string_view> tokens;
  while (lines.next(line)) {
    tokens = splitWhitespace(line);
    if (tokens.empty()) continue;
    if (data_rows == 0 && !tokens[0].empty() && std::isalpha(static_cast<unsigned char>(tokens[0][0]))) {
      std::string key(tokens[0]);
      for (char& ch : key) ch = static_cast<char>(std::tolower(static_cast<unsigned char>(ch)));
      if (tokens.size() != 2) throw ParseError(lines.location(), key, "one value after the key", std::string(line));
      if (key == "ncols") ncols = parseInt(tokens[1], lines.location(), "ncols");
      if (key == "nrows") nrows = parseInt(tokens[1], lines.location(), "nrows");
      continue;
    }
    if (ncols <= 0 || nrows <= 0) throw ParseError(lines.location(), "ncols/nrows", "positive ncols and nrows in the header", std::string(line));
    ++data_rows;
    if (data_rows > nrows) {
      throw ParseError(lines.location(), "rows", std::to_string(nrows) + " rows of data (nrows)", "more rows");
    }
    if (static_cast<std::int64_t>(tokens.size()) != ncols) {
      throw ParseError(lines.location(), "row " + std::to_string(data_rows - 1),
                       std::to_string(ncols) + " values (ncols)", std::to_string(tokens.size()) + " values");
    }
    for (const auto& t : tokens) parseDouble(t, lines.location(), "elevation");
  }
  if (data_rows != nrows) {
    throw ParseError({path, lines.lineNumber(), std::nullopt}, "rows", std::to_string(nrows) + " rows of data (nrows)",
                     std::to_string(data_rows) + " rows");
  }
}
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
  requireReadableFile(path);
  CPLErrorReset();
  // Only the DEM formats itmnav documents: GDAL's other drivers (XYZ point lists, say) would
  // grid a few bytes of text into a raster of any size.
  static const char* const kDemDrivers[] = {"GTiff", "AAIGrid", "PDS", "PDS4", "ISIS3", "ISIS2", nullptr};
  DatasetPtr ds(static_cast<GDALDataset*>(
      GDALOpenEx(path.c_str(), GDAL_OF_RASTER | GDAL_OF_READONLY, kDemDrivers, nullptr, nullptr)));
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
  if (!ds) {  // GDAL's own message stays out of ours: it names its internals, not the user's file
    throw ParseError({path, std::nullopt, std::nullopt}, "raster", "a DEM: GeoTIFF, ESRI ASCII grid, PDS/PDS4 or ISIS cube",
                     "unrecognized or corrupt content");
  }
  if (ds->GetRasterCount() < 1) throw ParseError({path, std::nullopt, std::nullopt}, "bands", "at least one raster band", "none");
  // A DEM is band 1; a file of thousands of pixel-interleaved bands would have GDAL read them
  // all with it (a fuzz finding: 38 GB asked for by 570 bytes).
  if (ds->GetRasterCount() > kMaxDemBands) {
    throw ParseError({path, std::nullopt, std::nullopt}, "bands", "at most " + std::to_string(kMaxDemBands) + " raster bands (a DEM)",
                     std::to_string(ds->GetRasterCount()) + " bands");
  }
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
  const double cells = static_cast<double>(ds->GetRasterXSize()) * ds->GetRasterYSize();
  if (cells > kMaxDemCells) {
    throw ParseError({path, std::nullopt, std::nullopt}, "raster size",
                     "at most 2^26 cells (crop or resample it with gdal_translate)",
                     std::to_string(ds->GetRasterXSize()) + " x " + std::to_string(ds->GetRasterYSize()) + " cells");
  }
  if (ds->GetDriver() && std::string(ds->GetDriver()->GetDescription()) == "AAIGrid") checkEsriAsciiLayout(path);
  if (!std::isfinite(gt[0]) || !std::isfinite(gt[3]) || !(std::abs(gt[1]) < 1e6) || !(std::abs(gt[5]) < 1e6)) {
    throw ParseError({path, std::nullopt, std::nullopt}, "geotransform", "a finite origin and cell sizes below 1000 km",
                     std::to_string(gt[0]) + ", " + std::to_string(gt[1]) + ", " + std::to_string(gt[3]) + ", " + std::to_string(gt[5]));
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
  if (char** items = ds->GetMetadata()) {
    for (char** item = items; *item; ++item) {
      char* key = nullptr;
      const char* value = CPLParseNameValue(*item, &key);
      if (key && value) dem.metadata[key] = value;
      CPLFree(key);
    }
  }
  dem.z.resize(static_cast<std::size_t>(dem.cols) * dem.rows);
  GDALRasterBand* band = ds->GetRasterBand(1);
  CPLErrorReset();
  if (band->RasterIO(GF_Read, 0, 0, dem.cols, dem.rows, dem.z.data(), dem.cols, dem.rows, GDT_Float64, 0, 0) != CE_None) {
    throw ParseError({path, std::nullopt, std::nullopt}, "raster data", "readable elevation values",
                     "data that cannot be decoded (truncated or corrupt)");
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
    for (const auto& [key, value] : dem.metadata) ds->SetMetadataItem(key.c_str(), value.c_str());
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
