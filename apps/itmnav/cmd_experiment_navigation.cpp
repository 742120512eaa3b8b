// itmnav experiment odometry [--runs N] [--seed S] [--out FILE.json]
// itmnav experiment registration [--pairs N] [--seed S] [--baseline M] [--init-error M] [--init-error-deg D] [--out FILE.json]
// itmnav experiment merging [--pairs N] [--seed S] [--out FILE.json]
// itmnav experiment missions [--count N] [--seed S] [--dem FILE] [--min-distance M] [--localization odometry|scans|scans+global]
//                            [--out FILE.json] [--sequential]
#include <fmt/core.h>

#include "commands.h"
#include "config.h"
#include "itmnav/experiments/navigation_experiments.h"
#include "split_experiments.h"

namespace itmnav::cli {

void addNavigationExperiments(CLI::App* cmd, const GlobalOptions& global) {
  struct Args {
    int runs = 29;
    std::uint64_t seed = 1;
    std::string out;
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

  auto margs = std::make_shared<SplitExperimentArgs>();
  margs->experiment = "missions";
  auto* mi = cmd->add_subcommand("missions", "Random over-the-horizon missions: success rate, collisions, final error");
  addSplitExperimentOptions(mi, *margs, "missions");
  auto mi_run = std::make_shared<SplitRunOptions>();
  addSplitRunOptions(mi, *mi_run);
  mi->callback([mi_run, margs, &global] { runSplitExperimentCommand(*margs, loadConfig(global.config_file), *mi_run); });

  auto rargs = std::make_shared<SplitExperimentArgs>();
  rargs->experiment = "registration";
  auto* re = cmd->add_subcommand("registration", "Scan pairs registered from an odometry-like guess, against the truth: accuracy, time, covariance consistency");
  addSplitExperimentOptions(re, *rargs, "registration");
  auto re_run = std::make_shared<SplitRunOptions>();
  addSplitRunOptions(re, *re_run);
  re->callback([re_run, rargs, &global] { runSplitExperimentCommand(*rargs, loadConfig(global.config_file), *re_run); });

  auto gargs = std::make_shared<SplitExperimentArgs>();
  gargs->experiment = "merging";
  gargs->pairs = 20;
  auto* me = cmd->add_subcommand("merging", "Scan pairs 3-6 m apart registered and merged (paper Fig. 14): shadow area alone and merged, surface where no scan saw");
  addSplitExperimentOptions(me, *gargs, "merging");
  auto me_run = std::make_shared<SplitRunOptions>();
  addSplitRunOptions(me, *me_run);
  me->callback([me_run, gargs, &global] { runSplitExperimentCommand(*gargs, loadConfig(global.config_file), *me_run); });
}

}  // namespace itmnav::cli
