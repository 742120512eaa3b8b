// The Atlas (paper §8): one SQLite database of maps that are never fused and of every estimate
// of how two maps lie relative to each other. Maps' poses are never stored: they are derived
// from chains of relations to the anchor map (the first map added, unless set otherwise).
//
// Storage choices: WAL journal (readers keep working while a writer inserts) with
// synchronous=FULL (a commit is on disk when it returns: a rover cannot afford to lose the scan
// it just paid for; FULL costs one extra fsync per transaction, and WAL keeps it sequential);
// foreign keys on; a schema version in `PRAGMA user_version` with migrations from older ones, a
// newer one refused; `PRAGMA application_id` marks the file as an itmnav Atlas, so a foreign
// SQLite file (or any other file) is refused before anything is written to it. Opening checks
// the header against the file's length (a truncated database is refused at once, whatever its
// size); the full page-by-page check is `integrityCheck()` (`itmnav atlas check`), which reads
// the whole file and so is not paid on every open of a site's many-gigabyte Atlas.
#pragma once

#include <functional>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "itmnav/atlas/footprint.h"
#include "itmnav/atlas/relation_graph.h"
#include "itmnav/core/se3.h"

namespace itmnav::atlas {

/// An axis-aligned box in the site frame (x, y): what the R*Tree indexes.
struct SiteBounds {
  double min_x = 0, max_x = 0, min_y = 0, max_y = 0;
  bool contains(double x, double y) const { return x >= min_x && x <= max_x && y >= min_y && y <= max_y; }
};

/// The least distance in x, y between the segment a-b and the box.
double segmentBoxDistance(const Point& a, const Point& b, const SiteBounds& box);

struct MapRecord {
  long long id = 0;              ///< assigned by addMap
  std::string kind;              ///< "scan", "itm", "dem", "image", or another word
  std::string sensor;
  double time = 0;               ///< acquisition time, seconds (any epoch the caller keeps to)
  std::string frame = "own";     ///< the frame the payload is expressed in
  std::optional<SiteBounds> bounds;
  /// The ground it covers (footprint.h); without one, its bounds stand for it. Bounds and
  /// footprint are where the map lay when it was added (`place` moves them).
  Footprint footprint;
  std::string metadata_json = "{}";
  /// The payload: bytes kept in the database, or (when `payload_path` is set) a file beside it,
  /// by a path relative to the database's folder, whose SHA-256 is checked on every read.
  std::string payload;
  std::string payload_path;
  std::string payload_sha256;    ///< set by addMap
};

enum class RelationStatus { active, superseded, disabled };
const char* statusName(RelationStatus status);

struct Relation {
  long long id = 0;              ///< assigned by addRelation
  long long from = 0, to = 0;    ///< maps: `relative` takes points of `to` into `from`'s frame
  PoseWithCovariance relative;
  std::string source;            ///< "odometry", "icp", "operator", "gps", or another word
  double time = 0;
  std::optional<double> fitness, inlier_rmse_m;  ///< ICP's quality, when it has one
  RelationStatus status = RelationStatus::active;
  std::optional<long long> superseded_by;
};

/// A new relation from `from` to `to` (to be added: no id, active).
Relation makeRelation(long long from, long long to, const PoseWithCovariance& relative, std::string source, double time = 0);

/// A map's pose in the site frame (the anchor's frame), derived through the chain.
struct DerivedPose {
  long long map = 0, anchor = 0;
  Chain chain;                   ///< anchor ... map; chain.relation is the pose with its covariance
};

class Atlas {
 public:
  /// 1: the first schema; 2: maps' footprints, indexes on kind, sensor and time.
  static constexpr int kSchemaVersion = 2;

  /// Creates a new database (refused when `path` exists).
  static Atlas create(const std::string& path);
  /// Opens an existing one: refuses a file that is not an Atlas or is of a newer schema, and
  /// migrates an older one. `read_only` opens it for queries only.
  static Atlas open(const std::string& path, bool read_only = false);
  /// A database in memory, gone with the object: a mission's maps when it keeps no Atlas file.
  static Atlas inMemory();
  Atlas(Atlas&&) noexcept;
  Atlas& operator=(Atlas&&) noexcept;
  ~Atlas();

  const std::string& path() const;
  /// SQLite's integrity_check over every page: "ok", or the damage it found.
  std::string integrityCheck() const;

  long long addMap(MapRecord map);
  /// Several maps in one transaction (one fsync): all are added, or none.
  std::vector<long long> addMaps(std::vector<MapRecord> maps);
  /// Several maps and the relations `relate` makes once their ids are known, in one
  /// transaction: a leg's scan, its ITM and the relations placing them land together or not at all.
  std::vector<long long> addMaps(std::vector<MapRecord> maps,
                                 const std::function<std::vector<Relation>(const std::vector<long long>& ids)>& relate);
  /// The map with its payload; a payload file whose SHA-256 differs from the one stored is a
  /// ParseError naming it.
  MapRecord map(long long id, bool with_payload = true) const;
  /// Maps without payloads, filtered when `kind` / `sensor` are not empty and by time.
  std::vector<MapRecord> maps(const std::string& kind = "", const std::string& sensor = "",
                              double time_min = -1e300, double time_max = 1e300) const;
  /// Maps whose site bounds hold (x, y) (the R*Tree) and whose footprint does (the exact
  /// test; a map without a footprint: its bounds), by id.
  std::vector<long long> mapsCovering(double x, double y) const;
  /// Moves a map's bounds and footprint (after a better pose placed it elsewhere).
  void place(long long map, std::optional<SiteBounds> bounds, const Footprint& footprint);
  /// Maps whose bounds come within `distance` of the polyline `path` (x, y).
  std::vector<long long> mapsNearPath(const std::vector<Point>& path, double distance) const;

  long long addRelation(Relation relation);
  /// Every relation stored between the two maps, whichever way, whatever its status.
  std::vector<Relation> relations(long long a, long long b) const;
  std::vector<Relation> activeRelations() const;
  /// Every relation, whatever its status, in the order they were added.
  std::vector<Relation> allRelations() const;
  void disableRelation(long long id);
  /// Adds `replacement` and marks `old_id` superseded by it, in one transaction.
  long long supersedeRelation(long long old_id, Relation replacement);

  /// The relation between a and b, oriented a -> b, that `policy` makes of the active ones
  /// (by default all fused: fuseRelations); empty when none is active.
  std::optional<PoseWithCovariance> bestRelation(long long a, long long b, const RelationPolicy& policy = {}) const;
  /// The least-uncertain chain from a to b over the pairs' best relations (chainSearch). The
  /// graph is kept between calls and brought up to date with the relations added since.
  std::optional<Chain> chain(long long a, long long b, const RelationPolicy& policy = {}) const;
  long long anchor() const;
  void setAnchor(long long map);
  /// The map's pose in the anchor's frame; empty when no chain links it to the anchor.
  std::optional<DerivedPose> pose(long long map, const RelationPolicy& policy = {}) const;
  /// Maps linked to `map` by at least one active relation.
  std::vector<long long> neighbours(long long map) const;

 struct Impl;  ///< internal (src/atlas/atlas_db.h)

 private:
  explicit Atlas(std::unique_ptr<Impl> impl);
  std::unique_ptr<Impl> impl_;
};

}  // namespace itmnav::atlas
