// Shared helpers for the tests: temporary directories, the real-data folder, small meshes.
#pragma once

#include <filesystem>
#include <string>

#include "itmnav/core/types.h"

namespace itmnav::test {

/// True in the ASan/UBSan build (ITMNAV_SANITIZE): the slowest end-to-end equalities run in
/// the release build only, and say so when skipped.
#ifdef ITMNAV_SANITIZED_BUILD
constexpr bool kSanitizedBuild = true;
#else
constexpr bool kSanitizedBuild = false;
#endif

/// A fresh directory under the system temp dir, removed on destruction.
class TempDir {
 public:
  TempDir();
  ~TempDir();
  std::filesystem::path path() const { return path_; }
  std::string file(const std::string& name) const { return (path_ / name).string(); }

 private:
  std::filesystem::path path_;
};

/// `../shared/data/<relative>` if it exists, else empty (callers GTEST_SKIP with a message).
std::string sharedData(const std::string& relative);

void writeText(const std::string& path, const std::string& text);
std::string readText(const std::string& path);

/// A flat square plane at height z spanning [-half, half]^2, split into n x n quads.
TriangleMesh makePlane(double half, int n, double z);
/// Appends an axis-aligned closed box.
void appendBox(TriangleMesh& mesh, const Point& lo, const Point& hi);

/// A sick360-like scan (elevation step 0.5 degrees, 12 m range) of a plane with a box on it,
/// seen from 0.8 m: shadows, edges, grazing returns.
PolarScan boxScan(double range_noise_m, double azimuth_step_deg = 2.0);

/// Two sick360-like scans (1 degree by 0.5 degree, 15 m) of a 1 m box on flat ground, from
/// 4 m either side of it (a at x = -4 heading +x, b at x = 4 heading -x, 0.8 m up): each one's
/// shadow behind the box is open ground the other saw.
struct BoxScanPair {
  PolarScan a, b;
  Pose pa = Pose::Identity(), pb = Pose::Identity();  ///< sensor poses in the world
};
BoxScanPair boxScansFromEitherSide();

/// Runs the CLI with `args`, returns its exit code; stdout+stderr go to `output`.
int runCli(const std::string& args, std::string* output = nullptr);

}  // namespace itmnav::test
