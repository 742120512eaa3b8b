// itmnav experiment planning [--scans N] [--seed S] [--real FILE ...] [--cost C] [--out FILE.json]
// itmnav experiment cost-functions [--seed S] [--from X,Y] [--to X,Y] [--dem FILE] [--out FILE.json]
#include <fmt/core.h>

#include "commands.h"
#include "config.h"
#include "itmnav/experiments/cost_functions.h"
#include "itmnav/io/dem_io.h"
#include "split_experiments.h"

namespace itmnav::cli {

void addPlanningExperiments(CLI::App* cmd, const GlobalOptions& global) {
  struct Args {
    std::uint64_t seed = 1;
    std::string rover, out, from, to, dem;
  };
  auto a = std::make_shared<Args>();
  auto pargs = std::make_shared<SplitExperimentArgs>();
  pargs->experiment = "planning";
  auto* pl = cmd->add_subcommand("planning", "Table 2: A* from each scan's origin to destinations at 5 m and 10 m; A* against Dijkstra");
  addSplitExperimentOptions(pl, *pargs, "planning");
  auto prun = std::make_shared<SplitRunOptions>();
  addSplitRunOptions(pl, *prun);
  pl->callback([prun, pargs, &global] { runSplitExperimentCommand(*pargs, loadConfig(global.config_file), *prun); });

  auto* cf = cmd->add_subcommand("cost-functions", "Fig. 10: direct line and four cost functions on the global map");
  cf->add_option("--seed", a->seed, "World seed")->check(seedValue());
  cf->add_option("--from", a->from, "Start X,Y (default 3,4)");
  cf->add_option("--to", a->to, "Goal X,Y (default 57,26)");
  cf->add_option("--dem", a->dem, "Use this DEM as the global map instead of the emulated terrain's")->check(CLI::ExistingFile);
  cf->add_option("--rover", a->rover, "Rover YAML")->check(CLI::ExistingFile);
  cf->add_option("--out", a->out, "Write the results (with the paths) as JSON")->check(writableOutputFile());
  cf->callback([a, &global] {
    const PipelineConfig config = loadConfig(global.config_file);
    experiments::CostFunctionsOptions o;
    o.seed = a->seed;
    o.terrain = config.terrain;
    o.rover = loadRover(a->rover, config.rover);
    if (!a->from.empty()) o.from = parsePoint(a->from, "--from");
    if (!a->to.empty()) o.to = parsePoint(a->to, "--to");
    const auto start = std::chrono::steady_clock::now();
    const nlohmann::json r = a->dem.empty() ? experiments::runCostFunctions(o) : experiments::runCostFunctions(io::readDem(a->dem), o);
    finishExperiment(experiments::formatCostFunctions(r), r, a->out, start);
  });
}

}  // namespace itmnav::cli
