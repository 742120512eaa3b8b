#include <gtest/gtest.h>

#include "itmnav/core/errors.h"
#include "itmnav/io/dem_io.h"
#include "itmnav/io/file_info.h"
#include "itmnav/io/ply.h"
#include "itmnav/io/scan_io.h"
#include "test_util.h"

namespace itmnav {
namespace {

TEST(FileInfo, DescribesScansMeshesAndDems) {
  test::TempDir dir;
  PolarScan scan;
  scan.samples = {{0.0, -0.5, 2.0}, {1.0, -0.4, 3.0}};
  io::writeScan(dir.file("s.csv"), scan);
  io::writeScan(dir.file("s.ply"), scan);
  const auto s = io::describeFile(dir.file("s.csv"));
  EXPECT_EQ(s["kind"], "scan");
  EXPECT_EQ(s["format"], "itmnav-csv");
  EXPECT_EQ(s["returns"], 2);
  EXPECT_DOUBLE_EQ(s["range_max_m"].get<double>(), 3.0);
  EXPECT_EQ(io::describeFile(dir.file("s.ply"))["kind"], "scan");

  io::writePly(dir.file("m.ply"), test::makePlane(2, 2, 1.0));
  const auto m = io::describeFile(dir.file("m.ply"));
  EXPECT_EQ(m["kind"], "mesh");
  EXPECT_EQ(m["format"], "ply-binary_little_endian");
  EXPECT_EQ(m["triangles"], 8);
  EXPECT_DOUBLE_EQ(m["bounds"]["max"][0].get<double>(), 2.0);

  Dem d;
  d.cols = 3;
  d.rows = 2;
  d.z = {1, 2, 3, 4, std::nan(""), 6};
  io::writeDemGeoTiff(dir.file("d.tif"), d);
  const auto dem = io::describeFile(dir.file("d.tif"));
  EXPECT_EQ(dem["kind"], "dem");
  EXPECT_EQ(dem["format"], "GTiff");
  EXPECT_EQ(dem["missing"], 1);
  EXPECT_DOUBLE_EQ(dem["bounds"]["max"][2].get<double>(), 6.0);
}

TEST(FileInfo, UnknownContentIsAnError) {
  test::TempDir dir;
  test::writeText(dir.file("x.bin"), "hello world\n");
  EXPECT_THROW(io::describeFile(dir.file("x.bin")), ParseError);
  EXPECT_THROW(io::describeFile(dir.file("none")), FileError);
}

}  // namespace
}  // namespace itmnav
