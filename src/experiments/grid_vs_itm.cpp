#include "itmnav/experiments/grid_vs_itm.h"

#include <tbb/parallel_for.h>

#include <algorithm>
#include <cmath>
#include <sstream>
#include <tuple>

#include "itmnav/core/geometry.h"
#include "itmnav/sim/lidar.h"
#include "itmnav/sim/random.h"
#include "itmnav/spatial/ray_caster.h"

namespace itmnav::experiments {
namespace {

struct Errors {
  std::vector<double> values;
  nlohmann::json summary() {
    if (values.empty()) return {{"samples", 0}};
    std::sort(values.begin(), values.end());
    double sum = 0, sq = 0;
    for (double v : values) sum += v, sq += v * v;
    const double n = double(values.size());
    return {{"samples", values.size()}, {"mean_m", sum / n}, {"rms_m", std::sqrt(sq / n)},
            {"p95_m", values[static_cast<std::size_t>(0.95 * (n - 1))]}, {"max_m", values.back()}};
  }
};

}  // namespace

nlohmann::json runGridVsItm(const GridVsItmOptions& o) {
  const sim::World world = sim::makeMetWorld(o.seed, o.terrain);
  const spatial::RayCaster truth(world.mesh);
  sim::Rng rng(sim::hashCombine(o.seed, 0x6219));
  std::vector<std::array<double, 3>> where;
  for (int i = 0; i < o.scans; ++i) where.push_back({rng.uniform(2, world.width_m - 2), rng.uniform(2, world.depth_m - 2), rng.uniform(0, 2 * M_PI)});
  struct PerScan {
    Errors itm, grid;
    double itm_points = 0, cells = 0, cell_m = 0, fictitious = 0, fictitious_in_range = 0, cells_in_range = 0, lattice_in_range = 0,
           itm_covered = 0;
  };
  std::vector<PerScan> per(where.size());
  tbb::parallel_for(std::size_t{0}, where.size(), [&](std::size_t s) {
    sim::LidarOptions lidar = sim::sensorPreset("sick360");
    lidar.seed = s + 1;
    const Pose pose = sim::sensorPoseAt(truth, where[s][0], where[s][1], where[s][2], lidar.mast_height_m);
    const PolarScan scan = sim::simulateScan(truth, pose, lidar);
    const auto result = terrain::buildItmFromScan(scan, [&] {
      auto p = o.pipeline;
      return p;
    }());
    PerScan& r = per[s];
    r.itm_points = double(result.decimated.vertexCount());
    if (result.decimated.triangleCount() == 0) return;
    const spatial::RayCaster itm(terrain::worldFrameMesh(result.decimated));
    // The grid: as many cells as ITM points over the 2R x 2R square about the sensor.
    const double R = o.effective_range_m;
    const int n = std::max(1, static_cast<int>(std::lround(std::sqrt(r.itm_points))));
    const double cell = 2 * R / n;
    r.cells = double(n) * n;
    r.cell_m = cell;
    const Point c = pose.translation();
    std::vector<double> sum(static_cast<std::size_t>(n) * n, 0.0);
    std::vector<int> count(sum.size(), 0);
    for (const auto& smp : scan.samples) {
      const Point w = pose * polarToCartesian(smp);
      const int i = static_cast<int>(std::floor((w.x() - (c.x() - R)) / cell)), j = static_cast<int>(std::floor((w.y() - (c.y() - R)) / cell));
      if (i < 0 || j < 0 || i >= n || j >= n) continue;
      sum[static_cast<std::size_t>(j) * n + i] += w.z();
      ++count[static_cast<std::size_t>(j) * n + i];
    }
    for (int j = 0; j < n; ++j) {
      for (int i = 0; i < n; ++i) {
        const bool empty = count[static_cast<std::size_t>(j) * n + i] == 0;
        const double dx = c.x() - R + (i + 0.5) * cell - c.x(), dy = c.y() - R + (j + 0.5) * cell - c.y();
        const bool in_range = std::hypot(dx, dy) <= R && truth.heightAt(c.x() + dx, c.y() + dy).has_value();
        r.fictitious += empty;
        r.cells_in_range += in_range;
        r.fictitious_in_range += empty && in_range;
      }
    }
    // Errors against the truth on a 10 cm lattice within the effective range.
    for (double y = c.y() - R; y <= c.y() + R; y += 0.1) {
      for (double x = c.x() - R; x <= c.x() + R; x += 0.1) {
        if (std::hypot(x - c.x(), y - c.y()) > R) continue;
        const auto z = truth.heightAt(x, y);
        if (!z) continue;
        ++r.lattice_in_range;
        if (const auto zi = itm.heightAt(x, y)) {
          r.itm.values.push_back(std::abs(*zi - *z));
          ++r.itm_covered;
        }
        const int i = static_cast<int>(std::floor((x - (c.x() - R)) / cell)), j = static_cast<int>(std::floor((y - (c.y() - R)) / cell));
        if (i < 0 || j < 0 || i >= n || j >= n) continue;
        const std::size_t k = static_cast<std::size_t>(j) * n + i;
        if (count[k] > 0) r.grid.values.push_back(std::abs(sum[k] / count[k] - *z));
      }
    }
  });
  Errors itm, grid;
  double points = 0, cells = 0, cell_m = 0, fict = 0, fict_range = 0, cells_range = 0, lattice = 0, covered = 0, grid_samples = 0;
  for (auto& p : per) {
    itm.values.insert(itm.values.end(), p.itm.values.begin(), p.itm.values.end());
    grid.values.insert(grid.values.end(), p.grid.values.begin(), p.grid.values.end());
    points += p.itm_points, cells += p.cells, cell_m += p.cell_m, fict += p.fictitious, fict_range += p.fictitious_in_range;
    cells_range += p.cells_in_range, lattice += p.lattice_in_range, covered += p.itm_covered, grid_samples += double(p.grid.values.size());
  }
  const double k = std::max(1, o.scans);
  return {{"scans", o.scans},
          {"seed", o.seed},
          {"effective_range_m", o.effective_range_m},
          {"itm_points_mean", points / k},
          {"grid_cells_mean", cells / k},
          {"grid_cell_m_mean", cell_m / k},
          {"fictitious_cells_mean", fict / k},
          {"fictitious_share", cells > 0 ? fict / cells : 0.0},
          {"fictitious_share_in_range", cells_range > 0 ? fict_range / cells_range : 0.0},
          {"itm_coverage", lattice > 0 ? covered / lattice : 0.0},
          {"grid_observed_coverage", lattice > 0 ? grid_samples / lattice : 0.0},
          {"itm_error", itm.summary()},
          {"grid_error_observed_cells", grid.summary()}};
}

std::string formatGridVsItm(const nlohmann::json& r) {
  std::ostringstream s;
  char line[256];
  std::snprintf(line, sizeof line, "ITM vs grid of equal storage: %d sick360 scans, %.0f m range; ITM %.0f points, grid %.0f cells of %.2f m\n",
                r["scans"].get<int>(), r["effective_range_m"].get<double>(), r["itm_points_mean"].get<double>(),
                r["grid_cells_mean"].get<double>(), r["grid_cell_m_mean"].get<double>());
  s << line;
  std::snprintf(line, sizeof line, "%-28s %9s %9s %9s %9s %10s\n", "vertical error vs truth", "mean m", "rms m", "p95 m", "max m", "covered");
  s << line;
  for (const auto& [name, key, cov] : {std::tuple{"ITM", "itm_error", "itm_coverage"}, std::tuple{"grid (observed cells)", "grid_error_observed_cells", "grid_observed_coverage"}}) {
    const auto& e = r[key];
    if (e["samples"].get<double>() == 0) continue;
    std::snprintf(line, sizeof line, "%-28s %9.4f %9.4f %9.4f %9.3f %9.1f%%\n", name, e["mean_m"].get<double>(), e["rms_m"].get<double>(),
                  e["p95_m"].get<double>(), e["max_m"].get<double>(), 100 * r[cov].get<double>());
    s << line;
  }
  std::snprintf(line, sizeof line, "fictitious grid cells (no return): %.0f per scan, %.1f%% of the square, %.1f%% of the cells within range\n",
                r["fictitious_cells_mean"].get<double>(), 100 * r["fictitious_share"].get<double>(), 100 * r["fictitious_share_in_range"].get<double>());
  s << line;
  return s.str();
}

}  // namespace itmnav::experiments
