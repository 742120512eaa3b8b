#include "split_experiments.h"

#include <fmt/core.h>

#include <algorithm>
#include <filesystem>

#include "cli_util.h"
#include "commands.h"
#include "mission_output.h"
#include "progress.h"
#include "itmnav/core/errors.h"
#include "itmnav/experiments/decimation_table.h"
#include "itmnav/experiments/navigation_experiments.h"
#include "itmnav/experiments/planning_table.h"
#include "itmnav/experiments/merging_experiment.h"
#include "itmnav/experiments/registration_experiment.h"

namespace itmnav::cli {
namespace {

/// An experiment's mission written as `itmnav mission` writes one.
class FolderRecorder final : public experiments::MissionRecorder {
 public:
  FolderRecorder(const std::string& out, const sim::World& world, const spatial::RayCaster& caster, const Point& from,
                 const Point& to, const experiments::SimMissionOptions& o)
      : folder_(out), world_(world), caster_(caster) {
    folder_.begin(world, caster, from, to, o);
  }
  void leg(const navigation::Leg& leg, const Pose& truth) override { folder_.appendLeg(leg, truth); }
  void finish(const experiments::SimMissionResult& r) override { folder_.finish(world_, caster_, r); }

 private:
  MissionFolder folder_;
  const sim::World& world_;
  const spatial::RayCaster& caster_;
};

}  // namespace

const std::vector<std::string>& splitExperimentNames() {
  static const std::vector<std::string> names = {"missions", "decimation", "planning", "registration", "merging"};
  return names;
}

std::vector<std::string> splitExperimentOptionNames(const std::string& e) {
  if (e == "decimation") return {"--seed", "--sick", "--ilris", "--bound"};
  if (e == "planning") return {"--seed", "--rover", "--scans", "--real", "--cost"};
  if (e == "missions") return {"--seed", "--rover", "--count", "--dem", "--min-distance", "--localization", "--missions-dir"};
  if (e == "registration") return {"--seed", "--pairs", "--baseline", "--init-error", "--init-error-deg"};
  if (e == "merging") return {"--seed", "--pairs"};
  throw InvalidArgument("unknown experiment '" + e + "' (expected missions, decimation, planning, registration or merging)");
}

void addSplitExperimentOptions(CLI::App* cmd, SplitExperimentArgs& a, const std::string& e) {
  const bool all = e == "all", dec = all || e == "decimation", pla = all || e == "planning", mis = all || e == "missions",
             reg = all || e == "registration", mer = e == "merging";
  cmd->add_option("--seed", a.seed, "World seed; positions, noise, destinations and missions derive from it")->check(seedValue());
  if (pla || mis) cmd->add_option("--rover", a.rover, "Rover YAML (planning model)")->check(CLI::ExistingFile);
  if (dec) {
    cmd->add_option("--sick", a.sick, "decimation: sick360 scans (default 100)")->check(wholeIn(0, 100000));
    cmd->add_option("--ilris", a.ilris, "decimation: ilris3d scans (default 90)")->check(wholeIn(0, 100000));
    cmd->add_option("--bound", a.bound, "decimation: both (default; Euclidean), line-of-sight (both ways along the rays) or points (the paper's sense)")
        ->check(CLI::IsMember({"both", "line-of-sight", "points"}));
  }
  if (pla) {
    cmd->add_option("--scans", a.scans, "planning: simulated sick360 scans across the emulated terrain (default 94)")->check(wholeIn(0, 100000));
    cmd->add_option("--real", a.real, "planning: real captures to add (any scan format itmnav reads), planned in their sensor frame")
        ->check(CLI::ExistingFile);
    cmd->add_option("--cost", a.cost, "planning: distance | slope | footprint (default)")->check(CLI::IsMember({"distance", "slope", "footprint"}));
  }
  if (mis) {
    cmd->add_option("--count", a.count, "missions: how many (default 20)")->check(wholeIn(1, 1000000));
    cmd->add_option("--dem", a.dem, "missions: build the world from this DEM (GeoTIFF, ESRI ASCII, PDS) instead of the MET preset")
        ->check(CLI::ExistingFile);
    cmd->add_option("--min-distance", a.min_distance, "missions: start and goal at least this far apart (default 40 m)")->check(finiteIn(0, 1e6));
    cmd->add_option("--localization", a.localization,
                    "missions: scans (default: each scan registered against the previous one), odometry (the paper's: dead reckoning alone) or scans+global (and against the global map)")
        ->check(CLI::IsMember({"odometry", "scans", "scans+global"}));
    cmd->add_option("--missions-dir", a.missions_dir,
                    "missions: also write each mission's folder (as `itmnav mission --out`, without the scans) into "
                    "DIR/mission_NNNN, to look at with `itmnav view DIR`");
  }
  if (mer) cmd->add_option("--pairs", a.pairs, "merging: scan pairs 3-6 m apart (default 20)")->check(wholeIn(1, 1000000));
  if (reg) {
    cmd->add_option("--pairs", a.pairs, "registration (and merging): scan pairs (default 50)")->check(wholeIn(1, 1000000));
    cmd->add_option("--baseline", a.baseline, "registration: metres between a pair's scans (default 5, a mission's leg)")->check(finiteIn(0, 100));
    cmd->add_option("--init-error", a.init_error, "registration: sigma of the initial guess's x, y error in metres (default 0.3)")
        ->check(finiteIn(0, 10));
    cmd->add_option("--init-error-deg", a.init_error_deg, "registration: sigma of its yaw error in degrees (default 3)")->check(finiteIn(0, 90));
  }
}

nlohmann::json toJson(const SplitExperimentArgs& a) {
  return {{"experiment", a.experiment}, {"seed", a.seed}, {"rover", a.rover}, {"sick", a.sick}, {"ilris", a.ilris}, {"bound", a.bound},
          {"scans", a.scans}, {"real", a.real}, {"cost", a.cost}, {"count", a.count}, {"min_distance", a.min_distance},
          {"dem", a.dem}, {"localization", a.localization}, {"pairs", a.pairs}, {"baseline", a.baseline},
          {"init_error", a.init_error}, {"init_error_deg", a.init_error_deg}, {"missions_dir", a.missions_dir}};
}

namespace {
template <typename T>
void field(const nlohmann::json& j, const char* name, T& value, const std::string& where) {
  if (!j.contains(name)) throw InvalidArgument(where + ": missing field '" + name + "'");
  try {
    value = j.at(name).get<T>();
  } catch (const nlohmann::json::exception&) {
    throw InvalidArgument(where + ": field '" + name + "' has the wrong type (" + j.at(name).type_name() + ")");
  }
}
}  // namespace

SplitExperimentArgs splitExperimentArgsFromJson(const nlohmann::json& j, const std::string& where) {
  if (!j.is_object()) throw InvalidArgument(where + ": expected an object of experiment options");
  SplitExperimentArgs a;
  field(j, "experiment", a.experiment, where);
  field(j, "seed", a.seed, where);
  field(j, "rover", a.rover, where);
  field(j, "sick", a.sick, where);
  field(j, "ilris", a.ilris, where);
  field(j, "bound", a.bound, where);
  field(j, "scans", a.scans, where);
  field(j, "real", a.real, where);
  field(j, "cost", a.cost, where);
  field(j, "count", a.count, where);
  field(j, "min_distance", a.min_distance, where);
  field(j, "dem", a.dem, where);
  field(j, "localization", a.localization, where);
  field(j, "pairs", a.pairs, where);
  field(j, "baseline", a.baseline, where);
  field(j, "init_error", a.init_error, where);
  field(j, "init_error_deg", a.init_error_deg, where);
  if (j.contains("missions_dir")) field(j, "missions_dir", a.missions_dir, where);  // optional: manifests before it lack it
  const auto& names = splitExperimentNames();
  if (std::find(names.begin(), names.end(), a.experiment) == names.end())
    throw InvalidArgument(where + ": field 'experiment' is '" + a.experiment + "' (expected missions, decimation, planning, registration or merging)");
  return a;
}

std::unique_ptr<experiments::SplitExperiment> makeSplitExperiment(const SplitExperimentArgs& a, const PipelineConfig& config) {
  if (a.experiment == "decimation") {
    experiments::DecimationExperimentOptions o;
    o.sick_scans = a.sick;
    o.ilris_scans = a.ilris;
    o.seed = a.seed;
    o.terrain = config.terrain;
    o.pipeline = config.itm;
    if (!a.bound.empty()) terrain::parseDecimationBound(a.bound, o.pipeline.decimation.bound);
    return experiments::decimationExperiment(o);
  }
  if (a.experiment == "planning") {
    experiments::PlanningExperimentOptions o;
    o.scans = a.scans;
    o.seed = a.seed;
    o.real_scans = a.real;
    o.terrain = config.terrain;
    o.pipeline = config.itm;
    o.planner = config.mission.local;
    o.planner.rover = loadRover(a.rover, config.rover);
    if (!a.cost.empty()) o.planner.cost = planning::parseCostKind(a.cost);
    return experiments::planningExperiment(o);
  }
  if (a.experiment == "missions") {
    experiments::MissionsExperimentOptions o;
    o.count = a.count;
    o.seed = a.seed;
    o.dem_file = a.dem;
    o.min_distance_m = a.min_distance;
    o.terrain = config.terrain;
    o.mission = simMissionOptions(config, a.rover, a.seed);
    o.mission.mission.localization = navigation::parseLocalization(a.localization);
    if (!a.missions_dir.empty()) {
      const std::string dir = a.missions_dir;
      std::filesystem::create_directories(dir);
      o.recorder = [dir](int unit, const sim::World& world, const spatial::RayCaster& caster, const Point& from, const Point& to,
                         const experiments::SimMissionOptions& options) -> std::unique_ptr<experiments::MissionRecorder> {
        return std::make_unique<FolderRecorder>((std::filesystem::path(dir) / fmt::format("mission_{:04d}", unit)).string(), world,
                                                caster, from, to, options);
      };
    }
    return experiments::missionsExperiment(o);
  }
  if (a.experiment == "registration") {
    experiments::RegistrationExperimentOptions o;
    o.pairs = a.pairs;
    o.seed = a.seed;
    o.baseline_m = a.baseline;
    o.init_error_m = a.init_error;
    o.init_error_deg = a.init_error_deg;
    o.terrain = config.terrain;
    o.lidar = lidarOptions(config, "sick360");
    o.localizer = config.mission.localizer;
    return experiments::registrationExperiment(o);
  }
  if (a.experiment == "merging") {
    experiments::MergingExperimentOptions o;
    o.pairs = a.pairs;
    o.seed = a.seed;
    o.init_error_m = a.init_error;
    o.init_error_deg = a.init_error_deg;
    o.terrain = config.terrain;
    o.lidar = lidarOptions(config, "sick360");
    o.pipeline = config.itm;
    o.localizer = config.mission.localizer;
    return experiments::mergingExperiment(o);
  }
  throw InvalidArgument("unknown experiment '" + a.experiment + "' (expected missions, decimation, planning, registration or merging)");
}

std::string unitName(const std::string& experiment) {
  if (experiment == "missions") return "missions";
  if (experiment == "registration" || experiment == "merging") return "pairs";
  return "scans";
}

void addSplitRunOptions(CLI::App* cmd, SplitRunOptions& run) {
  cmd->add_option("--out", run.out, "Write the results as JSON")->check(writableOutputFile());
  cmd->add_flag("--sequential", run.sequential,
                "Run the units one after another, each with every thread, instead of side by side: slower, but each unit's "
                "own times (a mission's per-scan compute) are then those of it alone on this machine, as on a rover's computer");
}

void runSplitExperimentCommand(const SplitExperimentArgs& a, const PipelineConfig& config, const SplitRunOptions& run) {
  const auto experiment = makeSplitExperiment(a, config);
  if (a.experiment == "planning") std::printf("seed %llu\n", static_cast<unsigned long long>(a.seed));
  const auto start = std::chrono::steady_clock::now();
  ProgressBar bar(unitName(a.experiment), experiment->unitCount());
  const nlohmann::json r = experiments::runSplitExperiment(
      *experiment, [&](int, int, const nlohmann::json& unit) { bar.step(experiment->describeUnit(unit)); },
      run.sequential ? experiments::UnitSchedule::one_at_a_time : experiments::UnitSchedule::side_by_side);
  finishExperiment(experiment->format(r), r, run.out, start);
}

}  // namespace itmnav::cli
