// itmnav experiment odometry [--runs N] [--seed S] [--out FILE.json]
// itmnav experiment missions [--count N] [--seed S] [--dem FILE] [--min-distance M] [--localization odometry|scans] [--out FILE.json]
#include <fmt/core.h>

#include "commands.h"
#include "config.h"
#include "itmnav/experiments/navigation_experiments.h"

namespace itmnav::cli {

void addNavigationExperiments(CLI::App* cmd, const GlobalOptions& global) {
  struct Args {
    int runs = 29, count = 20;
    std::uint64_t seed = 1;
    double min_distance = 40;
    std::string dem, rover, out, localization = "odometry";
  };
  auto a = std::make_shared<Args>();
  auto* od = cmd->add_subcommand("odometry", "Closed-loop trajectories driven on odometry: error as % of distance (paper 2.19 % +- 2.25 %)");
  od->add_option("--runs", a->runs, "Closed loops (default 29)")->check(wholeIn(1, 100000));
  od->add_option("--seed", a->seed, "World seed; loop places, sizes and sensor noise derive from it")->check(seedValue());
  od->add_option("--out", a->out, "Write the results as JSON")->check(writableOutputFile());
  od->callback([a, &global] {
    const PipelineConfig config = loadConfig(global.config_file);
    experiments::OdometryExperimentOptions o;
    o.runs = a->runs;
    o.seed = a->seed;
    o.terrain = config.terrain;
    o.rover = config.rover_sim;
    o.controller = config.mission.controller;
    o.odometry = config.mission.odometry;
    const auto start = std::chrono::steady_clock::now();
    const nlohmann::json r = experiments::runOdometryExperiment(o);
    finishExperiment(experiments::formatOdometryExperiment(r), r, a->out, start);
  });

  auto* mi = cmd->add_subcommand("missions", "Random over-the-horizon missions: success rate, collisions, final error");
  mi->add_option("--count", a->count, "Missions (default 20)")->check(wholeIn(1, 1000000));
  mi->add_option("--seed", a->seed, "World and mission seed")->check(seedValue());
  mi->add_option("--dem", a->dem, "Build the world from this DEM (GeoTIFF, ESRI ASCII, PDS) instead of the MET preset")
      ->check(CLI::ExistingFile);
  mi->add_option("--min-distance", a->min_distance, "Start and goal at least this far apart (default 40 m)")->check(finiteIn(0, 1e6));
  mi->add_option("--rover", a->rover, "Rover YAML (planning model)")->check(CLI::ExistingFile);
  mi->add_option("--out", a->out, "Write the results as JSON")->check(writableOutputFile());
  mi->add_option("--localization", a->localization, "odometry (default; the paper's) or scans (each scan registered against the previous one)")
      ->check(CLI::IsMember({"odometry", "scans"}));
  mi->callback([a, &global] {
    const PipelineConfig config = loadConfig(global.config_file);
    experiments::MissionsExperimentOptions o;
    o.count = a->count;
    o.seed = a->seed;
    o.dem_file = a->dem;
    o.min_distance_m = a->min_distance;
    o.terrain = config.terrain;
    o.mission = simMissionOptions(config, a->rover, a->seed);
    o.mission.mission.localization = navigation::parseLocalization(a->localization);
    const auto start = std::chrono::steady_clock::now();
    const nlohmann::json r = experiments::runMissionsExperiment(o, [](int done, int total, const nlohmann::json& s) {
      progress(fmt::format("  {} / {}: ({:.0f}, {:.0f}) -> ({:.0f}, {:.0f}) {} - {}", done, total, s["from"][0].get<double>(),
                           s["from"][1].get<double>(), s["to"][0].get<double>(), s["to"][1].get<double>(),
                           s.value("reached", false) ? "reached" : "NOT reached", s.value("outcome", std::string())));
    });
    finishExperiment(experiments::formatMissionsExperiment(r), r, a->out, start);
  });
}

}  // namespace itmnav::cli
