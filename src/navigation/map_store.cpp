#include "itmnav/navigation/map_store.h"

#include <Eigen/Eigenvalues>

#include <cstdio>
#include <string>

#include "itmnav/core/errors.h"
#include "itmnav/core/geometry.h"
#include "itmnav/io/ply.h"
#include "itmnav/io/scan_io.h"

namespace itmnav::navigation {

TriangleMesh LocalMap::worldMesh() const { return transformed(mesh, pose); }

namespace {

/// Below this a relation's covariance is not positive definite in double precision.
constexpr double kCovarianceFloor = 1e-9;

/// `m` with its eigenvalues raised to at least the floor.
Matrix6 positiveDefinite(const Matrix6& m) {
  const Eigen::SelfAdjointEigenSolver<Matrix6> eig(0.5 * (m + m.transpose()));
  const Tangent6 values = eig.eigenvalues().cwiseMax(kCovarianceFloor);
  return eig.eigenvectors() * values.asDiagonal() * eig.eigenvectors().transpose();
}

std::optional<atlas::SiteBounds> siteBoundsOf(const Bounds& b) {
  if (b.empty()) return std::nullopt;
  return atlas::SiteBounds{b.min.x(), b.max.x(), b.min.y(), b.max.y()};
}

/// `text` as a JSON string (quotes, backslashes and control characters escaped).
std::string jsonString(const std::string& text) {
  std::string out = "\"";
  for (const unsigned char c : text) {
    if (c == '"' || c == '\\') out += '\\', out += static_cast<char>(c);
    else if (c < 0x20) {
      char buf[8];
      std::snprintf(buf, sizeof buf, "\\u%04x", c);
      out += buf;
    } else out += static_cast<char>(c);
  }
  return out + "\"";
}


}  // namespace

AtlasMapStore::AtlasMapStore(atlas::Atlas& atlas, AtlasMapStoreOptions options) : atlas_(atlas), options_(std::move(options)) {
  // The site frame (the world frame the missions' estimates are in) as a map of its own: the
  // anchor, so that every derived pose is a world pose.
  const auto sites = atlas_.maps("site");
  if (!sites.empty()) {
    site_ = sites.front().id;
    return;
  }
  atlas::MapRecord site;
  site.kind = "site";
  site.frame = "site";
  site.metadata_json = R"({"what": "the site (world) frame of itmnav missions: x east, y north, z up"})";
  site_ = atlas_.addMap(site);
  atlas_.setAnchor(site_);
}

int AtlasMapStore::add(TriangleMesh sensor_frame_mesh, const PoseWithCovariance& sensor_estimate, const PolarScan* scan) {
  const int id = static_cast<int>(entries_.size());
  const std::string meta = "{\"mission\": " + jsonString(options_.mission) + ", \"leg\": " + std::to_string(id) + "}";
  const TriangleMesh world = transformed(sensor_frame_mesh, sensor_estimate.pose);
  const std::optional<atlas::SiteBounds> bounds = siteBoundsOf(meshBounds(world));
  const atlas::Footprint footprint = atlas::meshFootprint(world);
  std::vector<atlas::MapRecord> records(1);
  atlas::MapRecord& itm = records[0];
  itm.kind = "itm";
  itm.sensor = scan ? scan->sensor : "";
  itm.time = options_.time;
  itm.frame = "sensor";
  itm.bounds = bounds;
  itm.footprint = footprint;
  itm.metadata_json = meta;
  itm.payload = io::plyBytes(sensor_frame_mesh);
  const bool with_scan = scan && options_.keep_scans;
  if (with_scan) {
    atlas::MapRecord s = itm;  // the scan measures the ground its ITM covers
    s.kind = "scan";
    s.payload = io::scanBinaryBytes(*scan);
    records.push_back(std::move(s));
  }
  const long long from = entries_.empty() ? site_ : entries_.back().itm;
  const PoseWithCovariance placed =
      previous_estimate_ ? between(*previous_estimate_, sensor_estimate)
                         : PoseWithCovariance{sensor_estimate.pose, positiveDefinite(sensor_estimate.covariance)};
  const double time = options_.time;
  const auto ids = atlas_.addMaps(std::move(records), [&](const std::vector<long long>& ids) {
    std::vector<atlas::Relation> relations{atlas::makeRelation(from, ids[0], placed, "odometry", time)};
    if (ids.size() > 1) relations.push_back(atlas::makeRelation(ids[1], ids[0], {Pose::Identity(), Matrix6::Identity() * kCovarianceFloor}, "derived", time));
    return relations;
  });
  Entry e;
  e.map.id = id;
  e.map.mesh = std::move(sensor_frame_mesh);
  e.map.pose = sensor_estimate.pose;
  e.itm = ids[0];
  if (with_scan) e.scan = ids[1];
  entries_.push_back(std::move(e));
  previous_estimate_ = sensor_estimate;
  ++relations_;
  return id;
}

const AtlasMapStore::Entry& AtlasMapStore::entry(int id) const {
  if (id < 0 || id >= static_cast<int>(entries_.size())) throw InvalidArgument("map store: no map with id " + std::to_string(id));
  Entry& e = entries_[static_cast<std::size_t>(id)];
  if (e.pose_stamp != relations_) {
    const auto derived = atlas_.pose(e.itm);
    if (!derived) throw InvalidArgument("map store: map " + std::to_string(id) + " is not linked to the site");
    if (!derived->chain.relation.pose.isApprox(e.map.pose, 0)) {
      e.map.pose = derived->chain.relation.pose;
      e.world.reset();
    }
    e.pose_stamp = relations_;
  }
  return e;
}

const LocalMap& AtlasMapStore::map(int id) const { return entry(id).map; }

const terrain::Itm& AtlasMapStore::worldItm(int id) const {
  const Entry& e = entry(id);
  if (!e.world) {
    auto w = std::make_unique<World>();
    w->itm = terrain::buildItm(e.map.worldMesh());
    w->locator = std::make_unique<planning::CellLocator>(w->itm);
    w->bounds = meshBounds(w->itm.mesh);
    entries_[static_cast<std::size_t>(id)].world = std::move(w);
  }
  return e.world->itm;
}

std::vector<int> AtlasMapStore::mapsCovering(double x, double y, double radius) const {
  std::vector<int> ids;
  for (int id = static_cast<int>(entries_.size()) - 1; id >= 0; --id) {
    if (entries_[static_cast<std::size_t>(id)].map.mesh.triangles.empty()) continue;
    worldItm(id);
    const World& w = *entry(id).world;
    if (x < w.bounds.min.x() - radius || x > w.bounds.max.x() + radius || y < w.bounds.min.y() - radius || y > w.bounds.max.y() + radius)
      continue;
    const bool under = w.locator->locate(x, y) >= 0;
    if (under || (radius > 0 && w.locator->nearestCell(x, y, radius, [](int) { return true; }).first >= 0)) ids.push_back(id);
  }
  return ids;
}

void AtlasMapStore::relate(int from, int to, const PoseWithCovariance& relative, const std::string& source) {
  atlas_.addRelation(atlas::makeRelation(atlasId(from), atlasId(to), relative, source, options_.time));
  ++relations_;
}

void AtlasMapStore::placeInSite(int id, const PoseWithCovariance& sensor_in_site, const std::string& source) {
  atlas_.addRelation(atlas::makeRelation(site_, atlasId(id), sensor_in_site, source, options_.time));
  ++relations_;
}

void AtlasMapStore::turnAtItsOrigin(int id, const Vector& body_rotation, const Eigen::Matrix3d& rotation_covariance) {
  const long long to = atlasId(id), from = id == 0 ? site_ : atlasId(id - 1);
  for (const atlas::Relation& r : atlas_.relations(from, to)) {
    if (r.status != atlas::RelationStatus::active || r.source != "odometry" || r.from != from) continue;
    PoseWithCovariance turned = r.relative;
    turned.pose = turned.pose * se3Exp((Tangent6() << Vector::Zero(), body_rotation).finished());
    turned.covariance.topRightCorner<3, 3>().setZero();
    turned.covariance.bottomLeftCorner<3, 3>().setZero();
    turned.covariance.bottomRightCorner<3, 3>() = 0.5 * (rotation_covariance + rotation_covariance.transpose());
    atlas_.supersedeRelation(r.id, atlas::makeRelation(from, to, turned, "odometry", options_.time));
    ++relations_;
    return;
  }
  throw InvalidArgument("map store: map " + std::to_string(id) + " has no active odometry relation placing it");
}

PoseWithCovariance AtlasMapStore::estimate(int id) const {
  const auto derived = atlas_.pose(atlasId(id));
  if (!derived) throw InvalidArgument("map store: map " + std::to_string(id) + " is not linked to the site");
  return derived->chain.relation;
}

long long AtlasMapStore::atlasId(int id) const {
  if (id < 0 || id >= static_cast<int>(entries_.size())) throw InvalidArgument("map store: no map with id " + std::to_string(id));
  return entries_[static_cast<std::size_t>(id)].itm;
}

std::optional<long long> AtlasMapStore::atlasScanId(int id) const {
  atlasId(id);
  return entries_[static_cast<std::size_t>(id)].scan;
}

}  // namespace itmnav::navigation
