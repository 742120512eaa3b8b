#include "atlas_recorder.h"

#include <ctime>
#include <filesystem>

#include <nlohmann/json.hpp>

#include "itmnav/core/geometry.h"
#include "itmnav/io/ply.h"
#include "itmnav/io/scan_io.h"

namespace itmnav::cli {
namespace {

atlas::Atlas openOrCreate(const std::string& path) {
  return std::filesystem::exists(path) ? atlas::Atlas::open(path) : atlas::Atlas::create(path);
}

std::optional<atlas::SiteBounds> siteBoundsOf(const Bounds& b) {
  if (b.empty()) return std::nullopt;
  return atlas::SiteBounds{b.min.x(), b.max.x(), b.min.y(), b.max.y()};
}

/// Below this a relation's covariance is not positive definite in double precision.
constexpr double kCovarianceFloor = 1e-9;

}  // namespace

MissionAtlasRecorder::MissionAtlasRecorder(const std::string& path, std::string mission)
    : db_(openOrCreate(path)), mission_(std::move(mission)) {
  // The site frame (the world frame the missions' estimates are in) as a map of its own: the
  // anchor, so that every derived pose is a world pose. One per Atlas, shared by its missions.
  const auto sites = db_.maps("site");
  if (!sites.empty()) {
    site_ = sites.front().id;
    return;
  }
  atlas::MapRecord site;
  site.kind = "site";
  site.frame = "site";
  site.metadata_json = R"({"what": "the site (world) frame of itmnav missions: x east, y north, z up"})";
  site_ = db_.addMap(site);
  db_.setAnchor(site_);
}

long long MissionAtlasRecorder::record(const navigation::Leg& leg) {
  const double now = static_cast<double>(std::time(nullptr));
  const nlohmann::json meta = {{"mission", mission_}, {"leg", leg.index}, {"returns", leg.scan_returns}};
  const Pose sensor = leg.scan.sensor_pose;  // the estimate * the mount
  const Pose mount = leg.scan_estimate.pose.inverse() * sensor;
  // The sensor frame's pose with the body's covariance carried through the (exact) mount.
  const PoseWithCovariance sensor_estimate = compose(leg.scan_estimate, {mount, Matrix6::Zero()});

  atlas::MapRecord scan;
  scan.kind = "scan";
  scan.sensor = leg.scan.sensor;
  scan.time = now;
  scan.frame = "sensor";
  scan.bounds = siteBoundsOf(scanBounds(leg.scan));
  scan.metadata_json = meta.dump();
  scan.payload = io::scanBinaryBytes(leg.scan);
  atlas::MapRecord itm;
  itm.kind = "itm";
  itm.sensor = leg.scan.sensor;
  itm.time = now;
  itm.frame = "sensor";
  itm.bounds = siteBoundsOf(meshBounds(leg.map.worldMesh()));
  itm.metadata_json = meta.dump();
  itm.payload = io::plyBytes(leg.map.mesh);
  const auto ids = db_.addMaps({std::move(scan), std::move(itm)});
  maps_added_ += 2;

  atlas::Relation derived;
  derived.from = ids[0];
  derived.to = ids[1];
  derived.relative = {Pose::Identity(), Matrix6::Identity() * kCovarianceFloor};
  derived.source = "derived";  // the ITM is the scan, meshed in the same frame
  derived.time = now;
  db_.addRelation(derived);
  if (!previous_scan_) {  // the mission's start: the first scan's pose in the site frame, as odometry knows it
    PoseWithCovariance start = sensor_estimate;
    start.covariance += Matrix6::Identity() * kCovarianceFloor;
    atlas::Relation placed;
    placed.from = site_;
    placed.to = ids[0];
    placed.relative = start;
    placed.source = "odometry";
    placed.time = now;
    db_.addRelation(placed);
  } else {
    // The two estimates combined as if independent: conservative (they share the odometry up
    // to the first scan), so a scan match, when there is one, weighs more.
    PoseWithCovariance relative = between(previous_sensor_, sensor_estimate);
    relative.covariance += Matrix6::Identity() * kCovarianceFloor;
    atlas::Relation odometry;
    odometry.from = *previous_scan_;
    odometry.to = ids[0];
    odometry.relative = relative;
    odometry.source = "odometry";
    odometry.time = now;
    db_.addRelation(odometry);
  }
  previous_scan_ = ids[0];
  previous_sensor_ = sensor_estimate;
  return ids[0];
}

}  // namespace itmnav::cli
