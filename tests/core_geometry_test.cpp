#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <random>
#include <vector>

#include "itmnav/core/dem.h"
#include "itmnav/core/geometry.h"

namespace itmnav {

TEST(Geometry, PolarRoundTrip) {
  for (double az : {0.0, 0.5, 3.0, 6.2}) {
    for (double el : {-1.5, -0.3, 0.0, 0.7}) {
      PolarSample s{az, el, 7.5};
      const PolarSample back = cartesianToPolar(polarToCartesian(s));
      EXPECT_NEAR(back.azimuth, az, 1e-12);
      EXPECT_NEAR(back.elevation, el, 1e-12);
      EXPECT_NEAR(back.range, 7.5, 1e-12);
    }
  }
}

TEST(Geometry, WrapAngles) {
  EXPECT_NEAR(wrapTwoPi(-0.1), 2 * M_PI - 0.1, 1e-12);
  EXPECT_NEAR(wrapTwoPi(2 * M_PI + 0.2), 0.2, 1e-12);
  EXPECT_GE(wrapTwoPi(-1e-18), 0.0);
  EXPECT_LT(wrapTwoPi(-1e-18), 2 * M_PI);
  EXPECT_NEAR(wrapPi(3 * M_PI / 2), -M_PI / 2, 1e-12);
}

// wrapTwoPi's shortcuts within a turn either side return, bit for bit, what fmod leads to.
TEST(Geometry, WrapTwoPiShortcutsMatchFmod) {
  auto byFmod = [](double angle) {
    double a = std::fmod(angle, 2 * M_PI);
    if (a < 0) a += 2 * M_PI;
    if (a >= 2 * M_PI) a = 0;
    return a;
  };
  auto same = [](double a, double b) { return std::memcmp(&a, &b, sizeof a) == 0; };
  std::mt19937_64 rng(7);
  std::uniform_real_distribution<double> turns(-2.5, 2.5);
  std::vector<double> angles = {-2 * M_PI, std::nextafter(-2 * M_PI, 0.0), -1e-300, -4.9e-324, -1e-18, 2 * M_PI,
                                std::nextafter(4 * M_PI, 0.0), 4 * M_PI, -M_PI, M_PI - 1e-16};
  for (int i = 0; i < 200000; ++i) angles.push_back(turns(rng) * 2 * M_PI * (i % 4 == 0 ? 1e-9 : 1.0));
  for (double x : angles) {
    if (x >= 0 && x < 2 * M_PI) continue;  // returned unchanged, as fmod would
    ASSERT_TRUE(same(wrapTwoPi(x), byFmod(x))) << x;
  }
}

TEST(Geometry, PoseFromYaw) {
  const Pose p = makePose(Point(1, 2, 3), M_PI / 2);
  const Point q = p * Point(1, 0, 0);
  EXPECT_NEAR(q.x(), 1, 1e-12);
  EXPECT_NEAR(q.y(), 3, 1e-12);
  EXPECT_NEAR(q.z(), 3, 1e-12);
}

TEST(Dem, BilinearBetweenCentres) {
  Dem d;
  d.cols = 2;
  d.rows = 2;
  d.origin_x = 0;
  d.origin_y = 2;
  d.z = {0, 1, 2, 3};  // top row 0 1, bottom row 2 3
  EXPECT_NEAR(d.heightAt(0.5, 1.5), 0, 1e-12);
  EXPECT_NEAR(d.heightAt(1.5, 0.5), 3, 1e-12);
  EXPECT_NEAR(d.heightAt(1.0, 1.0), 1.5, 1e-12);
  EXPECT_TRUE(std::isnan(d.heightAt(3.0, 1.0)));
  d.z[3] = std::nan("");
  EXPECT_TRUE(std::isnan(d.heightAt(1.0, 1.0)));
}

}  // namespace itmnav
