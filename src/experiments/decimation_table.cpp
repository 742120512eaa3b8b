#include "itmnav/experiments/decimation_table.h"

#include <cmath>
#include <memory>
#include <mutex>
#include <sstream>

#include "itmnav/core/errors.h"
#include "itmnav/sim/lidar.h"
#include "itmnav/sim/random.h"
#include "itmnav/spatial/ray_caster.h"
#include "lazy_world.h"
#include "summary.h"

namespace itmnav::experiments {
namespace {

struct ScanResult {
  double points_in = 0, triangles_in = 0;  ///< the scan's returns; the filtered mesh's triangles
  double vertices_filtered = 0;            ///< the filtered mesh's vertices: the removed shares' denominator, as in itmnav mesh's report
  std::vector<double> points_out, triangles_out;
};

// Paper Table 1 (acceptable error 1.5 cm): {points mean, points std, triangles mean, triangles std}
// and per target {points kept, points %, points % std, triangles kept, triangles %, triangles % std}.
const nlohmann::json kPaper = {
    {"ilris3d",
     {{"points_mean", 31200}, {"points_std", 7840}, {"triangles_mean", 61700}, {"triangles_std", 15800},
      {"targets",
       {{{"points", 6530}, {"points_pct", 79.00}, {"points_pct_std", 0.74}, {"triangles", 12300}, {"triangles_pct", 80.00}, {"triangles_pct_std", 0.00}},
        {{"points", 3440}, {"points_pct", 88.86}, {"points_pct_std", 1.16}, {"triangles", 6190}, {"triangles_pct", 89.91}, {"triangles_pct_std", 0.75}},
        {{"points", 2090}, {"points_pct", 93.09}, {"points_pct_std", 2.31}, {"triangles", 3590}, {"triangles_pct", 94.01}, {"triangles_pct_std", 1.90}}}}}},
    {"sick360",
     {{"points_mean", 111000}, {"points_std", 10300}, {"triangles_mean", 216000}, {"triangles_std", 20100},
      {"targets",
       {{{"points", 23400}, {"points_pct", 78.91}, {"points_pct_std", 0.23}, {"triangles", 43300}, {"triangles_pct", 80.00}, {"triangles_pct_std", 0.00}},
        {{"points", 12500}, {"points_pct", 88.72}, {"points_pct_std", 0.27}, {"triangles", 21600}, {"triangles_pct", 90.00}, {"triangles_pct_std", 0.00}},
        {{"points", 6700}, {"points_pct", 93.69}, {"points_pct_std", 0.28}, {"triangles", 10900}, {"triangles_pct", 94.98}, {"triangles_pct_std", 0.14}}}}}}};

}  // namespace

namespace {

/// One scan per unit: sick360 scans first, then ilris3d; the world is built once per process.
class DecimationExperiment final : public SplitExperiment {
 public:
  explicit DecimationExperiment(DecimationExperimentOptions o) : o_(std::move(o)) {
    if (o_.sick_scans < 0 || o_.ilris_scans < 0 || o_.targets.empty()) throw InvalidArgument("decimation experiment: need scans and targets");
  }
  int unitCount() const override { return o_.sick_scans + o_.ilris_scans; }
  nlohmann::json runUnit(int i) const override;
  nlohmann::json merge(const std::vector<nlohmann::json>& units) const override;
  std::string format(const nlohmann::json& result) const override { return formatDecimationTable(result); }

 private:
  DecimationExperimentOptions o_;
  LazyMetWorld met_{o_.seed, o_.terrain};
};

nlohmann::json DecimationExperiment::runUnit(int i) const {
  const sim::World& world = met_.world();
  const spatial::RayCaster& caster = met_.caster();
  const std::string sensor = i < o_.sick_scans ? "sick360" : "ilris3d";
  sim::LidarOptions lidar = sim::sensorPreset(sensor);
  // A position and heading across the terrain; views that see (almost) nothing, such as an
  // ilris3d facing off the terrain's edge, are drawn again, as an operator would aim anew.
  sim::Rng rng(sim::hashCombine(o_.seed, 0x7AB1E1 + static_cast<std::uint64_t>(i)));
  PolarScan scan;
  for (int attempt = 0; attempt < 50 && scan.samples.size() < 2000; ++attempt) {
    const double x = rng.uniform(2, world.width_m - 2), y = rng.uniform(2, world.depth_m - 2), yaw = rng.uniform(0, 2 * M_PI);
    lidar.seed = rng.next();
    scan = sim::simulateScan(caster, sim::sensorPoseAt(caster, x, y, yaw, lidar.mast_height_m), lidar);
  }
  nlohmann::json r = {{"sensor", sensor}, {"points_in", 0}};
  if (scan.samples.empty()) return r;
  const terrain::PolarMesh full = terrain::triangulatePolar(scan, o_.pipeline.triangulation);
  const terrain::PolarMesh filtered = terrain::filterArtifacts(full, o_.pipeline.filters);
  r["points_in"] = scan.samples.size();
  r["triangles_in"] = filtered.triangleCount();
  r["vertices_filtered"] = filtered.vertexCount();
  r["points_out"] = nlohmann::json::array();
  r["triangles_out"] = nlohmann::json::array();
  for (double target : o_.targets) {
    terrain::DecimationOptions d = o_.pipeline.decimation;
    d.target_ratio = target;
    const terrain::PolarMesh out = terrain::decimate(filtered, d);
    r["points_out"].push_back(out.vertexCount());
    r["triangles_out"].push_back(out.triangleCount());
  }
  return r;
}

nlohmann::json DecimationExperiment::merge(const std::vector<nlohmann::json>& units) const {
  nlohmann::json out = {{"seed", o_.seed}, {"max_error_m", o_.pipeline.decimation.max_error_m},
                        {"bound", terrain::decimationBoundName(o_.pipeline.decimation.bound)},
                        {"targets", o_.targets}, {"paper", kPaper}};
  for (const std::string sensor : {"sick360", "ilris3d"}) {
    std::vector<double> pin, tin, vin;
    std::vector<ScanResult> mine;
    for (const nlohmann::json& u : units) {
      if (u.at("sensor").get<std::string>() != sensor || u.at("points_in").get<double>() == 0) continue;
      ScanResult r;
      r.points_in = u.at("points_in").get<double>();
      r.triangles_in = u.at("triangles_in").get<double>();
      r.vertices_filtered = u.at("vertices_filtered").get<double>();
      r.points_out = u.at("points_out").get<std::vector<double>>();
      r.triangles_out = u.at("triangles_out").get<std::vector<double>>();
      pin.push_back(r.points_in);
      tin.push_back(r.triangles_in);
      vin.push_back(r.vertices_filtered);
      mine.push_back(std::move(r));
    }
    if (mine.empty()) continue;
    nlohmann::json s = {{"scans", mine.size()}, {"points_mean", stats(pin).mean}, {"points_std", stats(pin).std},
                        {"vertices_filtered_mean", stats(vin).mean}, {"pct_denominators", "the filtered mesh's vertices and triangles"},
                        {"triangles_mean", stats(tin).mean}, {"triangles_std", stats(tin).std}, {"targets", nlohmann::json::array()}};
    for (std::size_t k = 0; k < o_.targets.size(); ++k) {
      std::vector<double> pk, ppct, tk, tpct;
      for (const auto& r : mine) {
        pk.push_back(r.points_out[k]);
        ppct.push_back(100.0 * (1 - r.points_out[k] / std::max(1.0, r.vertices_filtered)));
        tk.push_back(r.triangles_out[k]);
        tpct.push_back(100.0 * (1 - r.triangles_out[k] / std::max(1.0, r.triangles_in)));
      }
      s["targets"].push_back({{"target", o_.targets[k]}, {"points", stats(pk).mean}, {"points_pct", stats(ppct).mean},
                              {"points_pct_std", stats(ppct).std}, {"triangles", stats(tk).mean},
                              {"triangles_pct", stats(tpct).mean}, {"triangles_pct_std", stats(tpct).std}});
    }
    out[sensor] = s;
  }
  return out;
}

}  // namespace

std::unique_ptr<SplitExperiment> decimationExperiment(const DecimationExperimentOptions& options) {
  return std::make_unique<DecimationExperiment>(options);
}

nlohmann::json runDecimationExperiment(const DecimationExperimentOptions& o, const std::function<void(int, int)>& progress) {
  return runSplitExperiment(*decimationExperiment(o), [&](int done, int total, const nlohmann::json&) {
    if (progress) progress(done, total);
  });
}

std::string formatDecimationTable(const nlohmann::json& r) {
  std::ostringstream s;
  char line[512];
  s << "Table 1 re-run: acceptable error " << r["max_error_m"].get<double>() * 100 << " cm, bound " << r["bound"].get<std::string>()
    << ", world seed " << r["seed"] << "   (ours | paper)\n";
  std::snprintf(line, sizeof line, "%-22s %17s", "", "original");
  s << line;
  for (const auto& t : r["targets"]) {
    std::snprintf(line, sizeof line, " | %13.0f%% kept %15s", t.get<double>() * 100, "real %");
    s << line;
  }
  s << "\n";
  for (const std::string sensor : {"ilris3d", "sick360"}) {
    if (!r.contains(sensor)) continue;
    const auto& m = r[sensor];
    const auto& p = r["paper"][sensor];
    const bool paper_targets = r["targets"].size() == 3;
    for (const std::string what : {"points", "triangles"}) {
      std::snprintf(line, sizeof line, "%-22s %8.0f | %6.0f", (sensor + " " + what + " (mean)").c_str(),
                    m[what + "_mean"].get<double>(), p[what + "_mean"].get<double>());
      s << line;
      for (std::size_t k = 0; k < m["targets"].size(); ++k) {
        const auto& t = m["targets"][k];
        const double pc = paper_targets ? p["targets"][k][what].get<double>() : NAN;
        const double pp = paper_targets ? p["targets"][k][what + "_pct"].get<double>() : NAN;
        std::snprintf(line, sizeof line, " | %7.0f | %6.0f  %6.2f%% | %6.2f%%", t[what].get<double>(), pc, t[what + "_pct"].get<double>(), pp);
        s << line;
      }
      s << "\n";
      std::snprintf(line, sizeof line, "%-22s %8.0f | %6.0f", (sensor + " " + what + " (std)").c_str(),
                    m[what + "_std"].get<double>(), p[what + "_std"].get<double>());
      s << line;
      for (std::size_t k = 0; k < m["targets"].size(); ++k) {
        const auto& t = m["targets"][k];
        const double pp = paper_targets ? p["targets"][k][what + "_pct_std"].get<double>() : NAN;
        std::snprintf(line, sizeof line, " | %7s   %6s  %6.2f%% | %6.2f%%", "", "", t[what + "_pct_std"].get<double>(), pp);
        s << line;
      }
      s << "\n";
    }
    s << "  (" << m["scans"] << " " << sensor << " scans; original points are the returns, real % is removed from the filtered mesh, "
      << static_cast<long>(m["vertices_filtered_mean"].get<double>()) << " vertices on average, as in itmnav mesh's report)\n";
  }
  return s.str();
}

}  // namespace itmnav::experiments
