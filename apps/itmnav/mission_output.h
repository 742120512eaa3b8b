// Writing a mission's folder: legs.jsonl and each leg's ITM (PLY) as the legs end, then
// mission.json and map.png (Fig. 16h); all in a staged folder put in place whole at the end.
#pragma once

#include <filesystem>
#include <fstream>
#include <map>
#include <mutex>
#include <string>

#include "itmnav/experiments/sim_mission.h"
#include "itmnav/io/atomic_file.h"
#include "itmnav/sim/terrain.h"

namespace itmnav::cli {

/// A mission's output folder. Until finish(), files go to a temporary folder beside `out`
/// (`OUT.tmpPID_N`): a killed mission leaves `out` as it was, and that folder holds
/// legs.jsonl (one JSON line per finished leg, flushed as it ends) and the legs' ITMs.
class MissionFolder {
 public:
  explicit MissionFolder(const std::string& out);
  /// What a viewer needs before the first leg: planner.json (start, goal, the local planner's
  /// cost options and the scan filters), terrain.tif (the true surface on a display grid) and
  /// global_dem.tif (the mission's global map). Each leg then also writes its scan
  /// (scan_NNN.pscan) when the mission keeps scans.
  /// The cost options are the local planner's as the executive uses them, the filters the mission's.
  void begin(const sim::World& world, const spatial::RayCaster& caster, const Point& from, const Point& to,
             const experiments::SimMissionOptions& options);
  /// Appends the leg to legs.jsonl (with the true position) and writes its ITM.
  void appendLeg(const navigation::Leg& leg, const Pose& truth);
  /// Writes mission.json and map.png and puts the folder in place; returns mission.json.
  nlohmann::json finish(const sim::World& world, const spatial::RayCaster& caster, const experiments::SimMissionResult& result);

  /// True for the names a mission folder holds (mission.json, map.png, legs.jsonl, itm_NNN.ply,
  /// scan_NNN.pscan, planner.json, terrain.tif, global_dem.tif).
  static bool isMissionFile(const std::string& name);
  /// Where the files are now: the staged folder until finish(), then the output folder.
  std::filesystem::path currentPath() const;

 private:
  io::StagedFolder folder_;
  std::ofstream legs_;
  std::map<int, std::string> itm_of_map_;  // MapStore id -> the ITM file of that map
  mutable std::mutex path_mutex_;
  bool finished_ = false;
};

/// One progress line per leg.
std::string legLine(const navigation::Leg& leg, const Pose& truth, const Point& goal);

}  // namespace itmnav::cli
