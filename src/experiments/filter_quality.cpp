#include "itmnav/experiments/filter_quality.h"

#include <tbb/parallel_for.h>

#include <cmath>
#include <sstream>

#include "itmnav/core/geometry.h"
#include "itmnav/sim/lidar.h"
#include "itmnav/sim/random.h"
#include "itmnav/spatial/ray_caster.h"
#include "itmnav/terrain/polar_triangulation.h"

namespace itmnav::experiments {
namespace {

std::vector<terrain::FilterOptions> defaultSettings() {
  const terrain::FilterOptions d;
  std::vector<terrain::FilterOptions> s = {d};
  for (double r : {0.7, 0.9}) s.push_back(d), s.back().min_range_ratio = r;
  for (double p : {2.0, 4.0}) s.push_back(d), s.back().max_perimeter_m = p;
  for (double i : {85.0, 89.5}) s.push_back(d), s.back().max_incidence_deg = i;
  s.push_back(d), s.back().min_range_ratio = 0, s.back().max_perimeter_m = 1e9, s.back().max_incidence_deg = 90;  // no filter
  return s;
}

struct Accum {
  double kept_area = 0, kept_on = 0, visible_area = 0, visible_kept = 0;
  std::size_t removed_ratio = 0, removed_perimeter = 0, removed_incidence = 0;
};

}  // namespace

nlohmann::json runFilterQuality(const FilterQualityOptions& o) {
  const auto settings = o.settings.empty() ? defaultSettings() : o.settings;
  const sim::World world = sim::makeMetWorld(o.seed, o.terrain);
  const spatial::RayCaster caster(world.mesh);
  sim::Rng rng(sim::hashCombine(o.seed, 0xF11));
  std::vector<std::array<double, 3>> where;
  for (int i = 0; i < o.scans; ++i) where.push_back({rng.uniform(2, world.width_m - 2), rng.uniform(2, world.depth_m - 2), rng.uniform(0, 2 * M_PI)});
  std::vector<std::vector<Accum>> per_scan(where.size(), std::vector<Accum>(settings.size()));
  tbb::parallel_for(std::size_t{0}, where.size(), [&](std::size_t s) {
    sim::LidarOptions lidar = sim::sensorPreset("sick360");
    lidar.seed = s + 1;
    const Pose pose = sim::sensorPoseAt(caster, where[s][0], where[s][1], where[s][2], lidar.mast_height_m);
    const PolarScan scan = sim::simulateScan(caster, pose, lidar);
    const terrain::PolarMesh full = terrain::triangulatePolar(scan);
    // Label every triangle once: on the true surface or not, its area, within range or not.
    const std::size_t n = full.triangleCount();
    std::vector<char> on(n, 0), near(n, 0);
    std::vector<double> area(n, 0);
    const Point origin = pose.translation();
    for (std::size_t t = 0; t < n; ++t) {
      const auto& tri = full.mesh.triangles[t];
      const Point a = full.mesh.vertices[tri[0]], b = full.mesh.vertices[tri[1]], c = full.mesh.vertices[tri[2]];
      area[t] = 0.5 * (b - a).cross(c - a).norm();
      near[t] = ((a + b + c) / 3).norm() <= o.effective_range_m;
      bool ok = true;
      for (const Point& q : {Point((a + b + c) / 3), Point((a + b) / 2), Point((b + c) / 2), Point((c + a) / 2)}) {
        const Point w = pose * q;
        const double dist = (w - origin).norm();
        const auto hit = caster.cast(origin, (w - origin) / dist, dist + 2.0);
        if (!hit || std::abs(hit->distance - dist) > 0.05 + 0.005 * dist) {
          ok = false;
          break;
        }
      }
      on[t] = ok;
    }
    for (std::size_t k = 0; k < settings.size(); ++k) {
      terrain::FilterStats st;
      // Filter on the full mesh; kept triangles are identified by their vertex triples.
      const terrain::PolarMesh kept = terrain::filterArtifacts(full, settings[k], &st);
      Accum& acc = per_scan[s][k];
      acc.removed_ratio = st.range_ratio;
      acc.removed_perimeter = st.perimeter;
      acc.removed_incidence = st.incidence;
      std::vector<char> is_kept(n, 0);
      // The filters keep triangles in order, so walk both lists together.
      std::size_t j = 0;
      for (std::size_t t = 0; t < n && j < kept.triangleCount(); ++t) {
        const auto& tk = kept.mesh.triangles[j];
        const auto& tf = full.mesh.triangles[t];
        if (kept.sample[tk[0]] == full.sample[tf[0]] && kept.sample[tk[1]] == full.sample[tf[1]] && kept.sample[tk[2]] == full.sample[tf[2]]) {
          is_kept[t] = 1;
          ++j;
        }
      }
      for (std::size_t t = 0; t < n; ++t) {
        if (!near[t]) continue;
        if (is_kept[t]) {
          acc.kept_area += area[t];
          if (on[t]) acc.kept_on += area[t];
        }
        if (on[t]) {
          acc.visible_area += area[t];
          if (is_kept[t]) acc.visible_kept += area[t];
        }
      }
    }
  });
  nlohmann::json out = {{"scans", o.scans}, {"seed", o.seed}, {"effective_range_m", o.effective_range_m}, {"settings", nlohmann::json::array()}};
  for (std::size_t k = 0; k < settings.size(); ++k) {
    Accum total;
    for (const auto& scan : per_scan) {
      const Accum& a = scan[k];
      total.kept_area += a.kept_area;
      total.kept_on += a.kept_on;
      total.visible_area += a.visible_area;
      total.visible_kept += a.visible_kept;
      total.removed_ratio += a.removed_ratio;
      total.removed_perimeter += a.removed_perimeter;
      total.removed_incidence += a.removed_incidence;
    }
    const auto& f = settings[k];
    out["settings"].push_back({{"min_range_ratio", f.min_range_ratio},
                               {"max_perimeter_m", f.max_perimeter_m},
                               {"max_incidence_deg", f.max_incidence_deg},
                               {"precision", total.kept_area > 0 ? total.kept_on / total.kept_area : 0.0},
                               {"coverage", total.visible_area > 0 ? total.visible_kept / total.visible_area : 0.0},
                               {"removed_per_scan", {{"range_ratio", double(total.removed_ratio) / o.scans},
                                                     {"perimeter", double(total.removed_perimeter) / o.scans},
                                                     {"incidence", double(total.removed_incidence) / o.scans}}}});
  }
  return out;
}

std::string formatFilterQuality(const nlohmann::json& r) {
  std::ostringstream s;
  char line[256];
  s << "Filters on " << r["scans"] << " sick360 scans, within " << r["effective_range_m"].get<double>() << " m (first row: defaults)\n";
  std::snprintf(line, sizeof line, "%8s %10s %10s | %10s %10s | %10s %10s %10s\n", "ratio", "perim m", "incid deg", "precision", "coverage",
                "rm ratio", "rm perim", "rm incid");
  s << line;
  for (const auto& x : r["settings"]) {
    std::snprintf(line, sizeof line, "%8.2f %10.1f %10.1f | %9.2f%% %9.2f%% | %10.0f %10.0f %10.0f\n", x["min_range_ratio"].get<double>(),
                  std::min(x["max_perimeter_m"].get<double>(), 999.0), x["max_incidence_deg"].get<double>(), 100 * x["precision"].get<double>(),
                  100 * x["coverage"].get<double>(), x["removed_per_scan"]["range_ratio"].get<double>(),
                  x["removed_per_scan"]["perimeter"].get<double>(), x["removed_per_scan"]["incidence"].get<double>());
    s << line;
  }
  return s.str();
}

}  // namespace itmnav::experiments
