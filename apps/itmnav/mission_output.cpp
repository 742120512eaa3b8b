#include "mission_output.h"

#include <fmt/core.h>

#include <algorithm>
#include <cmath>
#include <filesystem>

#include "itmnav/core/errors.h"
#include "itmnav/io/atomic_file.h"
#include "itmnav/io/dem_io.h"
#include "itmnav/io/scan_io.h"
#include "itmnav/report/json.h"
#include "itmnav/io/ply.h"
#include "itmnav/io/top_down_map.h"

namespace itmnav::cli {
namespace {

/// The true surface sampled from above, for the picture's hillshade.
Dem surfaceGrid(const sim::World& world, const spatial::RayCaster& caster, double cell) {
  Dem d;
  d.cols = std::max(1, static_cast<int>(std::ceil(world.width_m / cell)));
  d.rows = std::max(1, static_cast<int>(std::ceil(world.depth_m / cell)));
  d.cell_x = d.cell_y = cell;
  d.origin_x = 0;
  d.origin_y = d.rows * cell;
  d.z.resize(static_cast<std::size_t>(d.rows) * d.cols);
  for (int r = 0; r < d.rows; ++r)
    for (int c = 0; c < d.cols; ++c) {
      const auto h = caster.heightAt(d.centerX(c), d.centerY(r));
      d.at(r, c) = h ? *h : NAN;
    }
  return d;
}

}  // namespace

namespace {
std::string itmFileName(int leg_index) { return fmt::format("itm_{:03d}.ply", leg_index); }
std::string scanFileName(int leg_index) { return fmt::format("scan_{:03d}.pscan", leg_index); }
bool numbered(const std::string& name, const char* prefix, const char* suffix) {
  const std::string p = prefix, x = suffix;
  return name.size() == p.size() + 3 + x.size() && name.rfind(p, 0) == 0 && name.substr(p.size() + 3) == x &&
         std::all_of(name.begin() + static_cast<long>(p.size()), name.begin() + static_cast<long>(p.size()) + 3,
                     [](char c) { return c >= '0' && c <= '9'; });
}
}  // namespace

bool MissionFolder::isMissionFile(const std::string& name) {
  if (name == "mission.json" || name == "map.png" || name == "legs.jsonl" || name == "planner.json" || name == "terrain.tif" ||
      name == "global_dem.tif")
    return true;
  return numbered(name, "itm_", ".ply") || numbered(name, "scan_", ".pscan");
}

MissionFolder::MissionFolder(const std::string& out) : folder_(out, isMissionFile) {
  legs_.open(folder_.path() / "legs.jsonl");
  if (!legs_) throw FileError(out, "cannot create legs.jsonl in the mission's temporary folder");
}

std::filesystem::path MissionFolder::currentPath() const {
  std::lock_guard<std::mutex> lock(path_mutex_);
  return finished_ ? folder_.target() : folder_.path();
}

void MissionFolder::begin(const sim::World& world, const spatial::RayCaster& caster, const Point& from, const Point& to,
                          const experiments::SimMissionOptions& options) {
  const double cell = std::max(0.1, std::max(world.width_m, world.depth_m) / 400);
  io::writeDemGeoTiff((folder_.path() / "terrain.tif").string(), surfaceGrid(world, caster, cell));
  io::writeDemGeoTiff((folder_.path() / "global_dem.tif").string(), world.global_dem);
  const nlohmann::json j = {{"from", {from.x(), from.y()}},
                            {"to", {to.x(), to.y()}},
                            {"world_width_m", world.width_m},
                            {"world_depth_m", world.depth_m},
                            {"local_planner", report::costOptionsToJson(navigation::localPlannerOptions(options.mission))},
                            {"filters", report::toJson(options.mission.itm.filters)}};
  io::AtomicFile f((folder_.path() / "planner.json").string(), false);
  f.stream() << j.dump(2) << "\n";
  f.commit();
}

void MissionFolder::appendLeg(const navigation::Leg& leg, const Pose& truth) {
  nlohmann::json j = experiments::legJson(leg);
  const Point t = truth.translation();
  j["true_position"] = {t.x(), t.y(), t.z()};
  if (!leg.map.mesh.triangles.empty()) {
    j["itm_file"] = itmFileName(leg.index);
    // Double coordinates: a viewer asking the cost model about a cell sees the planner's numbers.
    io::PlyWriteOptions ply;
    ply.double_coordinates = true;
    io::writePly((folder_.path() / itmFileName(leg.index)).string(), leg.map.worldMesh(), ply);
    itm_of_map_[leg.map_id] = itmFileName(leg.index);
  }
  if (const auto it = itm_of_map_.find(leg.choice.map_id); it != itm_of_map_.end()) j["plan_itm_file"] = it->second;
  if (!leg.scan.samples.empty()) {
    j["scan_file"] = scanFileName(leg.index);
    io::writeScanBinary((folder_.path() / scanFileName(leg.index)).string(), leg.scan);
  }
  legs_ << j.dump() << "\n";
  legs_.flush();
  if (!legs_) throw FileError(folder_.target().string(), "cannot write legs.jsonl (disk full?)");
}

nlohmann::json MissionFolder::finish(const sim::World& world, const spatial::RayCaster& caster,
                                     const experiments::SimMissionResult& result) {
  namespace fs = std::filesystem;
  const fs::path dir = folder_.path();
  nlohmann::json j = experiments::missionJson(result);
  for (std::size_t k = 0; k < result.mission.legs.size(); ++k) {
    const auto& leg = result.mission.legs[k];
    if (!leg.map.mesh.triangles.empty()) j["legs"][k]["itm_file"] = itmFileName(leg.index);
    if (const auto it = itm_of_map_.find(leg.choice.map_id); it != itm_of_map_.end()) j["legs"][k]["plan_itm_file"] = it->second;
  }
  j["legs_log"] = "legs.jsonl";
  // Fig. 16h: hillshade, global path green, travelled (true) red, odometry black.
  const double extent = std::max(world.width_m, world.depth_m);
  const double cell = std::max(0.05, extent / 1600);
  std::vector<io::MapLine> lines;
  lines.push_back({result.mission.global_plan.waypoints, {40, 200, 60}, 3, "global path"});
  for (const auto& leg : result.mission.legs) lines.push_back({leg.choice.plan.waypoints, {60, 120, 255}, 1.5, "local plans"});
  lines.push_back({result.true_track, {220, 30, 30}, 2.5, "true track"});
  lines.push_back({result.mission.odometry_track, {0, 0, 0}, 1.5, "odometry"});
  std::vector<io::MapMarker> markers;
  const auto& from = result.summary["from"], to = result.summary["to"];
  for (const auto& leg : result.mission.legs) markers.push_back({leg.start_estimate, {0, 0, 0}, 3, "scans", ""});
  markers.push_back({Point(from[0].get<double>(), from[1].get<double>(), 0), {255, 255, 255}, 5, "start", "start"});
  markers.push_back({Point(to[0].get<double>(), to[1].get<double>(), 0), {255, 215, 0}, 6, "goal", "goal"});
  io::writeTopDownPng((dir / "map.png").string(), surfaceGrid(world, caster, cell), 1.0 / cell, lines, markers);
  j["map"] = "map.png";
  io::AtomicFile f((dir / "mission.json").string(), false);
  f.stream() << j.dump(2) << "\n";
  f.commit();
  legs_.close();
  std::lock_guard<std::mutex> lock(path_mutex_);
  folder_.commit();
  finished_ = true;
  return j;
}

std::string legLine(const navigation::Leg& leg, const Pose& truth, const Point& goal) {
  const auto& c = leg.choice;
  const Point t = truth.translation();
  const double to_go = std::hypot(goal.x() - t.x(), goal.y() - t.y());
  if (leg.status == navigation::LegOutcome::arrival_confirmed || leg.status == navigation::LegOutcome::arrival_corrected) {  // a scan and no plan: no range, no way-point
    return fmt::format("  leg {:2d}: scan {:6d} returns -> ITM {:6d} triangles ({:.1f} s); {}; {:.1f} m to go", leg.index,
                       leg.scan_returns, leg.itm_triangles, leg.itm_ms / 1000, leg.outcome, to_go);
  }
  return fmt::format("  leg {:2d}: scan {:6d} returns -> ITM {:6d} triangles ({:.1f} s); range {:.0f} m (coverage {:.0f}%); "
                     "{} ({:.1f} m path, {:.0f} ms); {}; {:.1f} m to go",
                     leg.index, leg.scan_returns, leg.itm_triangles, leg.itm_ms / 1000, c.range_m, 100 * c.coverage,
                     c.found ? (c.to_goal ? "to the goal" : fmt::format("way-point ({:.1f}, {:.1f})", c.waypoint.x(), c.waypoint.y()))
                             : "no way-point",
                     c.plan.stats.length_m, c.plan.stats.time_ms, leg.outcome, to_go);
}

}  // namespace itmnav::cli
