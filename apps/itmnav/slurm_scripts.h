// `itmnav campaign submit`: a campaign's units as a Slurm job array (one shard per array task)
// and its merge as a job that waits for the array (afterany: it runs even when a task failed,
// and reports which units did).
#pragma once

#include <CLI/CLI.hpp>
#include <string>

#include "campaign.h"

namespace itmnav::cli {

struct SlurmOptions {
  int tasks = 0;            ///< array tasks; 0: one per unit, at most 1000 (Slurm's default MaxArraySize is 1001)
  int cpus_per_task = 1;
  std::string time_limit;   ///< --time for each task, e.g. 01:00:00; empty: the partition's default
  std::string partition;
  std::vector<std::string> sbatch_args;  ///< passed to both sbatch calls as given
};

/// The array script and the merge script's text (the scripts `campaign submit` writes).
std::string arrayScript(const Campaign& c, const SlurmOptions& o, int tasks, const std::string& itmnav_exe);
std::string mergeScript(const Campaign& c, const SlurmOptions& o, const std::string& itmnav_exe);

/// Registers `campaign submit` under `campaign`.
void addSubmitCommand(CLI::App* campaign);

}  // namespace itmnav::cli
