// The experiments that split into units (Table 1 `decimation`, Table 2 `planning`, `missions`,
// `registration`):
// their command-line options, kept in one struct that `itmnav experiment ...` and
// `itmnav campaign create` both fill, that a campaign's manifest stores as JSON, and that builds
// the same experiments::SplitExperiment wherever it is read back.
#pragma once

#include <memory>
#include <string>
#include <vector>

#include <CLI/CLI.hpp>
#include <nlohmann/json.hpp>

#include "config.h"
#include "itmnav/experiments/split_experiment.h"

namespace itmnav::cli {

struct SplitExperimentArgs {
  std::string experiment;  ///< "missions" | "decimation" | "planning" | "registration"
  std::uint64_t seed = 1;
  std::string rover;       ///< rover YAML (planning, missions); empty: the configuration's
  int sick = 100, ilris = 90;  ///< decimation
  std::string bound;           ///< decimation: both | points; empty: the configuration's
  int scans = 94;              ///< planning: simulated scans
  std::vector<std::string> real;  ///< planning: real captures
  std::string cost;               ///< planning: empty: the configuration's
  int count = 20;                 ///< missions
  double min_distance = 40;
  std::string dem, localization = "scans";
  std::string missions_dir;       ///< missions: also write each mission's folder here (empty: none)
  int pairs = 50;                 ///< registration
  double baseline = 5, init_error = 0.3, init_error_deg = 3;
};

/// The experiment names, in the order `campaign create --experiment` lists them.
const std::vector<std::string>& splitExperimentNames();

/// Registers on `cmd` the options of `experiment` ("all": every experiment's, each once).
void addSplitExperimentOptions(CLI::App* cmd, SplitExperimentArgs& args, const std::string& experiment);
/// The options (long names) that belong to `experiment`.
std::vector<std::string> splitExperimentOptionNames(const std::string& experiment);

nlohmann::json toJson(const SplitExperimentArgs& args);
/// Throws InvalidArgument naming `where` and the field on a missing or mistyped field.
SplitExperimentArgs splitExperimentArgsFromJson(const nlohmann::json& j, const std::string& where);

std::unique_ptr<experiments::SplitExperiment> makeSplitExperiment(const SplitExperimentArgs& args, const PipelineConfig& config);

/// What the experiment's units are, for progress: "missions", "scans", "pairs".
std::string unitName(const std::string& experiment);

/// How `itmnav experiment ...` runs an experiment's units here (not part of the experiment: a
/// campaign's manifest does not hold it, and its units run wherever the campaign puts them).
struct SplitRunOptions {
  std::string out;          ///< also write the result as JSON here (empty: print only)
  bool sequential = false;  ///< --sequential: one unit at a time, each with every thread
};
/// Registers --out and --sequential.
void addSplitRunOptions(CLI::App* cmd, SplitRunOptions& run);

/// Runs every unit here and prints/writes as `itmnav experiment ...` does.
void runSplitExperimentCommand(const SplitExperimentArgs& args, const PipelineConfig& config, const SplitRunOptions& run);

}  // namespace itmnav::cli
