// A campaign folder: an experiment split into units that run anywhere (this machine, a Slurm job
// array) and merge into exactly what `itmnav experiment ...` gives in one process.
//
//   DIR/campaign.json        manifest: the experiment, its options, the unit count
//   DIR/config.yaml          the --config given at creation (copied), if any
//   DIR/rover.yaml           the --rover given at creation (copied), if any
//   DIR/units/unit_NNNNNNN.json   one per finished unit, written whole (temporary + rename):
//                            {"unit", "status": "ok"|"failed", "result" | "error", "wall_time_s", "host"}
//   DIR/slurm/, DIR/logs/    written by `campaign submit`
#pragma once

#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "split_experiments.h"

namespace itmnav::cli {

struct Campaign {
  std::filesystem::path dir;
  SplitExperimentArgs args;  ///< paths resolved (rover.yaml inside dir)
  int units = 0;
  std::string config_file;   ///< inside dir, or empty
};

/// Makes the folder (absent or empty; anything else is refused untouched) with its manifest.
/// Relative --dem / --real paths become absolute; the config and rover files are copied in.
Campaign createCampaign(const std::filesystem::path& dir, SplitExperimentArgs args, const std::string& config_file);
/// Reads DIR/campaign.json; FileError / ParseError naming the file and field.
Campaign openCampaign(const std::filesystem::path& dir);

std::filesystem::path unitPath(const Campaign& c, int unit);

enum class UnitState { pending, ok, failed };
struct UnitRecord {
  UnitState state = UnitState::pending;
  nlohmann::json result;    ///< when ok
  std::string error;        ///< when failed (or unreadable: why)
  double wall_time_s = 0;
};
/// A unit's record; a file that cannot be read or parsed counts as failed, saying why.
UnitRecord readUnit(const Campaign& c, int unit);

/// Units i with i % shard_count == shard (shard_count 1: all), without an ok record.
std::vector<int> unitsToRun(const Campaign& c, int shard, int shard_count);

struct RunSummary {
  int ran = 0, ok = 0, failed = 0, skipped = 0;
};
/// Runs `units` here in parallel (TBB); each one's record written whole as it finishes.
RunSummary runCampaignUnits(const Campaign& c, const std::vector<int>& units, int already_done);

struct CampaignStatus {
  int ok = 0;
  std::vector<int> pending;
  std::vector<std::pair<int, std::string>> failed;
  double unit_wall_time_s = 0;  ///< summed over the ok units
};
CampaignStatus campaignStatus(const Campaign& c);

}  // namespace itmnav::cli
