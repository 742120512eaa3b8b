// Writing a mission's directory: mission.json, each leg's ITM (PLY), map.png (Fig. 16h).
#pragma once

#include <string>

#include "itmnav/experiments/sim_mission.h"
#include "itmnav/sim/terrain.h"

namespace itmnav::cli {

/// Writes DIR/mission.json, DIR/itm_NNN.ply and DIR/map.png; returns mission.json's content.
nlohmann::json writeMissionDirectory(const std::string& dir, const sim::World& world, const spatial::RayCaster& caster,
                                     const experiments::SimMissionResult& result);

/// One progress line per leg.
std::string legLine(const navigation::Leg& leg, const Pose& truth, const Point& goal);

}  // namespace itmnav::cli
