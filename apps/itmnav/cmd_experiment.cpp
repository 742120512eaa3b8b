// itmnav experiment decimation|grid-vs-itm|filters (terrain modelling); planning ones in cmd_experiment_planning.cpp
#include <fmt/core.h>

#include <cstdio>

#include "commands.h"
#include "config.h"
#include "itmnav/experiments/decimation_table.h"
#include "itmnav/experiments/filter_quality.h"
#include "itmnav/experiments/grid_vs_itm.h"
#include "itmnav/io/atomic_file.h"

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
  struct Args {
    int sick = 100, ilris = 90;
    std::uint64_t seed = 1;
    std::string bound, out;
  };
  auto args = std::make_shared<Args>();
  auto* dec = cmd->add_subcommand("decimation", "Table 1: sick360 and ilris3d scans decimated to 80/90/95 % at 1.5 cm");
  dec->add_option("--sick", args->sick, "Number of sick360 scans (default 100)")->check(wholeIn(0, 100000));
  dec->add_option("--ilris", args->ilris, "Number of ilris3d scans (default 90)")->check(wholeIn(0, 100000));
  dec->add_option("--seed", args->seed, "World seed; positions, headings and noise derive from it")->check(seedValue());
  dec->add_option("--bound", args->bound, "both (default) or points (the paper's sense)")->check(CLI::IsMember({"both", "points"}));
  dec->add_option("--out", args->out, "Write the results as JSON")->check(writableOutputFile());
  dec->callback([args, &global] {
    const PipelineConfig config = loadConfig(global.config_file);
    experiments::DecimationExperimentOptions o;
    o.sick_scans = args->sick;
    o.ilris_scans = args->ilris;
    o.seed = args->seed;
    o.terrain = config.terrain;
    o.pipeline = config.itm;
    if (!args->bound.empty()) o.pipeline.decimation.along_line_of_sight = args->bound == "both";
    const auto start = std::chrono::steady_clock::now();
    const nlohmann::json r = experiments::runDecimationExperiment(o, [](int done, int total) {
      if (done % 10 == 0 || done == total) progress(fmt::format("  {} / {} scans", done, total));
    });
    finishExperiment(experiments::formatDecimationTable(r), r, args->out, start);
  });

  auto gargs = std::make_shared<CommonArgs>();
  auto* grid = cmd->add_subcommand("grid-vs-itm", "ITM against a regular grid of equal storage, both against the true terrain");
  addCommon(grid, *gargs);
  grid->callback([gargs, &global] {
    const PipelineConfig config = loadConfig(global.config_file);
    experiments::GridVsItmOptions o;
    o.scans = gargs->scans;
    o.seed = gargs->seed;
    o.effective_range_m = gargs->range;
    o.terrain = config.terrain;
    o.pipeline = config.itm;
    const auto start = std::chrono::steady_clock::now();
    const nlohmann::json r = experiments::runGridVsItm(o);
    finishExperiment(experiments::formatGridVsItm(r), r, gargs->out, start);
  });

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
