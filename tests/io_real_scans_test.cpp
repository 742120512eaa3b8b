// The real captures in ../shared/data, read as they are.
#include <gtest/gtest.h>

#include <cmath>

#include "itmnav/core/geometry.h"
#include "itmnav/io/scan_io.h"
#include "test_util.h"

namespace itmnav {
namespace {

PolarScan readShared(const std::string& relative) {
  const std::string path = test::sharedData(relative);
  if (path.empty()) return {};
  return io::readScan(path);
}

#define SKIP_IF_ABSENT(rel)                                                            \
  if (test::sharedData(rel).empty()) GTEST_SKIP() << "../shared/data/" << rel << " is absent"

TEST(RealScans, OusterOs0_128) {
  const char* rel = "ouster-sdk-range-images/OS-0-128-U1_v2.3.0_1024x10.polar.csv";
  SKIP_IF_ABSENT(rel);
  const PolarScan s = readShared(rel);
  EXPECT_EQ(s.samples.size(), 97299u);
  EXPECT_EQ(s.rows, 128);
  EXPECT_EQ(s.cols, 1024);
  EXPECT_EQ(s.sensor, "OS-0-128");
  EXPECT_EQ(io::detectScanFormat(test::sharedData(rel)), "ouster-csv");
}

TEST(RealScans, OusterOs1_32MatchesItsCartesianColumns) {
  const char* rel = "ouster-sdk-range-images/OS-1-32-G_v2.1.1_1024x10.polar.csv";
  SKIP_IF_ABSENT(rel);
  const PolarScan s = readShared(rel);
  EXPECT_EQ(s.samples.size(), 27310u);
  EXPECT_EQ(s.rows, 32);
  // First line of the file: az 4.22 deg, el 12.75 deg, r 12.958 -> x 12.605, y 0.929, z 2.856
  // (Ouster's x,y,z include the 15.8 mm beam offset, hence the 2 cm tolerance).
  const PolarSample& p = s.samples.front();
  const Point xyz = polarToCartesian(p);
  EXPECT_NEAR(xyz.x(), 12.605, 0.03);
  EXPECT_NEAR(xyz.y(), 0.929, 0.03);
  EXPECT_NEAR(xyz.z(), 2.856, 0.03);
}

TEST(RealScans, VelodyneVlp16Rotation) {
  const char* rel = "mrpt-vlp16-single-rotation/vlp16_scan.polar.csv";
  SKIP_IF_ABSENT(rel);
  const PolarScan s = readShared(rel);
  EXPECT_EQ(s.samples.size(), 22591u);
  EXPECT_EQ(s.rows, 16);
  EXPECT_EQ(s.cols, 1800);
  // Row 0 is the top laser (+15 deg); rows descend in elevation.
  for (const auto& p : s.samples) {
    EXPECT_NEAR(p.elevation, (15.0 - 2.0 * p.row) * M_PI / 180.0, 1e-9);
  }
  // First data line: laser 0 (-15 deg) at Velodyne azimuth 3.43 deg (clockwise from +y),
  // i.e. x = r cos(el) sin(az) > 0 small, y = r cos(el) cos(az) large.
  const PolarSample& p = s.samples.front();
  const Point xyz = polarToCartesian(p);
  const double az = 3.43 * M_PI / 180, el = -15 * M_PI / 180;
  EXPECT_NEAR(xyz.x(), 7.992 * std::cos(el) * std::sin(az), 1e-6);
  EXPECT_NEAR(xyz.y(), 7.992 * std::cos(el) * std::cos(az), 1e-6);
}

}  // namespace
}  // namespace itmnav
