#include "itmnav/atlas/atlas.h"

#include <sqlite3.h>

#include <Eigen/Eigenvalues>
#include <algorithm>
#include <cmath>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <map>
#include <set>
#include <sstream>

#include "itmnav/core/errors.h"
#include "sha256.h"

namespace itmnav::atlas {

namespace fs = std::filesystem;

const char* statusName(RelationStatus status) {
  switch (status) {
    case RelationStatus::active:
      return "active";
    case RelationStatus::superseded:
      return "superseded";
    default:
      return "disabled";
  }
}

namespace {

constexpr int kApplicationId = 0x49544d41;  // "ITMA"

/// Schema migrations: entry v takes a database of version v to v + 1.
const char* const kMigrations[] = {
    // 0 -> 1: the first schema.
    "CREATE TABLE maps(id INTEGER PRIMARY KEY, kind TEXT NOT NULL, sensor TEXT NOT NULL, time REAL "
    "NOT NULL,"
    " frame TEXT NOT NULL, metadata TEXT NOT NULL, payload BLOB, payload_path TEXT, payload_sha256 "
    "TEXT NOT NULL,"
    " min_x REAL, max_x REAL, min_y REAL, max_y REAL);"
    "CREATE VIRTUAL TABLE map_bounds USING rtree(id, min_x, max_x, min_y, max_y);"
    "CREATE TABLE relations(id INTEGER PRIMARY KEY, from_map INTEGER NOT NULL REFERENCES maps(id),"
    " to_map INTEGER NOT NULL REFERENCES maps(id), pose BLOB NOT NULL, covariance BLOB NOT NULL, "
    "source TEXT NOT NULL,"
    " time REAL NOT NULL, fitness REAL, inlier_rmse REAL,"
    " status TEXT NOT NULL CHECK(status IN ('active', 'superseded', 'disabled')),"
    " superseded_by INTEGER REFERENCES relations(id), CHECK(from_map <> to_map));"
    "CREATE INDEX relations_from ON relations(from_map);"
    "CREATE INDEX relations_to ON relations(to_map);"
    "CREATE TABLE settings(key TEXT PRIMARY KEY, value TEXT NOT NULL);",
};
static_assert(sizeof(kMigrations) / sizeof(kMigrations[0]) == Atlas::kSchemaVersion);

std::string poseBlob(const Pose& pose) {
  double v[12];
  for (int r = 0; r < 3; ++r)
    for (int c = 0; c < 4; ++c) v[r * 4 + c] = pose.matrix()(r, c);
  return std::string(reinterpret_cast<const char*>(v), sizeof v);
}

std::string covarianceBlob(const Matrix6& m) {
  double v[36];
  for (int r = 0; r < 6; ++r)
    for (int c = 0; c < 6; ++c) v[r * 6 + c] = m(r, c);
  return std::string(reinterpret_cast<const char*>(v), sizeof v);
}

}  // namespace

struct Atlas::Impl {
  std::string path;
  sqlite3* db = nullptr;

  ~Impl() {
    if (db) sqlite3_close_v2(db);
  }

  [[noreturn]] void fail(const std::string& what) const {
    const std::string why = db ? sqlite3_errmsg(db) : "cannot open";
    throw FileError(path, what + ": " + why);
  }

  void exec(const char* sql, const std::string& what) const {
    char* error = nullptr;
    if (sqlite3_exec(db, sql, nullptr, nullptr, &error) != SQLITE_OK) {
      const std::string why = error ? error : "";
      sqlite3_free(error);
      throw FileError(path, what + ": " + why);
    }
  }

  /// A prepared statement, finalised on destruction.
  class Statement {
   public:
    Statement(const Impl& atlas, const char* sql) : atlas_(atlas) {
      if (sqlite3_prepare_v2(atlas.db, sql, -1, &st_, nullptr) != SQLITE_OK)
        atlas.fail("cannot prepare a query");
    }
    ~Statement() { sqlite3_finalize(st_); }
    Statement& bind(int i, long long v) { return check(sqlite3_bind_int64(st_, i, v)); }
    Statement& bind(int i, double v) { return check(sqlite3_bind_double(st_, i, v)); }
    Statement& bind(int i, const std::string& v) {
      return check(
          sqlite3_bind_text(st_, i, v.data(), static_cast<int>(v.size()), SQLITE_TRANSIENT));
    }
    Statement& bindBlob(int i, const std::string& v) {
      return check(
          sqlite3_bind_blob(st_, i, v.data(), static_cast<int>(v.size()), SQLITE_TRANSIENT));
    }
    Statement& bindNull(int i) { return check(sqlite3_bind_null(st_, i)); }
    template <class T>
    Statement& bind(int i, const std::optional<T>& v) {
      return v ? bind(i, *v) : bindNull(i);
    }
    /// true while there is a row.
    bool step() {
      const int rc = sqlite3_step(st_);
      if (rc == SQLITE_ROW) return true;
      if (rc == SQLITE_DONE) return false;
      atlas_.fail("query failed");
    }
    void run() {
      if (step()) atlas_.fail("a statement returned rows");
    }
    long long integer(int c) const { return sqlite3_column_int64(st_, c); }
    double real(int c) const { return sqlite3_column_double(st_, c); }
    bool isNull(int c) const { return sqlite3_column_type(st_, c) == SQLITE_NULL; }
    std::string text(int c) const {
      const auto* t = sqlite3_column_text(st_, c);
      return t ? std::string(reinterpret_cast<const char*>(t),
                             static_cast<std::size_t>(sqlite3_column_bytes(st_, c)))
               : "";
    }
    std::string blob(int c) const {
      const void* b = sqlite3_column_blob(st_, c);
      return b ? std::string(static_cast<const char*>(b),
                             static_cast<std::size_t>(sqlite3_column_bytes(st_, c)))
               : "";
    }

   private:
    Statement& check(int rc) {
      if (rc != SQLITE_OK) atlas_.fail("cannot bind a value");
      return *this;
    }
    const Impl& atlas_;
    sqlite3_stmt* st_ = nullptr;
  };

  /// BEGIN IMMEDIATE ... COMMIT, rolled back when an exception leaves the scope.
  class Transaction {
   public:
    explicit Transaction(const Impl& atlas) : atlas_(atlas) {
      atlas.exec("BEGIN IMMEDIATE", "cannot start a transaction");
    }
    ~Transaction() {
      if (!done_) sqlite3_exec(atlas_.db, "ROLLBACK", nullptr, nullptr, nullptr);
    }
    void commit() {
      atlas_.exec("COMMIT", "cannot commit");
      done_ = true;
    }

   private:
    const Impl& atlas_;
    bool done_ = false;
  };

  int pragmaInt(const char* sql) const {
    Statement s(*this, sql);
    return s.step() ? static_cast<int>(s.integer(0)) : 0;
  }

  void configure(bool read_only) {
    sqlite3_busy_timeout(
        db, 10000);  // a writer's commit never fails a reader with "database is locked"
    exec("PRAGMA foreign_keys = ON", "cannot enable foreign keys");
    if (!read_only) {
      exec("PRAGMA journal_mode = WAL", "cannot switch to WAL");
      exec("PRAGMA synchronous = FULL", "cannot set synchronous");
    }
  }

  void migrate() {
    const int version = pragmaInt("PRAGMA user_version");
    for (int v = version; v < kSchemaVersion; ++v) {
      Transaction t(*this);
      exec(kMigrations[v], "cannot upgrade the schema");
      exec(("PRAGMA user_version = " + std::to_string(v + 1)).c_str(),
           "cannot record the schema version");
      t.commit();
    }
  }

  Relation relationFrom(const Statement& s) const {
    Relation r;
    r.id = s.integer(0);
    r.from = s.integer(1);
    r.to = s.integer(2);
    const std::string pose = s.blob(3), cov = s.blob(4);
    if (pose.size() != 12 * sizeof(double) || cov.size() != 36 * sizeof(double)) {
      throw ParseError(
          {path, std::nullopt, std::nullopt}, "relation " + std::to_string(r.id),
          "a pose of 12 and a covariance of 36 doubles",
          std::to_string(pose.size()) + " and " + std::to_string(cov.size()) + " bytes");
    }
    double v[36];
    std::memcpy(v, pose.data(), pose.size());
    r.relative.pose = Pose::Identity();
    for (int row = 0; row < 3; ++row)
      for (int c = 0; c < 4; ++c) r.relative.pose.matrix()(row, c) = v[row * 4 + c];
    std::memcpy(v, cov.data(), cov.size());
    for (int row = 0; row < 6; ++row)
      for (int c = 0; c < 6; ++c) r.relative.covariance(row, c) = v[row * 6 + c];
    r.source = s.text(5);
    r.time = s.real(6);
    if (!s.isNull(7)) r.fitness = s.real(7);
    if (!s.isNull(8)) r.inlier_rmse_m = s.real(8);
    const std::string status = s.text(9);
    r.status = status == "active"       ? RelationStatus::active
               : status == "superseded" ? RelationStatus::superseded
                                        : RelationStatus::disabled;
    if (!s.isNull(10)) r.superseded_by = s.integer(10);
    return r;
  }

  std::vector<Relation> selectRelations(const std::string& where,
                                        const std::vector<long long>& args) const {
    const std::string sql =
        "SELECT id, from_map, to_map, pose, covariance, source, time, fitness, inlier_rmse, "
        "status, superseded_by "
        "FROM relations " +
        where + " ORDER BY id";
    Statement s(*this, sql.c_str());
    for (std::size_t i = 0; i < args.size(); ++i) s.bind(static_cast<int>(i + 1), args[i]);
    std::vector<Relation> out;
    while (s.step()) out.push_back(relationFrom(s));
    return out;
  }

  /// Checks and inserts a map (inside the caller's transaction).
  long long insertMap(MapRecord m) const {
    if (m.kind.empty())
      throw InvalidArgument("atlas: a map needs a kind (scan, itm, dem, image, ...)");
    if (m.bounds &&
        !(m.bounds->min_x <= m.bounds->max_x && m.bounds->min_y <= m.bounds->max_y &&
          std::isfinite(m.bounds->min_x + m.bounds->max_x + m.bounds->min_y + m.bounds->max_y))) {
      throw InvalidArgument("atlas: map bounds must be finite with min <= max");
    }
    if (!std::isfinite(m.time)) throw InvalidArgument("atlas: map time must be finite");
    if (!m.payload_path.empty()) {
      if (fs::path(m.payload_path).is_absolute())
        throw InvalidArgument("atlas: a payload path is relative to the Atlas's folder");
      const fs::path file = fs::path(path).parent_path() / m.payload_path;
      std::ifstream in(file, std::ios::binary);
      if (!in) throw FileError(file.string(), "cannot read the payload file");
      std::ostringstream bytes;
      bytes << in.rdbuf();
      m.payload_sha256 = detail::sha256Hex(bytes.str());
      m.payload.clear();
    } else {
      m.payload_sha256 = detail::sha256Hex(m.payload);
    }
    Statement s(*this,
                "INSERT INTO maps(kind, sensor, time, frame, metadata, payload, payload_path, "
                "payload_sha256, min_x, max_x, min_y, max_y)"
                " VALUES (?, ?, ?, ?, ?, ?, ?, ?, ?, ?, ?, ?)");
    s.bind(1, m.kind).bind(2, m.sensor).bind(3, m.time).bind(4, m.frame).bind(5, m.metadata_json);
    if (m.payload_path.empty())
      s.bindBlob(6, m.payload).bindNull(7);
    else
      s.bindNull(6).bind(7, m.payload_path);
    s.bind(8, m.payload_sha256);
    if (m.bounds)
      s.bind(9, m.bounds->min_x)
          .bind(10, m.bounds->max_x)
          .bind(11, m.bounds->min_y)
          .bind(12, m.bounds->max_y);
    else
      s.bindNull(9).bindNull(10).bindNull(11).bindNull(12);
    s.run();
    const long long id = sqlite3_last_insert_rowid(db);
    if (m.bounds) {
      // The R*Tree holds 32-bit floats: widened outwards so that it never misses; the exact test
      // against the doubles in `maps` follows every query.
      Statement r(*this,
                  "INSERT INTO map_bounds(id, min_x, max_x, min_y, max_y) VALUES (?, ?, ?, ?, ?)");
      r.bind(1, id)
          .bind(2, std::nextafter(static_cast<double>(static_cast<float>(m.bounds->min_x)), -1e300))
          .bind(3, std::nextafter(static_cast<double>(static_cast<float>(m.bounds->max_x)), 1e300))
          .bind(4, std::nextafter(static_cast<double>(static_cast<float>(m.bounds->min_y)), -1e300))
          .bind(5, std::nextafter(static_cast<double>(static_cast<float>(m.bounds->max_y)), 1e300));
      r.run();
    }
    return id;
  }

  /// Checks and inserts a relation (inside the caller's transaction).
  long long insertRelation(const Relation& r) const {
    if (r.from == r.to) throw InvalidArgument("atlas: a relation links two different maps");
    if (!mapExists(r.from) || !mapExists(r.to))
      throw InvalidArgument(path + ": no map " + std::to_string(mapExists(r.from) ? r.to : r.from));
    if (!r.relative.pose.matrix().allFinite() || !r.relative.covariance.allFinite()) {
      throw InvalidArgument("atlas: a relation's pose and covariance must be finite");
    }
    const Eigen::SelfAdjointEigenSolver<Matrix6> eig(
        0.5 * (r.relative.covariance + r.relative.covariance.transpose()));
    if (!(eig.eigenvalues().minCoeff() > 0))
      throw InvalidArgument("atlas: a relation's covariance must be positive definite");
    if (r.source.empty())
      throw InvalidArgument("atlas: a relation needs a source (odometry, icp, operator, gps, ...)");
    if (!std::isfinite(r.time)) throw InvalidArgument("atlas: a relation's time must be finite");
    Statement s(*this,
                "INSERT INTO relations(from_map, to_map, pose, covariance, source, time, fitness, "
                "inlier_rmse, status)"
                " VALUES (?, ?, ?, ?, ?, ?, ?, ?, 'active')");
    s.bind(1, r.from)
        .bind(2, r.to)
        .bindBlob(3, poseBlob(r.relative.pose))
        .bindBlob(4, covarianceBlob(r.relative.covariance));
    s.bind(5, r.source).bind(6, r.time).bind(7, r.fitness).bind(8, r.inlier_rmse_m);
    s.run();
    return sqlite3_last_insert_rowid(db);
  }

  /// The fused relation graph, rebuilt only when the database changed since (this connection's
  /// writes: total_changes; another's: PRAGMA data_version).
  template <class Build>
  const RelationGraph& graph(Build&& build) const {
    const long long stamp = static_cast<long long>(sqlite3_total_changes64(db)) * 1000003 + pragmaInt("PRAGMA data_version");
    if (!cached_graph || stamp != cached_stamp) {
      cached_graph = std::make_unique<RelationGraph>(build());
      cached_stamp = stamp;
    }
    return *cached_graph;
  }
  mutable std::unique_ptr<RelationGraph> cached_graph;
  mutable long long cached_stamp = 0;

  bool mapExists(long long id) const {
    Statement s(*this, "SELECT 1 FROM maps WHERE id = ?");
    s.bind(1, id);
    return s.step();
  }
};

namespace {

void requireAtlasFile(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in)
    throw FileError(path,
                    "cannot open the Atlas (missing or unreadable; `itmnav atlas init` makes one)");
  char head[16] = {};
  in.read(head, sizeof head);
  if (in.gcount() < 16 || std::memcmp(head, "SQLite format 3", 16) != 0) {
    throw FileError(path, "not an itmnav Atlas (not even an SQLite database)");
  }
}

}  // namespace

Atlas::Atlas(std::unique_ptr<Impl> impl) : impl_(std::move(impl)) {}
Atlas::Atlas(Atlas&&) noexcept = default;
Atlas& Atlas::operator=(Atlas&&) noexcept = default;
Atlas::~Atlas() = default;

const std::string& Atlas::path() const { return impl_->path; }

Atlas Atlas::create(const std::string& path) {
  std::error_code ec;
  if (fs::exists(path, ec))
    throw FileError(path, "exists already: refusing to replace it (open it instead)");
  auto impl = std::make_unique<Impl>();
  impl->path = path;
  if (sqlite3_open_v2(path.c_str(), &impl->db,
                      SQLITE_OPEN_READWRITE | SQLITE_OPEN_CREATE | SQLITE_OPEN_NOMUTEX,
                      nullptr) != SQLITE_OK) {
    impl->fail("cannot create the Atlas");
  }
  impl->configure(false);
  impl->exec(("PRAGMA application_id = " + std::to_string(kApplicationId)).c_str(),
             "cannot mark the file as an Atlas");
  impl->migrate();
  return Atlas(std::move(impl));
}

Atlas Atlas::open(const std::string& path, bool read_only) {
  requireAtlasFile(path);
  auto impl = std::make_unique<Impl>();
  impl->path = path;
  const int flags =
      (read_only ? SQLITE_OPEN_READONLY : SQLITE_OPEN_READWRITE) | SQLITE_OPEN_NOMUTEX;
  if (sqlite3_open_v2(path.c_str(), &impl->db, flags, nullptr) != SQLITE_OK)
    impl->fail("cannot open the Atlas");
  sqlite3_busy_timeout(impl->db, 10000);
  int app = 0, version = 0;
  try {
    app = impl->pragmaInt("PRAGMA application_id");
    version = impl->pragmaInt("PRAGMA user_version");
  } catch (const FileError&) {
    throw FileError(path, "not a readable itmnav Atlas (truncated or corrupt database)");
  }
  if (app != kApplicationId)
    throw FileError(path, "an SQLite database, but not an itmnav Atlas: refusing to touch it");
  if (version > kSchemaVersion) {
    throw FileError(path, "an Atlas of schema version " + std::to_string(version) +
                              ", newer than this itmnav's (" + std::to_string(kSchemaVersion) +
                              "): upgrade itmnav to open it");
  }
  if (impl->pragmaInt("PRAGMA quick_check") !=
      0) {  // "ok" reads as 0; anything else is a damage report
    Impl::Statement s(*impl, "PRAGMA quick_check");
    const std::string verdict = s.step() ? s.text(0) : "no answer";
    if (verdict != "ok")
      throw FileError(
          path, "the Atlas is damaged (SQLite's quick_check: " + verdict.substr(0, 200) + ")");
  }
  impl->configure(read_only);
  if (version < kSchemaVersion) {
    if (read_only)
      throw FileError(path, "an Atlas of an older schema: open it once for writing to upgrade it");
    impl->migrate();
  }
  return Atlas(std::move(impl));
}

long long Atlas::addMap(MapRecord m) { return addMaps({std::move(m)}).front(); }

std::vector<long long> Atlas::addMaps(std::vector<MapRecord> maps) {
  Impl::Transaction t(*impl_);
  std::vector<long long> ids;
  ids.reserve(maps.size());
  for (auto& m : maps) ids.push_back(impl_->insertMap(std::move(m)));
  t.commit();
  return ids;
}

MapRecord Atlas::map(long long id, bool with_payload) const {
  Impl::Statement s(*impl_,
                    "SELECT id, kind, sensor, time, frame, metadata, payload, payload_path, "
                    "payload_sha256, min_x, max_x, min_y, max_y"
                    " FROM maps WHERE id = ?");
  s.bind(1, id);
  if (!s.step()) throw InvalidArgument(impl_->path + ": no map " + std::to_string(id));
  MapRecord m;
  m.id = s.integer(0);
  m.kind = s.text(1);
  m.sensor = s.text(2);
  m.time = s.real(3);
  m.frame = s.text(4);
  m.metadata_json = s.text(5);
  m.payload_path = s.isNull(7) ? "" : s.text(7);
  m.payload_sha256 = s.text(8);
  if (!s.isNull(9)) m.bounds = SiteBounds{s.real(9), s.real(10), s.real(11), s.real(12)};
  if (!with_payload) return m;
  if (m.payload_path.empty()) {
    m.payload = s.blob(6);
  } else {
    const fs::path file = fs::path(impl_->path).parent_path() / m.payload_path;
    std::ifstream in(file, std::ios::binary);
    if (!in)
      throw FileError(file.string(), "map " + std::to_string(id) + "'s payload file is missing");
    std::ostringstream bytes;
    bytes << in.rdbuf();
    m.payload = bytes.str();
  }
  const std::string digest = detail::sha256Hex(m.payload);
  if (digest != m.payload_sha256) {
    throw ParseError(
        {m.payload_path.empty() ? impl_->path
                                : (fs::path(impl_->path).parent_path() / m.payload_path).string(),
         std::nullopt, std::nullopt},
        "payload of map " + std::to_string(id), "SHA-256 " + m.payload_sha256 + " (as stored)",
        digest + ": changed since it was added");
  }
  return m;
}

std::vector<MapRecord> Atlas::maps(const std::string& kind, const std::string& sensor,
                                   double time_min, double time_max) const {
  Impl::Statement s(*impl_,
                    "SELECT id FROM maps WHERE (?1 = '' OR kind = ?1) AND (?2 = '' OR sensor = ?2) "
                    "AND time >= ?3 AND time <= ?4 ORDER BY id");
  s.bind(1, kind).bind(2, sensor).bind(3, time_min).bind(4, time_max);
  std::vector<long long> ids;
  while (s.step()) ids.push_back(s.integer(0));
  std::vector<MapRecord> out;
  for (long long id : ids) out.push_back(map(id, false));
  return out;
}

std::vector<long long> Atlas::mapsCovering(double x, double y) const {
  Impl::Statement s(*impl_,
                    "SELECT maps.id FROM map_bounds JOIN maps ON maps.id = map_bounds.id"
                    " WHERE map_bounds.min_x <= ?1 AND map_bounds.max_x >= ?1 AND map_bounds.min_y "
                    "<= ?2 AND map_bounds.max_y >= ?2"
                    " AND maps.min_x <= ?1 AND maps.max_x >= ?1 AND maps.min_y <= ?2 AND "
                    "maps.max_y >= ?2 ORDER BY maps.id");
  s.bind(1, x).bind(2, y);
  std::vector<long long> out;
  while (s.step()) out.push_back(s.integer(0));
  return out;
}

std::vector<long long> Atlas::mapsNearPath(const std::vector<Point>& path, double distance) const {
  std::set<long long> found;
  for (std::size_t i = 0; i < path.size(); ++i) {
    const Point& a = path[i];
    const Point& b = i + 1 < path.size() ? path[i + 1] : path[i];
    Impl::Statement s(*impl_,
                      "SELECT maps.id, maps.min_x, maps.max_x, maps.min_y, maps.max_y FROM "
                      "map_bounds JOIN maps ON maps.id = map_bounds.id"
                      " WHERE map_bounds.max_x >= ?1 AND map_bounds.min_x <= ?2 AND "
                      "map_bounds.max_y >= ?3 AND map_bounds.min_y <= ?4");
    s.bind(1, std::min(a.x(), b.x()) - distance).bind(2, std::max(a.x(), b.x()) + distance);
    s.bind(3, std::min(a.y(), b.y()) - distance).bind(4, std::max(a.y(), b.y()) + distance);
    while (s.step()) {
      // Exact: the segment's distance to the box, sampled finely enough (1/64 of the segment).
      const SiteBounds box{s.real(1), s.real(2), s.real(3), s.real(4)};
      for (int k = 0; k <= 64; ++k) {
        const Point p = a + (b - a) * (k / 64.0);
        const double dx = std::max({box.min_x - p.x(), 0.0, p.x() - box.max_x});
        const double dy = std::max({box.min_y - p.y(), 0.0, p.y() - box.max_y});
        if (std::hypot(dx, dy) <= distance) {
          found.insert(s.integer(0));
          break;
        }
      }
    }
  }
  return {found.begin(), found.end()};
}

long long Atlas::addRelation(Relation r) {
  Impl::Transaction t(*impl_);
  const long long id = impl_->insertRelation(r);
  t.commit();
  return id;
}

std::vector<Relation> Atlas::relations(long long a, long long b) const {
  return impl_->selectRelations(
      "WHERE (from_map = ?1 AND to_map = ?2) OR (from_map = ?2 AND to_map = ?1)", {a, b});
}

std::vector<Relation> Atlas::allRelations() const { return impl_->selectRelations("", {}); }

std::vector<Relation> Atlas::activeRelations() const {
  return impl_->selectRelations("WHERE status = 'active'", {});
}

void Atlas::disableRelation(long long id) {
  Impl::Transaction t(*impl_);
  Impl::Statement s(*impl_,
                    "UPDATE relations SET status = 'disabled' WHERE id = ? AND status = 'active'");
  s.bind(1, id);
  s.run();
  if (sqlite3_changes(impl_->db) != 1)
    throw InvalidArgument(impl_->path + ": no active relation " + std::to_string(id));
  t.commit();
}

long long Atlas::supersedeRelation(long long old_id, Relation replacement) {
  Impl::Transaction t(*impl_);  // both or neither
  if (impl_->selectRelations("WHERE id = ?1 AND status = 'active'", {old_id}).empty()) {
    throw InvalidArgument(impl_->path + ": no active relation " + std::to_string(old_id));
  }
  const long long id = impl_->insertRelation(replacement);
  Impl::Statement s(*impl_,
                    "UPDATE relations SET status = 'superseded', superseded_by = ? WHERE id = ?");
  s.bind(1, id).bind(2, old_id);
  s.run();
  t.commit();
  return id;
}

std::optional<PoseWithCovariance> Atlas::bestRelation(long long a, long long b) const {
  std::vector<PoseWithCovariance> estimates;
  for (const Relation& r : relations(a, b)) {
    if (r.status != RelationStatus::active) continue;
    estimates.push_back(r.from == a ? r.relative : inverse(r.relative));
  }
  if (estimates.empty()) return std::nullopt;
  return fuseRelations(estimates);
}

namespace {
/// One fused edge per linked pair, oriented from the smaller id.
std::vector<GraphEdge> fusedEdges(const std::vector<Relation>& active) {
  std::map<std::pair<long long, long long>, std::vector<PoseWithCovariance>> pairs;
  for (const Relation& r : active) {
    if (r.from < r.to)
      pairs[{r.from, r.to}].push_back(r.relative);
    else
      pairs[{r.to, r.from}].push_back(inverse(r.relative));
  }
  std::vector<GraphEdge> edges;
  for (const auto& [pair, estimates] : pairs)
    edges.push_back({pair.first, pair.second, fuseRelations(estimates)});
  return edges;
}
}  // namespace

std::optional<Chain> Atlas::chain(long long a, long long b) const {
  return impl_->graph([this] { return fusedEdges(activeRelations()); }).chain(a, b);
}

long long Atlas::anchor() const {
  {
    Impl::Statement s(*impl_, "SELECT value FROM settings WHERE key = 'anchor'");
    if (s.step()) return std::stoll(s.text(0));
  }
  Impl::Statement s(*impl_, "SELECT MIN(id) FROM maps");
  if (!s.step() || s.isNull(0))
    throw InvalidArgument(impl_->path + ": the Atlas holds no map, so no anchor");
  return s.integer(0);
}

void Atlas::setAnchor(long long map) {
  if (!impl_->mapExists(map))
    throw InvalidArgument(impl_->path + ": no map " + std::to_string(map));
  Impl::Transaction t(*impl_);
  Impl::Statement s(*impl_,
                    "INSERT INTO settings(key, value) VALUES ('anchor', ?) ON CONFLICT(key) DO "
                    "UPDATE SET value = excluded.value");
  s.bind(1, std::to_string(map));
  s.run();
  t.commit();
}

std::optional<DerivedPose> Atlas::pose(long long map) const {
  if (!impl_->mapExists(map))
    throw InvalidArgument(impl_->path + ": no map " + std::to_string(map));
  const long long a = anchor();
  auto c = chain(a, map);
  if (!c) return std::nullopt;
  return DerivedPose{map, a, std::move(*c)};
}

std::vector<long long> Atlas::neighbours(long long map) const {
  std::set<long long> out;
  for (const Relation& r : impl_->selectRelations(
           "WHERE status = 'active' AND (from_map = ?1 OR to_map = ?1)", {map})) {
    out.insert(r.from == map ? r.to : r.from);
  }
  return {out.begin(), out.end()};
}

}  // namespace itmnav::atlas
