#include "test_util.h"

#include <array>
#include <cstdio>
#include <fstream>
#include <random>
#include <sstream>
#include <sys/wait.h>

#include "itmnav/sim/lidar.h"
#include "itmnav/spatial/ray_caster.h"

namespace itmnav::test {

namespace fs = std::filesystem;

TempDir::TempDir() {
  std::random_device rd;
  path_ = fs::temp_directory_path() / ("itmnav_test_" + std::to_string(rd()) + std::to_string(rd()));
  fs::create_directories(path_);
}

TempDir::~TempDir() {
  std::error_code ec;
  fs::remove_all(path_, ec);
}

std::string sharedData(const std::string& relative) {
  const fs::path p = fs::path(ITMNAV_SHARED_DATA) / relative;
  return fs::exists(p) ? p.string() : std::string();
}

void writeText(const std::string& path, const std::string& text) {
  std::ofstream out(path, std::ios::binary);
  out << text;
}

std::string readText(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

TriangleMesh makePlane(double half, int n, double z) {
  TriangleMesh m;
  const double step = 2 * half / n;
  for (int j = 0; j <= n; ++j) {
    for (int i = 0; i <= n; ++i) m.vertices.emplace_back(-half + i * step, -half + j * step, z);
  }
  for (int j = 0; j < n; ++j) {
    for (int i = 0; i < n; ++i) {
      const int a = j * (n + 1) + i, b = a + 1, c = a + n + 2, d = a + n + 1;
      m.triangles.emplace_back(a, b, c);
      m.triangles.emplace_back(a, c, d);
    }
  }
  return m;
}

void appendBox(TriangleMesh& m, const Point& lo, const Point& hi) {
  const int base = static_cast<int>(m.vertices.size());
  for (int k = 0; k < 8; ++k) {
    m.vertices.emplace_back(k & 1 ? hi.x() : lo.x(), k & 2 ? hi.y() : lo.y(), k & 4 ? hi.z() : lo.z());
  }
  const int quads[6][4] = {{0, 2, 3, 1}, {4, 5, 7, 6}, {0, 1, 5, 4}, {2, 6, 7, 3}, {0, 4, 6, 2}, {1, 3, 7, 5}};
  for (const auto& q : quads) {
    m.triangles.emplace_back(base + q[0], base + q[1], base + q[2]);
    m.triangles.emplace_back(base + q[0], base + q[2], base + q[3]);
  }
}

int runCli(const std::string& args, std::string* output) {
  const std::string command = std::string(ITMNAV_CLI) + " " + args + " 2>&1";
  FILE* pipe = popen(command.c_str(), "r");
  if (!pipe) return -1;
  std::array<char, 4096> buffer{};
  std::string out;
  std::size_t n;
  while ((n = fread(buffer.data(), 1, buffer.size(), pipe)) > 0) out.append(buffer.data(), n);
  const int status = pclose(pipe);
  if (output) *output = out;
  return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
}

PolarScan boxScan(double range_noise_m, double azimuth_step_deg) {
  TriangleMesh world = makePlane(30, 6, 0.0);
  appendBox(world, Point(4.0, -0.6, -0.1), Point(4.5, 0.6, 0.4));
  const spatial::RayCaster caster(world);
  sim::LidarOptions o = sim::sensorPreset("sick360");
  o.range_noise_m = range_noise_m;
  o.azimuth_step_deg = azimuth_step_deg;
  o.elevation_step_deg = 0.5;
  o.max_range_m = 12;
  return sim::simulateScan(caster, sim::sensorPoseAt(caster, 0, 0, 0, 0.8), o);
}

BoxScanPair boxScansFromEitherSide() {
  TriangleMesh world = makePlane(20, 40, 0);
  appendBox(world, Point(-0.5, -0.5, 0), Point(0.5, 0.5, 1.0));
  const spatial::RayCaster caster(world);
  sim::LidarOptions lidar = sim::sensorPreset("sick360");
  lidar.azimuth_step_deg = 1.0;
  lidar.elevation_step_deg = 0.5;
  lidar.max_range_m = 15;
  BoxScanPair p;
  p.pa = sim::sensorPoseAt(caster, -4, 0, 0, 0.8);
  p.pb = sim::sensorPoseAt(caster, 4, 0, M_PI, 0.8);
  lidar.seed = 1;
  p.a = sim::simulateScan(caster, p.pa, lidar);
  lidar.seed = 2;
  p.b = sim::simulateScan(caster, p.pb, lidar);
  return p;
}

}  // namespace itmnav::test
