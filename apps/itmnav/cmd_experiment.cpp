// itmnav experiment decimation|grid-vs-itm|filters (terrain modelling); planning ones in cmd_experiment_planning.cpp
#include <fmt/core.h>

#include <cstdio>

#include "commands.h"
#include "config.h"
#include "itmnav/experiments/filter_quality.h"
#include "itmnav/experiments/grid_vs_itm.h"
#include "itmnav/io/atomic_file.h"
#include "split_experiments.h"

namespace itmnav::cli {
namespace {

/// The options every experiment shares.
struct CommonArgs {
  int scans = 20;
  std::uint64_t seed = 1;
  double range = 15;
  std::string out;
};

void addCommon(CLI::App* cmd, CommonArgs& a) {
  cmd->add_option("--scans", a.scans, "Number of sick360 scans (default 20)")->check(wholeIn(1, 100000));
  cmd->add_option("--seed", a.seed, "World seed")->check(seedValue());
  cmd->add_option("--range", a.range, "Effective range in metres (default 15)")->check(finiteIn(0, 1000, true));
  cmd->add_option("--out", a.out, "Write the results as JSON")->check(writableOutputFile());
}

}  // namespace

void addExperimentCommand(CLI::App& app, const GlobalOptions& global) {
  auto* cmd = app.add_subcommand("experiment", "Re-run the paper's experiments on the emulated terrain");
  cmd->require_subcommand(1);
  auto dargs = std::make_shared<SplitExperimentArgs>();
  auto drun = std::make_shared<SplitRunOptions>();
  dargs->experiment = "decimation";
  auto* dec = cmd->add_subcommand("decimation", "Table 1: sick360 and ilris3d scans decimated to 80/90/95 % at 1.5 cm");
  addSplitExperimentOptions(dec, *dargs, "decimation");
  addSplitRunOptions(dec, *drun);
  dec->callback([dargs, drun, &global] { runSplitExperimentCommand(*dargs, loadConfig(global.config_file), *drun); });

  auto fargs = std::make_shared<CommonArgs>();
  auto* fil = cmd->add_subcommand("filters", "Precision and coverage of the shadow/frontier filters against the true surface");
  addCommon(fil, *fargs);
  fil->callback([fargs, &global] {
    const PipelineConfig config = loadConfig(global.config_file);
    experiments::FilterQualityOptions o;
    o.scans = fargs->scans;
    o.seed = fargs->seed;
    o.effective_range_m = fargs->range;
    o.terrain = config.terrain;
    const auto start = std::chrono::steady_clock::now();
    const nlohmann::json r = experiments::runFilterQuality(o);
    finishExperiment(experiments::formatFilterQuality(r), r, fargs->out, start);
  });
  addPlanningExperiments(cmd, global);
  addNavigationExperiments(cmd, global);
}

}  // namespace itmnav::cli
