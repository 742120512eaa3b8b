// itmnav mission --atlas DB: each leg's scan and ITM go into the Atlas as they are made, with
// the odometry relation between consecutive scans.
#pragma once

#include <optional>
#include <string>

#include "itmnav/atlas/atlas.h"
#include "itmnav/navigation/mission.h"

namespace itmnav::cli {

class MissionAtlasRecorder {
 public:
  /// Opens `path` (creating it when missing, with a `site` map as its anchor: the world frame);
  /// `mission` labels the maps (their metadata).
  MissionAtlasRecorder(const std::string& path, std::string mission);
  /// Adds the leg's scan (kind scan, sensor frame, binary scan bytes), its ITM (kind itm, PLY
  /// bytes, sensor frame), a `derived` relation scan -> ITM (identity) and an `odometry`
  /// relation from the previous leg's scan (from the site for the first). Returns the scan's id.
  long long record(const navigation::Leg& leg);
  std::size_t mapsAdded() const { return maps_added_; }

 private:
  atlas::Atlas db_;
  std::string mission_;
  long long site_ = 0;
  std::optional<long long> previous_scan_;
  PoseWithCovariance previous_sensor_;
  std::size_t maps_added_ = 0;
};

}  // namespace itmnav::cli
