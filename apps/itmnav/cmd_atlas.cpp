// itmnav atlas init|add|relate|query|chain|pose|export|check|show (merge: cmd_atlas_merge.cpp): the map database from the command
// line. Every answer is JSON on stdout; a map is an object with its `id`.
#include <Eigen/Eigenvalues>
#include <fmt/core.h>

#include <cmath>
#include <ctime>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <sstream>

#include "atlas_cli.h"
#include "commands.h"
#include "interrupts.h"
#include "itmnav/atlas/atlas.h"
#include "itmnav/core/errors.h"
#include "itmnav/core/geometry.h"
#include "itmnav/io/atomic_file.h"
#include "itmnav/io/dem_io.h"
#include "itmnav/io/ply.h"
#include "itmnav/io/scan_io.h"
#include "itmnav/io/text_parsing.h"

namespace itmnav::cli {
namespace {

using nlohmann::json;


/// One variance for all six axes, six for a diagonal, or all 36 (row-major, symmetric,
/// positive definite): translation in m^2, rotation in rad^2.
Matrix6 parseCovariance(const std::string& text) {
  const std::vector<double> v = parseNumberList(text, "--cov", 1, 36);
  Matrix6 c = Matrix6::Zero();
  if (v.size() == 1) c.diagonal().setConstant(v[0]);
  else if (v.size() == 6) c.diagonal() = Tangent6(v.data());
  else if (v.size() == 36) {
    for (int k = 0; k < 36; ++k) c(k / 6, k % 6) = v[k];
    if (!c.isApprox(c.transpose(), 1e-12)) throw CLI::ValidationError("--cov", "expected a symmetric 6x6 matrix");
  } else {
    throw CLI::ValidationError("--cov", "expected 1, 6 or 36 numbers, got " + std::to_string(v.size()));
  }
  const Eigen::SelfAdjointEigenSolver<Matrix6> eig(c);
  if (!(eig.eigenvalues().minCoeff() > 0)) throw CLI::ValidationError("--cov", "expected a positive definite covariance");
  return c;
}

}  // namespace

json poseJson(const PoseWithCovariance& p) {
  const Point t = p.pose.translation();
  const Vector rpy = rollPitchYaw(p.pose.linear());
  json cov = json::array();
  for (int r = 0; r < 6; ++r)
    for (int c = 0; c < 6; ++c) cov.push_back(p.covariance(r, c));
  return {{"xyz", {t.x(), t.y(), t.z()}},
          {"roll_pitch_yaw_deg", {rpy.x() / kDegree, rpy.y() / kDegree, rpy.z() / kDegree}},
          {"covariance", cov},
          {"sigma_xy_m", std::sqrt(p.covariance(0, 0) + p.covariance(1, 1))}};
}

namespace {

json mapJson(const atlas::MapRecord& m) {
  json j = {{"id", m.id},        {"kind", m.kind},   {"sensor", m.sensor},
            {"time", m.time},    {"frame", m.frame}, {"payload_sha256", m.payload_sha256},
            {"metadata", json::parse(m.metadata_json, nullptr, false)}};
  if (!m.payload_path.empty()) j["payload_path"] = m.payload_path;
  if (m.bounds) j["bounds"] = {{"min_x", m.bounds->min_x}, {"max_x", m.bounds->max_x}, {"min_y", m.bounds->min_y}, {"max_y", m.bounds->max_y}};
  if (!m.footprint.empty()) j["footprint"] = {{"rings", m.footprint.rings.size()}, {"vertices", m.footprint.vertexCount()}};
  return j;
}

json relationJson(const atlas::Relation& r) {
  json j = {{"id", r.id}, {"from", r.from}, {"to", r.to}, {"source", r.source}, {"time", r.time},
            {"status", atlas::statusName(r.status)}, {"relative", poseJson(r.relative)}};
  if (r.fitness) j["fitness"] = *r.fitness;
  if (r.inlier_rmse_m) j["inlier_rmse_m"] = *r.inlier_rmse_m;
  if (r.superseded_by) j["superseded_by"] = *r.superseded_by;
  return j;
}

json chainJson(const atlas::Chain& c) { return {{"maps", c.maps}, {"relation", poseJson(c.relation)}, {"cost", c.cost}}; }

}  // namespace

void print(const json& j) { std::cout << j.dump(2) << "\n"; }

namespace {

/// Where a map lies in the site: its bounds, and for a mesh or a DEM the footprint of the
/// ground it covers. The content is in its own frame, placed by `pose` (a scan's own frame is its
/// sensor's; without --pose a scan is placed by the sensor pose it carries).
struct Placement {
  std::optional<atlas::SiteBounds> bounds;
  atlas::Footprint footprint;
};

Placement placementOf(const std::string& file, const std::string& kind, std::optional<Pose> pose) {
  Bounds b;
  Placement out;
  if (kind == "scan") {
    const PolarScan scan = io::readScan(file);
    if (!pose) pose = scan.sensor_pose;
    for (const auto& sample : scan.samples) b.add(polarToCartesian(sample));
  } else if (kind == "itm" || kind == "mesh" || kind == "cloud") {
    const TriangleMesh mesh = io::readPly(file);
    b = meshBounds(mesh);
    out.footprint = atlas::meshFootprint(mesh, pose ? *pose : Pose::Identity());
  } else if (kind == "dem") {
    const Dem d = io::readDem(file);
    b.add(Point(d.origin_x, d.origin_y - d.height(), 0));
    b.add(Point(d.origin_x + d.width(), d.origin_y, 0));
    if (!pose) out.footprint = atlas::boxFootprint(b.min.x(), b.max.x(), b.min.y(), b.max.y());
  } else {
    return out;  // an image or another kind: no extent known
  }
  if (b.empty()) return out;
  atlas::SiteBounds s{1e300, -1e300, 1e300, -1e300};
  for (int k = 0; k < 8; ++k) {
    const Point corner((k & 1) ? b.max.x() : b.min.x(), (k & 2) ? b.max.y() : b.min.y(), (k & 4) ? b.max.z() : b.min.z());
    const Point p = (pose ? *pose : Pose::Identity()) * corner;
    s.min_x = std::min(s.min_x, p.x()), s.max_x = std::max(s.max_x, p.x());
    s.min_y = std::min(s.min_y, p.y()), s.max_y = std::max(s.max_y, p.y());
  }
  out.bounds = s;
  return out;
}

}  // namespace

atlas::RelationPolicy policyOf(const std::string& prefer, const std::string& select) {
  atlas::RelationPolicy p;
  std::stringstream list(prefer);
  for (std::string source; std::getline(list, source, ',');)
    if (!source.empty()) p.prefer.push_back(source);
  p.newest = select == "newest";
  return p;
}

void addPolicyOptions(CLI::App* cmd, std::string& prefer, std::string& select) {
  cmd->add_option("--prefer", prefer, "Sources in order of trust (e.g. operator,icp): between two maps, the relations of the first present are used alone");
  cmd->add_option("--select", select, "fuse (information-weighted, default) or newest")->check(CLI::IsMember({"fuse", "newest"}));
}

namespace {

std::vector<Point> pathFromJson(const std::string& file) {
  const std::string text = io::readWholeFile(file);
  const json j = json::parse(text, nullptr, false);
  if (j.is_discarded() || !j.contains("waypoints") || !j["waypoints"].is_array()) {
    throw ParseError({file, std::nullopt, std::nullopt}, "waypoints", "a PATH.json with a 'waypoints' array of [x, y, z]", "none");
  }
  std::vector<Point> path;
  for (const auto& p : j["waypoints"]) {
    if (!p.is_array() || p.size() < 2 || !p[0].is_number() || !p[1].is_number()) {
      throw ParseError({file, std::nullopt, std::nullopt}, "waypoints", "points [x, y, z]", p.dump());
    }
    path.emplace_back(p[0].get<double>(), p[1].get<double>(), 0);
  }
  return path;
}

}  // namespace

void addAtlasCommand(CLI::App& app, const GlobalOptions& global) {
  auto* atlas_cmd = app.add_subcommand("atlas", "The Atlas: maps never fused, every relation between them, poses derived through chains");
  atlas_cmd->require_subcommand(1);
  struct Args {
    std::string db, file, kind, sensor, pose, cov, source, path_json, covering, out, metadata = "{}", prefer, select = "fuse";
    long long a = 0, b = 0;
    double time = 0, within = 0, time_min = -1e300, time_max = 1e300, fitness = 0, inlier_rmse = 0;
    long long linked_to = 0;
    bool by_reference = false;
  };
  auto a = std::make_shared<Args>();

  auto* init = atlas_cmd->add_subcommand("init", "Create an empty Atlas (refused when the file exists)");
  init->add_option("DB", a->db, "Database file")->required();
  init->callback([a] {
    atlas::Atlas::create(a->db);
    print({{"atlas", a->db}, {"schema_version", atlas::Atlas::kSchemaVersion}});
  });

  auto* add = atlas_cmd->add_subcommand("add", "Add a map (scan, itm, dem, image, ...): its payload, and its extent in the site frame");
  add->add_option("DB", a->db, "Database file")->required();
  add->add_option("FILE", a->file, "The map's file")->required()->check(CLI::ExistingFile);
  add->add_option("--kind", a->kind, "scan, itm, dem, image or another word")->required();
  add->add_option("--sensor", a->sensor, "Sensor name");
  add->add_option("--time", a->time, "Acquisition time, seconds")->check(finiteIn(-1e12, 1e12));
  add->add_option("--pose", a->pose, "Where the map's frame lies in the site: x,y,z,roll,pitch,yaw (m, degrees), for its extent only (a scan: default its own sensor pose)");
  add->add_option("--metadata", a->metadata, "JSON object kept with the map");
  add->add_flag("--by-reference", a->by_reference, "Keep the file beside the database (path relative to its folder, SHA-256 checked on read) instead of inside it");
  add->callback([a] {
    atlas::Atlas db = atlas::Atlas::open(a->db);
    const std::optional<Pose> pose = a->pose.empty() ? std::nullopt : std::optional<Pose>(parseSixDof(a->pose, "--pose"));
    const json meta = json::parse(a->metadata, nullptr, false);
    if (meta.is_discarded() || !meta.is_object()) throw CLI::ValidationError("--metadata", "expected a JSON object");
    atlas::MapRecord m;
    m.kind = a->kind;
    m.sensor = a->sensor;
    m.time = a->time;
    m.metadata_json = meta.dump();
    Placement placed = placementOf(a->file, a->kind, pose);
    m.bounds = placed.bounds;
    m.footprint = std::move(placed.footprint);
    if (a->by_reference) {
      const auto folder = std::filesystem::absolute(a->db).parent_path();
      m.payload_path = std::filesystem::relative(std::filesystem::absolute(a->file), folder).string();
    } else {
      m.payload = io::readWholeFile(a->file);
    }
    const long long id = db.addMap(std::move(m));
    print(mapJson(db.map(id, false)));
  });

  auto* relate = atlas_cmd->add_subcommand("relate", "Add a relation: where map B's frame lies in map A's, with its covariance");
  relate->add_option("DB", a->db, "Database file")->required();
  relate->add_option("A", a->a, "From map id")->required();
  relate->add_option("B", a->b, "To map id")->required();
  relate->add_option("--pose", a->pose, "x,y,z,roll,pitch,yaw (m, degrees)")->required();
  relate->add_option("--cov", a->cov, "One variance for all six axes, six (diagonal) or 36 numbers; m^2 and rad^2")->required();
  relate->add_option("--source", a->source, "odometry, icp, operator, gps or another word")->required();
  auto* relate_time = relate->add_option("--time", a->time, "Time of the estimate, seconds (default: now, Unix time)")->check(finiteIn(-1e12, 1e12));
  auto* fitness = relate->add_option("--fitness", a->fitness, "Scan matching's share of points with a correspondence, 0..1")->check(finiteIn(0, 1));
  auto* rmse = relate->add_option("--inlier-rmse", a->inlier_rmse, "Scan matching's inlier RMSE, metres")->check(finiteIn(0, 1e6));
  relate->callback([a, relate_time, fitness, rmse] {
    atlas::Atlas db = atlas::Atlas::open(a->db);
    atlas::Relation r;
    r.from = a->a;
    r.to = a->b;
    r.relative = {parseSixDof(a->pose, "--pose"), parseCovariance(a->cov)};
    r.source = a->source;
    r.time = relate_time->count() ? a->time : static_cast<double>(std::time(nullptr));
    if (fitness->count()) r.fitness = a->fitness;
    if (rmse->count()) r.inlier_rmse_m = a->inlier_rmse;
    const long long id = db.addRelation(r);
    for (const auto& stored : db.relations(a->a, a->b))
      if (stored.id == id) print(relationJson(stored));
  });

  auto* query = atlas_cmd->add_subcommand("query", "Maps covering a point or near a path, filtered by kind, sensor and time (or only filtered)");
  query->add_option("DB", a->db, "Database file")->required();
  auto* covering = query->add_option("--covering", a->covering, "X,Y in the site frame");
  auto* near = query->add_option("--near-path", a->path_json, "PATH.json (itmnav plan's output)")->check(CLI::ExistingFile);
  query->add_option("--within", a->within, "Distance from the path, metres")->check(finiteIn(0, 1e6));
  auto* kind = query->add_option("--kind", a->kind, "Maps of this kind");
  auto* sensor = query->add_option("--sensor", a->sensor, "Maps from this sensor");
  auto* t0 = query->add_option("--time-min", a->time_min, "Maps acquired at or after this time, seconds")->check(finiteIn(-1e12, 1e12));
  auto* t1 = query->add_option("--time-max", a->time_max, "Maps acquired at or before this time, seconds")->check(finiteIn(-1e12, 1e12));
  auto* linked = query->add_option("--linked-to", a->linked_to, "Maps linked to this map by an active relation (its neighbourhood)");
  covering->excludes(near);
  linked->excludes(covering)->excludes(near);
  query->callback([a, covering, near, kind, sensor, t0, t1, linked] {
    if (!covering->count() && !near->count() && !linked->count() && !kind->count() && !sensor->count() && !t0->count() && !t1->count()) {
      throw CLI::ValidationError("query", "expected --covering X,Y, --near-path PATH.json [--within M] or --linked-to A, and/or --kind K, --sensor S, --time-min T, --time-max T");
    }
    const atlas::Atlas db = atlas::Atlas::open(a->db, true);
    std::vector<atlas::MapRecord> found;
    const std::string kind_filter = kind->count() ? a->kind : "", sensor_filter = sensor->count() ? a->sensor : "";
    auto keep = [&](const atlas::MapRecord& m) {
      return (kind_filter.empty() || m.kind == kind_filter) && (sensor_filter.empty() || m.sensor == sensor_filter) &&
             m.time >= a->time_min && m.time <= a->time_max;
    };
    if (covering->count() || near->count() || linked->count()) {
      std::vector<long long> ids;
      if (linked->count()) {
        db.map(a->linked_to, false);  // it exists
        ids = db.neighbours(a->linked_to);
      } else if (covering->count()) {
        const auto xy = parseNumberList(a->covering, "--covering", 2, 2);
        ids = db.mapsCovering(xy[0], xy[1]);
      } else {
        ids = db.mapsNearPath(pathFromJson(a->path_json), a->within);
      }
      for (long long id : ids) {
        atlas::MapRecord m = db.map(id, false);
        if (keep(m)) found.push_back(std::move(m));
      }
    } else {
      found = db.maps(kind_filter, sensor_filter, a->time_min, a->time_max);
    }
    json out = json::array();
    for (const auto& m : found) out.push_back(mapJson(m));
    print({{"maps", out}});
  });

  auto* chain = atlas_cmd->add_subcommand("chain", "The least-uncertain chain of relations from map A to map B");
  chain->add_option("DB", a->db, "Database file")->required();
  chain->add_option("A", a->a, "From map id")->required();
  chain->add_option("B", a->b, "To map id")->required();
  addPolicyOptions(chain, a->prefer, a->select);
  chain->callback([a] {
    const atlas::Atlas db = atlas::Atlas::open(a->db, true);
    db.map(a->a, false), db.map(a->b, false);  // both exist
    const atlas::RelationPolicy policy = policyOf(a->prefer, a->select);
    const auto c = db.chain(a->a, a->b, policy);
    if (!c) {
      print({{"from", a->a}, {"to", a->b}, {"linked", false}});
      throw CLI::RuntimeError(kExitNotSucceeded);
    }
    json j = chainJson(*c);
    j["from"] = a->a, j["to"] = a->b, j["linked"] = true, j["policy"] = policy.name();
    print(j);
  });

  auto* pose = atlas_cmd->add_subcommand("pose", "A map's pose in the site (anchor) frame, derived through the chain, with its covariance");
  pose->add_option("DB", a->db, "Database file")->required();
  pose->add_option("A", a->a, "Map id")->required();
  addPolicyOptions(pose, a->prefer, a->select);
  pose->callback([a] {
    const atlas::Atlas db = atlas::Atlas::open(a->db, true);
    const atlas::RelationPolicy policy = policyOf(a->prefer, a->select);
    const auto p = db.pose(a->a, policy);
    if (!p) {
      print({{"map", a->a}, {"anchor", db.anchor()}, {"linked", false}});
      throw CLI::RuntimeError(kExitNotSucceeded);
    }
    print({{"map", p->map}, {"anchor", p->anchor}, {"linked", true}, {"pose", poseJson(p->chain.relation)}, {"chain", p->chain.maps}, {"policy", policy.name()}});
  });

  auto* exp = atlas_cmd->add_subcommand("export", "Write a map's payload to a file (its SHA-256 checked)");
  exp->add_option("DB", a->db, "Database file")->required();
  exp->add_option("A", a->a, "Map id")->required();
  exp->add_option("--out", a->out, "Output file")->required();
  exp->callback([a] {
    refuseOverwritingInputs({{"--out", a->out}}, {a->db});
    io::requireWritableFile(a->out, "--out");
    const atlas::Atlas db = atlas::Atlas::open(a->db, true);
    const atlas::MapRecord m = db.map(a->a);
    io::AtomicFile f(a->out);
    f.stream().write(m.payload.data(), static_cast<std::streamsize>(m.payload.size()));
    f.commit();
    json j = mapJson(m);
    j["exported_to"] = a->out;
    print(j);
  });

  auto* check = atlas_cmd->add_subcommand("check", "Check every page of the database (SQLite's integrity_check); upgrades an older schema");
  check->add_option("DB", a->db, "Database file")->required();
  check->callback([a] {
    const atlas::Atlas db = atlas::Atlas::open(a->db);
    const std::string verdict = db.integrityCheck();
    print({{"atlas", a->db}, {"schema_version", atlas::Atlas::kSchemaVersion}, {"integrity", verdict}, {"ok", verdict == "ok"}});
    if (verdict != "ok") throw CLI::RuntimeError(kExitBadInput);
  });

  addAtlasMergeCommand(atlas_cmd, global);

  auto* show = atlas_cmd->add_subcommand("show", "Every map and relation");
  show->add_option("DB", a->db, "Database file")->required();
  show->callback([a] {
    const atlas::Atlas db = atlas::Atlas::open(a->db, true);
    json maps = json::array(), relations = json::array();
    const auto all = db.maps();
    for (const auto& m : all) maps.push_back(mapJson(m));
    for (const auto& r : db.allRelations()) relations.push_back(relationJson(r));
    json out = {{"atlas", a->db}, {"schema_version", atlas::Atlas::kSchemaVersion}, {"maps", maps}, {"relations", relations}};
    if (!all.empty()) out["anchor"] = db.anchor();
    print(out);
  });
}

}  // namespace itmnav::cli
