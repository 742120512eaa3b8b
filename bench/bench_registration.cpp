// Scan matching against the peer (issue 18): our point-to-plane ICP against Open3D 0.16's
// (RegistrationICP with TransformationEstimationPointToPlane) on the same pair of sick360 scans
// of the MET preset (seed 1, 3.2 m apart), the same input clouds (both voxelized at 0.1 m), the
// same correspondence distance (0.5 m), the same iteration cap (30) and the same threads (the
// machine's: TBB for ours, OpenMP for Open3D). Timed: from the clouds to the answer (normals of
// the target, trees, iterations). Errors against the scans' true relative pose, from two starts:
// the truth itself (where the issue saw Open3D slide away) and the truth perturbed by 0.3 m and 3
// degrees. Medians of --runs runs.
//
// Usage: bench_registration [--runs N]
#include <open3d/Open3D.h>
#include <tbb/info.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstring>
#include <string>
#include <vector>

#include "itmnav/core/geometry.h"
#include "itmnav/registration/icp.h"
#include "itmnav/sim/lidar.h"
#include "itmnav/sim/terrain.h"
#include "itmnav/spatial/ray_caster.h"

namespace {

using namespace itmnav;
using Clock = std::chrono::steady_clock;
double msSince(Clock::time_point t) { return std::chrono::duration<double, std::milli>(Clock::now() - t).count(); }
double median(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  return v.empty() ? 0 : v[v.size() / 2];
}

std::vector<Point> pointsOf(const PolarScan& scan) {
  std::vector<Point> out;
  for (const auto& s : scan.samples) out.push_back(polarToCartesian(s));
  return out;
}

struct Errors {
  double translation_m, rotation_deg;
};
Errors errorsOf(const Pose& got, const Pose& truth) {
  return {(got.translation() - truth.translation()).norm(), Eigen::AngleAxisd(got.linear().transpose() * truth.linear()).angle() / kDegree};
}

}  // namespace

int main(int argc, char** argv) {
  int runs = 5;
  for (int i = 1; i + 1 < argc; ++i)
    if (!std::strcmp(argv[i], "--runs")) runs = std::max(1, std::stoi(argv[i + 1]));
  const sim::World w = sim::makeMetWorld(1);
  const spatial::RayCaster caster(w.mesh);
  const Pose at_a = sim::sensorPoseAt(caster, 30, 15, 0, 0.8), at_b = sim::sensorPoseAt(caster, 33.2, 15, 0, 0.8);
  const PolarScan a = sim::simulateScan(caster, at_a, sim::sensorPreset("sick360"));
  const PolarScan b = sim::simulateScan(caster, at_b, sim::sensorPreset("sick360"));
  const Pose truth = at_a.inverse() * at_b;  // b's frame in a's: source b, target a
  const double voxel = 0.1, max_distance = 0.5;
  const int iterations = 30;
  const std::vector<Point> source = registration::voxelDownsample(pointsOf(b), voxel);
  const std::vector<Point> target = registration::voxelDownsample(pointsOf(a), voxel);
  std::printf("pair: sick360 scans of MET seed 1, %zu and %zu returns, 3.2 m apart; voxelized at %.1f m: source %zu, target %zu points; "
              "max distance %.1f m, %d iterations, %d threads\n",
              b.samples.size(), a.samples.size(), voxel, source.size(), target.size(), max_distance, iterations,
              tbb::info::default_concurrency());
  open3d::geometry::PointCloud o3d_source, o3d_target_points;
  o3d_source.points_ = source;
  o3d_target_points.points_ = target;
  const Pose perturbed = truth * makePose(Point(0.25, -0.15, 0.05), 3 * kDegree);
  for (const auto& [label, init] : {std::pair<const char*, Pose>{"from the truth", truth}, {"from 0.3 m, 3 deg off", perturbed}}) {
    std::vector<double> ours_ms, normals_ms, peer_ms, peer_normals_ms;
    Errors ours{}, peer{};
    int ours_iterations = 0;
    for (int run = 0; run < runs; ++run) {
      auto t = Clock::now();
      const registration::OrientedCloud oriented = registration::withNormals(target, Point::Zero(), 12);
      normals_ms.push_back(msSince(t));
      registration::IcpOptions o;
      o.max_distance_m = max_distance;
      o.max_iterations = iterations;
      const registration::IcpResult r = registration::pointToPlaneIcp(source, oriented, init, o);
      ours_ms.push_back(msSince(t));
      ours = errorsOf(r.transform, truth);
      ours_iterations = r.iterations;
      t = Clock::now();
      open3d::geometry::PointCloud o3d_target = o3d_target_points;
      o3d_target.EstimateNormals(open3d::geometry::KDTreeSearchParamKNN(12));
      peer_normals_ms.push_back(msSince(t));
      const auto result = open3d::pipelines::registration::RegistrationICP(
          o3d_source, o3d_target, max_distance, init.matrix(), open3d::pipelines::registration::TransformationEstimationPointToPlane(),
          open3d::pipelines::registration::ICPConvergenceCriteria(1e-6, 1e-6, iterations));
      peer_ms.push_back(msSince(t));
      Pose got = Pose::Identity();
      got.matrix() = result.transformation_;
      peer = errorsOf(got, truth);
    }
    std::printf("%-22s ours %7.1f ms, error %.4f m %.4f deg | Open3D %7.1f ms, error %.4f m %.4f deg | Open3D / ours %.2fx\n", label,
                median(ours_ms), ours.translation_m, ours.rotation_deg, median(peer_ms), peer.translation_m, peer.rotation_deg,
                median(peer_ms) / median(ours_ms));
    std::printf("%-22s ours: normals %.1f ms, then %d iterations; Open3D: normals %.1f ms\n", "", median(normals_ms), ours_iterations,
                median(peer_normals_ms));
  }
  return 0;
}
