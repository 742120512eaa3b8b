#include <gtest/gtest.h>

#include <cmath>
#include <cstring>

#include "itmnav/core/errors.h"
#include "itmnav/io/dem_io.h"
#include "test_util.h"

namespace itmnav {
namespace {

using test::TempDir;

TEST(Dem, ReadsEsriAsciiWithNodataAsMissing) {
  TempDir dir;
  test::writeText(dir.file("d.asc"), "ncols 3\nnrows 2\nxllcorner 10\nyllcorner 20\ncellsize 2\nNODATA_value -9999\n"
                                     "1 2 3\n4 -9999 6\n");
  const Dem d = io::readDem(dir.file("d.asc"));
  EXPECT_EQ(d.cols, 3);
  EXPECT_EQ(d.rows, 2);
  EXPECT_DOUBLE_EQ(d.origin_x, 10);
  EXPECT_DOUBLE_EQ(d.origin_y, 24);
  EXPECT_DOUBLE_EQ(d.cell_x, 2);
  EXPECT_DOUBLE_EQ(d.at(0, 2), 3);
  EXPECT_TRUE(d.missing(1, 1));
  EXPECT_DOUBLE_EQ(d.at(1, 2), 6);
}

TEST(Dem, GeoTiffRoundTripKeepsNodata) {
  TempDir dir;
  Dem d;
  d.cols = 4;
  d.rows = 3;
  d.origin_x = 100;
  d.origin_y = 50;
  d.cell_x = d.cell_y = 0.5;
  for (int i = 0; i < 12; ++i) d.z.push_back(0.25 * i);
  d.z[5] = std::nan("");
  io::writeDemGeoTiff(dir.file("d.tif"), d);
  const Dem back = io::readDem(dir.file("d.tif"));
  EXPECT_EQ(io::demDriverName(dir.file("d.tif")), "GTiff");
  ASSERT_EQ(back.z.size(), d.z.size());
  EXPECT_DOUBLE_EQ(back.origin_x, 100);
  EXPECT_DOUBLE_EQ(back.origin_y, 50);
  EXPECT_DOUBLE_EQ(back.cell_y, 0.5);
  for (std::size_t i = 0; i < d.z.size(); ++i) {
    if (i == 5) EXPECT_TRUE(std::isnan(back.z[i]));
    else EXPECT_FLOAT_EQ(static_cast<float>(back.z[i]), static_cast<float>(d.z[i]));
  }
}

TEST(Dem, ReadsPds3Image) {
  TempDir dir;
  const int lines = 2, samples = 3;
  std::string raw;
  for (int i = 0; i < lines * samples; ++i) {
    float f = (i == 4) ? -3.4028226550889045e+38f : 700.0f + i;
    char b[4];
    std::memcpy(b, &f, 4);
    raw.append(b, 4);
  }
  test::writeText(dir.file("dem.img"), raw);
  test::writeText(dir.file("dem.lbl"),
                  "PDS_VERSION_ID = PDS3\r\nRECORD_TYPE = FIXED_LENGTH\r\nRECORD_BYTES = 12\r\nFILE_RECORDS = 2\r\n"
                  "^IMAGE = \"dem.img\"\r\nOBJECT = IMAGE\r\n  LINES = 2\r\n  LINE_SAMPLES = 3\r\n"
                  "  SAMPLE_TYPE = PC_REAL\r\n  SAMPLE_BITS = 32\r\n  BANDS = 1\r\n"
                  "  MISSING_CONSTANT = 16#FF7FFFFB#\r\nEND_OBJECT = IMAGE\r\nEND\r\n");
  const Dem d = io::readDem(dir.file("dem.lbl"));
  EXPECT_EQ(io::demDriverName(dir.file("dem.lbl")), "PDS");
  EXPECT_EQ(d.cols, 3);
  EXPECT_EQ(d.rows, 2);
  EXPECT_DOUBLE_EQ(d.at(0, 0), 700);
  EXPECT_DOUBLE_EQ(d.at(1, 2), 705);
  EXPECT_TRUE(d.missing(1, 1));
}

TEST(Dem, RealDemsRead) {
  const std::string mars = test::sharedData("hirise-dtm-crop-1m/mars_dtm.asc");
  const std::string earth = test::sharedData("earth-dems/DEM-kootenai_37x50_1x1.asc");
  if (mars.empty() || earth.empty()) GTEST_SKIP() << "../shared/data DEMs are absent";
  const Dem m = io::readDem(mars);
  EXPECT_EQ(m.cols, 70);
  EXPECT_EQ(m.rows, 120);
  EXPECT_NEAR(m.cell_x, 1.01, 1e-9);
  EXPECT_NEAR(m.at(0, 0), 784.3110, 1e-3);
  const Dem e = io::readDem(earth);
  EXPECT_EQ(e.cols, 50);
  EXPECT_EQ(e.rows, 37);
  EXPECT_DOUBLE_EQ(e.origin_x, 556440);
  EXPECT_DOUBLE_EQ(e.origin_y, 5394932 + 37);
}

TEST(Dem, GarbageIsParseErrorMissingIsFileError) {
  TempDir dir;
  test::writeText(dir.file("junk.tif"), "this is not a raster\n");
  EXPECT_THROW(io::readDem(dir.file("junk.tif")), ParseError);
  EXPECT_THROW(io::readDem(dir.file("absent.tif")), FileError);
}

TEST(Dem, FailedWriteLeavesOldFile) {
  TempDir dir;
  Dem d;
  d.cols = d.rows = 2;
  d.z = {1, 2, 3, 4};
  io::writeDemGeoTiff(dir.file("d.tif"), d);
  const std::string before = test::readText(dir.file("d.tif"));
  Dem bad = d;
  bad.z.pop_back();
  EXPECT_THROW(io::writeDemGeoTiff(dir.file("d.tif"), bad), InvalidArgument);
  EXPECT_EQ(test::readText(dir.file("d.tif")), before);
}

}  // namespace
}  // namespace itmnav
