#include "itmnav/io/dem_io.h"

#include <cctype>
#include <cmath>
#include <filesystem>
#include <limits>
#include <memory>
#include <mutex>

#include "itmnav/core/errors.h"
#include "itmnav/io/atomic_file.h"
#include "itmnav/io/text_parsing.h"
#include "gdal_runtime.h"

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

struct DatasetCloser {
  void operator()(GDALDatasetH d) const { gdal().GDALClose(d); }
};
using DatasetPtr = std::unique_ptr<std::remove_pointer_t<GDALDatasetH>, DatasetCloser>;

DatasetPtr openRaster(const std::string& path) {
  requireReadableFile(path);
  const GdalApi& g = gdal();
  g.CPLErrorReset();
  // Only the DEM formats itmnav documents: GDAL's other drivers (XYZ point lists, say) would
  // grid a few bytes of text into a raster of any size.
  static const char* const kDemDrivers[] = {"GTiff", "AAIGrid", "PDS", "PDS4", "ISIS3", "ISIS2", nullptr};
  return DatasetPtr(g.GDALOpenEx(path.c_str(), GDAL_OF_RASTER | GDAL_OF_READONLY, kDemDrivers, nullptr, nullptr));
}

}  // namespace

std::string demDriverName(const std::string& path) {
  const auto ds = openRaster(path);
  GDALDriverH driver = ds ? gdal().GDALGetDatasetDriver(ds.get()) : nullptr;
  return driver ? gdal().GDALGetDriverShortName(driver) : std::string();
}

Dem readDem(const std::string& path) {
  const auto ds = openRaster(path);
  const GdalApi& g = gdal();
  if (!ds) {  // GDAL's own message stays out of ours: it names its internals, not the user's file
    throw ParseError({path, std::nullopt, std::nullopt}, "raster", "a DEM: GeoTIFF, ESRI ASCII grid, PDS/PDS4 or ISIS cube",
                     "unrecognized or corrupt content");
  }
  if (g.GDALGetRasterCount(ds.get()) < 1) throw ParseError({path, std::nullopt, std::nullopt}, "bands", "at least one raster band", "none");
  // A DEM is band 1; a file of thousands of pixel-interleaved bands would have GDAL read them
  // all with it (a fuzz finding: 38 GB asked for by 570 bytes).
  if (g.GDALGetRasterCount(ds.get()) > kMaxDemBands) {
    throw ParseError({path, std::nullopt, std::nullopt}, "bands", "at most " + std::to_string(kMaxDemBands) + " raster bands (a DEM)",
                     std::to_string(g.GDALGetRasterCount(ds.get())) + " bands");
  }
  double gt[6];
  const bool has_transform = g.GDALGetGeoTransform(ds.get(), gt) == CE_None;
  if (!has_transform) {  // pixel grid: 1 m cells, row 0 on top, lower-left corner at (0, 0)
    const double fallback[6] = {0, 1, 0, static_cast<double>(g.GDALGetRasterYSize(ds.get())), 0, -1};
    std::copy(fallback, fallback + 6, gt);
  }
  if (has_transform && (gt[2] != 0 || gt[4] != 0)) {
    throw ParseError({path, std::nullopt, std::nullopt}, "geotransform", "a north-up grid (no rotation terms)",
                     std::to_string(gt[2]) + ", " + std::to_string(gt[4]));
  }
  const double cells = static_cast<double>(g.GDALGetRasterXSize(ds.get())) * g.GDALGetRasterYSize(ds.get());
  if (cells > kMaxDemCells) {
    throw ParseError({path, std::nullopt, std::nullopt}, "raster size",
                     "at most 2^26 cells (crop or resample it with gdal_translate)",
                     std::to_string(g.GDALGetRasterXSize(ds.get())) + " x " + std::to_string(g.GDALGetRasterYSize(ds.get())) + " cells");
  }
  if (GDALDriverH driver = g.GDALGetDatasetDriver(ds.get()); driver && std::string(g.GDALGetDriverShortName(driver)) == "AAIGrid") {
    checkEsriAsciiLayout(path);
  }
  if (!std::isfinite(gt[0]) || !std::isfinite(gt[3]) || !(std::abs(gt[1]) < 1e6) || !(std::abs(gt[5]) < 1e6)) {
    throw ParseError({path, std::nullopt, std::nullopt}, "geotransform", "a finite origin and cell sizes below 1000 km",
                     std::to_string(gt[0]) + ", " + std::to_string(gt[1]) + ", " + std::to_string(gt[3]) + ", " + std::to_string(gt[5]));
  }
  if (gt[1] <= 0 || gt[5] == 0) {
    throw ParseError({path, std::nullopt, std::nullopt}, "geotransform", "positive cell sizes", std::to_string(gt[1]) + ", " + std::to_string(gt[5]));
  }
  Dem dem;
  dem.cols = g.GDALGetRasterXSize(ds.get());
  dem.rows = g.GDALGetRasterYSize(ds.get());
  dem.cell_x = gt[1];
  dem.cell_y = std::abs(gt[5]);
  dem.origin_x = gt[0];
  dem.origin_y = gt[5] < 0 ? gt[3] : gt[3] + dem.rows * gt[5];
  if (const char* wkt = g.GDALGetProjectionRef(ds.get())) dem.projection_wkt = wkt;
  if (char** items = g.GDALGetMetadata(ds.get(), nullptr)) {
    for (char** item = items; *item; ++item) {
      char* key = nullptr;
      const char* value = g.CPLParseNameValue(*item, &key);
      if (key && value) dem.metadata[key] = value;
      g.VSIFree(key);
    }
  }
  dem.z.resize(static_cast<std::size_t>(dem.cols) * dem.rows);
  GDALRasterBandH band = g.GDALGetRasterBand(ds.get(), 1);
  g.CPLErrorReset();
  if (g.GDALRasterIO(band, GF_Read, 0, 0, dem.cols, dem.rows, dem.z.data(), dem.cols, dem.rows, GDT_Float64, 0, 0) != CE_None) {
    throw ParseError({path, std::nullopt, std::nullopt}, "raster data", "readable elevation values",
                     "data that cannot be decoded (truncated or corrupt)");
  }
  int has_nodata = 0;
  const double nodata = g.GDALGetRasterNoDataValue(band, &has_nodata);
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
  if (dem.cols <= 0 || dem.rows <= 0 || dem.z.size() != static_cast<std::size_t>(dem.cols) * dem.rows) {
    throw InvalidArgument(path + ": DEM has " + std::to_string(dem.z.size()) + " values for a " +
                          std::to_string(dem.rows) + "x" + std::to_string(dem.cols) + " grid");
  }
  const GdalApi& g = gdal();
  GDALDriverH driver = g.GDALGetDriverByName("GTiff");
  if (!driver) throw FileError(path, "GDAL has no GTiff driver");
  const auto tmp = temporarySibling(path);
  {
    char** create_options = nullptr;
    create_options = g.CSLSetNameValue(create_options, "COMPRESS", "DEFLATE");
    DatasetPtr ds(g.GDALCreate(driver, tmp.c_str(), dem.cols, dem.rows, 1, GDT_Float32, create_options));
    g.CSLDestroy(create_options);
    if (!ds) throw FileError(path, std::string("cannot create GeoTIFF: ") + g.CPLGetLastErrorMsg());
    double gt[6] = {dem.origin_x, dem.cell_x, 0, dem.origin_y, 0, -dem.cell_y};
    g.GDALSetGeoTransform(ds.get(), gt);
    if (!dem.projection_wkt.empty()) g.GDALSetProjection(ds.get(), dem.projection_wkt.c_str());
    for (const auto& [key, value] : dem.metadata) g.GDALSetMetadataItem(ds.get(), key.c_str(), value.c_str(), nullptr);
    GDALRasterBandH band = g.GDALGetRasterBand(ds.get(), 1);
    g.GDALSetRasterNoDataValue(band, kNoData);
    std::vector<float> values(dem.z.size());
    for (std::size_t i = 0; i < values.size(); ++i) {
      values[i] = std::isnan(dem.z[i]) ? static_cast<float>(kNoData) : static_cast<float>(dem.z[i]);
    }
    if (g.GDALRasterIO(band, GF_Write, 0, 0, dem.cols, dem.rows, values.data(), dem.cols, dem.rows, GDT_Float32, 0, 0) != CE_None) {
      ds.reset();
      std::filesystem::remove(tmp);
      throw FileError(path, std::string("GeoTIFF write failed: ") + g.CPLGetLastErrorMsg());
    }
  }
  commitTemporary(tmp, path);
}

}  // namespace itmnav::io
