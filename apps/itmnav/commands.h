// Each subcommand registers its options and callback on the top-level app.
#pragma once

#include <CLI/CLI.hpp>

#include <functional>

#include "cli_util.h"
#include "config.h"
#include "itmnav/experiments/sim_mission.h"

namespace itmnav::cli {

void addTerrainCommand(CLI::App& app, const GlobalOptions& global);
void addScanCommand(CLI::App& app, const GlobalOptions& global);
void addInfoCommand(CLI::App& app, const GlobalOptions& global);
void addDemoCommand(CLI::App& app, const GlobalOptions& global);
void addMeshCommand(CLI::App& app, const GlobalOptions& global);
void addExperimentCommand(CLI::App& app, const GlobalOptions& global);
void addPlanCommand(CLI::App& app, const GlobalOptions& global);
void addMissionCommand(CLI::App& app, const GlobalOptions& global);
void addAtlasCommand(CLI::App& app, const GlobalOptions& global);
void addRegisterCommand(CLI::App& app, const GlobalOptions& global);
void addCampaignCommand(CLI::App& app, const GlobalOptions& global);
void addViewCommand(CLI::App& app, const GlobalOptions& global);
/// `experiment planning` and `experiment cost-functions`, under the experiment subcommand.
void addPlanningExperiments(CLI::App* experiment, const GlobalOptions& global);
/// `experiment odometry` and `experiment missions`.
void addNavigationExperiments(CLI::App* experiment, const GlobalOptions& global);

/// Runs and writes one simulated mission into `out` (whole, see MissionFolder); 0 when reached,
/// 4 otherwise, 130 when interrupted (what was done is written, outcome "interrupted").
/// With `atlas_path`, every leg's scan and ITM are also recorded into that Atlas.
/// `on_begin` (optional) is called once the folder holds planner.json and the display terrain,
/// before the first leg (the console registers the folder as live there).
class MissionFolder;
int runMissionCommand(const sim::World& world, const Point& from, const Point& to, const std::string& out,
                      experiments::SimMissionOptions options, const std::string& atlas_path = "",
                      const std::function<void(MissionFolder&)>& on_begin = {});

}  // namespace itmnav::cli
