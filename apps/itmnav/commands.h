// Each subcommand registers its options and callback on the top-level app.
#pragma once

#include <CLI/CLI.hpp>

#include "cli_util.h"

namespace itmnav::cli {

void addTerrainCommand(CLI::App& app, const GlobalOptions& global);
void addScanCommand(CLI::App& app, const GlobalOptions& global);
void addInfoCommand(CLI::App& app, const GlobalOptions& global);
void addDemoCommand(CLI::App& app, const GlobalOptions& global);
void addMeshCommand(CLI::App& app, const GlobalOptions& global);
void addExperimentCommand(CLI::App& app, const GlobalOptions& global);
void addPlanCommand(CLI::App& app, const GlobalOptions& global);
/// `experiment planning` and `experiment cost-functions`, under the experiment subcommand.
void addPlanningExperiments(CLI::App* experiment, const GlobalOptions& global);

}  // namespace itmnav::cli
