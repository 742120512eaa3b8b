// The Atlas's file: the connection, its schema and migrations, and the checks made before
// anything is written to a file given as an Atlas.
#include <Eigen/Core>

#include <cstring>
#include <filesystem>
#include <fstream>

#include "atlas_db.h"

namespace itmnav::atlas {

namespace fs = std::filesystem;

namespace {

constexpr int kApplicationId = 0x49544d41;  // "ITMA"

/// Schema migrations: entry v takes a database of version v to v + 1. Never edit a shipped
/// entry: databases in the field were made by it.
const char* const kMigrations[] = {
    // 0 -> 1: the first schema.
    "CREATE TABLE maps(id INTEGER PRIMARY KEY, kind TEXT NOT NULL, sensor TEXT NOT NULL, time REAL NOT NULL,"
    " frame TEXT NOT NULL, metadata TEXT NOT NULL, payload BLOB, payload_path TEXT, payload_sha256 TEXT NOT NULL,"
    " min_x REAL, max_x REAL, min_y REAL, max_y REAL);"
    "CREATE VIRTUAL TABLE map_bounds USING rtree(id, min_x, max_x, min_y, max_y);"
    "CREATE TABLE relations(id INTEGER PRIMARY KEY, from_map INTEGER NOT NULL REFERENCES maps(id),"
    " to_map INTEGER NOT NULL REFERENCES maps(id), pose BLOB NOT NULL, covariance BLOB NOT NULL, source TEXT NOT NULL,"
    " time REAL NOT NULL, fitness REAL, inlier_rmse REAL,"
    " status TEXT NOT NULL CHECK(status IN ('active', 'superseded', 'disabled')),"
    " superseded_by INTEGER REFERENCES relations(id), CHECK(from_map <> to_map));"
    "CREATE INDEX relations_from ON relations(from_map);"
    "CREATE INDEX relations_to ON relations(to_map);"
    "CREATE TABLE settings(key TEXT PRIMARY KEY, value TEXT NOT NULL);",
    // 1 -> 2: footprints (the exact covering test), indexes for the kind / sensor / time filters,
    // and a revision counter for relation status changes (kept graphs know when to rebuild).
    "ALTER TABLE maps ADD COLUMN footprint BLOB;"
    "CREATE INDEX maps_kind_time ON maps(kind, time);"
    "CREATE INDEX maps_sensor_time ON maps(sensor, time);"
    "INSERT OR IGNORE INTO settings(key, value) VALUES ('relation_status_revision', '0');"
    // Each relation's cost in the chain search (edgeCost of its covariance, filled in below for
    // older rows), and an index that holds all the search needs: a graph loads without reading
    // a single pose.
    "ALTER TABLE relations ADD COLUMN cost REAL;"
    "CREATE INDEX relations_graph ON relations(status, from_map, to_map, cost, id);"
    // The default policy's edge of every linked pair (a < b): its active relations fused, kept
    // up to date in the transaction that changes them, so that a graph of the whole site loads
    // from this index alone and a chain reads only its own edges.
    "CREATE TABLE pair_edges(id INTEGER PRIMARY KEY, a INTEGER NOT NULL REFERENCES maps(id), b INTEGER NOT NULL REFERENCES maps(id),"
    " pose BLOB NOT NULL, covariance BLOB NOT NULL, cost REAL NOT NULL, relations INTEGER NOT NULL, UNIQUE(a, b), CHECK(a < b));"
    "CREATE INDEX pair_edges_graph ON pair_edges(a, b, cost, id);",
};
static_assert(sizeof(kMigrations) / sizeof(kMigrations[0]) == Atlas::kSchemaVersion);

unsigned bigEndian(const unsigned char* p, int n) {
  unsigned v = 0;
  for (int i = 0; i < n; ++i) v = (v << 8) | p[i];
  return v;
}

void refuseForeignOrNewer(const std::string& path, long long app, long long version) {
  if (app != kApplicationId) throw FileError(path, "an SQLite database, but not an itmnav Atlas: refusing to touch it");
  if (version > Atlas::kSchemaVersion) {
    throw FileError(path, "an Atlas of schema version " + std::to_string(version) + ", newer than this itmnav's (" +
                              std::to_string(Atlas::kSchemaVersion) + "): upgrade itmnav to open it");
  }
}

/// Refuses a file that is no SQLite database, one shorter than its header says (truncated), a
/// foreign SQLite database and one of a newer schema, from the header's bytes, before SQLite
/// opens it (opening a WAL database creates files beside it). With a non-empty write-ahead log
/// beside it the header may be stale (after a crash the log holds the tail): then SQLite reads
/// it and the id and version are checked from there.
void requireAtlasFile(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw FileError(path, "cannot open the Atlas (missing or unreadable; `itmnav atlas init` makes one)");
  unsigned char head[100] = {};
  in.read(reinterpret_cast<char*>(head), sizeof head);
  if (in.gcount() < 100 || std::memcmp(head, "SQLite format 3", 16) != 0) {
    throw FileError(path, "not an itmnav Atlas (not even an SQLite database)");
  }
  std::error_code ec;
  const auto wal = fs::file_size(path + "-wal", ec);
  if (!ec && wal > 0) return;
  refuseForeignOrNewer(path, static_cast<long long>(bigEndian(head + 68, 4)), static_cast<long long>(bigEndian(head + 60, 4)));
  unsigned page_size = bigEndian(head + 16, 2);
  if (page_size == 1) page_size = 65536;
  const unsigned pages = bigEndian(head + 28, 4);
  const bool size_valid = pages > 0 && bigEndian(head + 24, 4) == bigEndian(head + 92, 4);
  const auto length = fs::file_size(path, ec);
  if (!ec && size_valid && length < static_cast<std::uintmax_t>(pages) * page_size) {
    throw FileError(path, "a truncated Atlas: its header counts " + std::to_string(pages) + " pages of " + std::to_string(page_size) +
                              " bytes, the file holds " + std::to_string(length) + " bytes");
  }
}

}  // namespace

void Atlas::Impl::fail(const std::string& what) const {
  const std::string why = db ? sqlite3_errmsg(db) : "cannot open";
  throw FileError(path, what + ": " + why);
}

void Atlas::Impl::exec(const char* sql, const std::string& what) const {
  char* error = nullptr;
  if (sqlite3_exec(db, sql, nullptr, nullptr, &error) != SQLITE_OK) {
    const std::string why = error ? error : "";
    sqlite3_free(error);
    throw FileError(path, what + ": " + why);
  }
}

Atlas::Impl::Statement::Statement(const Impl& atlas, const char* sql) : atlas_(atlas) {
  if (sqlite3_prepare_v2(atlas.db, sql, -1, &st_, nullptr) != SQLITE_OK) atlas.fail("cannot prepare a query");
}

bool Atlas::Impl::Statement::step() {
  const int rc = sqlite3_step(st_);
  if (rc == SQLITE_ROW) return true;
  if (rc == SQLITE_DONE) return false;
  atlas_.fail("query failed");
}

void Atlas::Impl::Statement::run() {
  if (step()) atlas_.fail("a statement returned rows");
}

std::string Atlas::Impl::Statement::text(int c) const {
  const auto* t = sqlite3_column_text(st_, c);
  return t ? std::string(reinterpret_cast<const char*>(t), static_cast<std::size_t>(sqlite3_column_bytes(st_, c))) : "";
}

std::string Atlas::Impl::Statement::blob(int c) const {
  const auto [bytes, size] = blobView(c);
  return bytes ? std::string(bytes, size) : "";
}

std::pair<const char*, std::size_t> Atlas::Impl::Statement::blobView(int c) const {
  const void* b = sqlite3_column_blob(st_, c);
  return {static_cast<const char*>(b), static_cast<std::size_t>(sqlite3_column_bytes(st_, c))};
}

Atlas::Impl::Statement& Atlas::Impl::Statement::check(int rc) {
  if (rc != SQLITE_OK) atlas_.fail("cannot bind a value");
  return *this;
}

Atlas::Impl::Transaction::Transaction(const Impl& atlas) : atlas_(atlas) { atlas.exec("BEGIN IMMEDIATE", "cannot start a transaction"); }

Atlas::Impl::Transaction::~Transaction() {
  if (!done_) sqlite3_exec(atlas_.db, "ROLLBACK", nullptr, nullptr, nullptr);
}

void Atlas::Impl::Transaction::commit() {
  atlas_.exec("COMMIT", "cannot commit");
  done_ = true;
}

Atlas::Impl::ReadTransaction::ReadTransaction(const Impl& atlas) : atlas_(atlas) {
  if (sqlite3_get_autocommit(atlas.db)) {
    atlas.exec("BEGIN DEFERRED", "cannot start a read");
    open_ = true;
  }
}

Atlas::Impl::ReadTransaction::~ReadTransaction() {
  // A read: nothing to lose. Ended whatever happens, or later reads would keep this snapshot.
  if (open_ && sqlite3_exec(atlas_.db, "COMMIT", nullptr, nullptr, nullptr) != SQLITE_OK)
    sqlite3_exec(atlas_.db, "ROLLBACK", nullptr, nullptr, nullptr);
}

int Atlas::Impl::pragmaInt(const char* sql) const {
  Statement s(*this, sql);
  return s.step() ? static_cast<int>(s.integer(0)) : 0;
}

void Atlas::Impl::configure(bool read_only) {
  sqlite3_busy_timeout(db, 10000);  // a writer's commit never fails a reader with "database is locked"
  exec("PRAGMA foreign_keys = ON", "cannot enable foreign keys");
  if (!read_only) {
    exec("PRAGMA journal_mode = WAL", "cannot switch to WAL");
    exec("PRAGMA synchronous = FULL", "cannot set synchronous");
  }
}

void Atlas::Impl::migrate() {
  const int version = pragmaInt("PRAGMA user_version");
  for (int v = version; v < kSchemaVersion; ++v) {
    Transaction t(*this);
    exec(kMigrations[v], "cannot upgrade the schema from version " + std::to_string(v));
    if (v == 1) {
      fillRelationCosts();
      Statement pairs(*this, "SELECT DISTINCT min(from_map, to_map), max(from_map, to_map) FROM relations WHERE status = 'active'");
      std::vector<std::pair<long long, long long>> linked;
      while (pairs.step()) linked.emplace_back(pairs.integer(0), pairs.integer(1));
      for (const auto& [a, b] : linked) refreshPairEdge(a, b);
    }
    exec(("PRAGMA user_version = " + std::to_string(v + 1)).c_str(), "cannot record the schema version");
    t.commit();
  }
}

void Atlas::Impl::fillRelationCosts() const {
  std::vector<std::pair<long long, double>> costs;
  {
    Statement s(*this, "SELECT id, covariance FROM relations WHERE cost IS NULL");
    while (s.step()) {
      const auto [bytes, size] = s.blobView(1);
      if (size != 36 * sizeof(double)) throw FileError(path, "relation " + std::to_string(s.integer(0)) + ": a covariance of " + std::to_string(size) + " bytes, not 36 doubles");
      Matrix6 c;
      covarianceFromBlob(bytes, c);
      costs.emplace_back(s.integer(0), edgeCost(c));
    }
  }
  for (const auto& [id, cost] : costs) {
    Statement u(*this, "UPDATE relations SET cost = ? WHERE id = ?");
    u.bind(1, cost).bind(2, id);
    u.run();
  }
}

bool Atlas::Impl::mapExists(long long id) const {
  Statement s(*this, "SELECT 1 FROM maps WHERE id = ?");
  s.bind(1, id);
  return s.step();
}

Atlas::Atlas(std::unique_ptr<Impl> impl) : impl_(std::move(impl)) {}
Atlas::Atlas(Atlas&&) noexcept = default;
Atlas& Atlas::operator=(Atlas&&) noexcept = default;
Atlas::~Atlas() = default;

const std::string& Atlas::path() const { return impl_->path; }

namespace {
Atlas::Impl* newDatabase(std::unique_ptr<Atlas::Impl>& impl, const char* filename, int flags, bool in_memory) {
  if (sqlite3_open_v2(filename, &impl->db, flags, nullptr) != SQLITE_OK) impl->fail("cannot create the Atlas");
  if (!in_memory) impl->configure(false);
  impl->exec("PRAGMA foreign_keys = ON", "cannot enable foreign keys");
  impl->exec(("PRAGMA application_id = " + std::to_string(kApplicationId)).c_str(), "cannot mark the file as an Atlas");
  impl->migrate();
  return impl.get();
}
}  // namespace

Atlas Atlas::create(const std::string& path) {
  std::error_code ec;
  if (fs::exists(path, ec)) throw FileError(path, "exists already: refusing to replace it (open it instead)");
  auto impl = std::make_unique<Impl>();
  impl->path = path;
  newDatabase(impl, path.c_str(), SQLITE_OPEN_READWRITE | SQLITE_OPEN_CREATE | SQLITE_OPEN_NOMUTEX, false);
  return Atlas(std::move(impl));
}

Atlas Atlas::inMemory() {
  auto impl = std::make_unique<Impl>();
  impl->path = ":memory:";
  newDatabase(impl, ":memory:", SQLITE_OPEN_READWRITE | SQLITE_OPEN_CREATE | SQLITE_OPEN_MEMORY | SQLITE_OPEN_NOMUTEX, true);
  return Atlas(std::move(impl));
}

Atlas Atlas::open(const std::string& path, bool read_only) {
  requireAtlasFile(path);
  auto impl = std::make_unique<Impl>();
  impl->path = path;
  const int flags = (read_only ? SQLITE_OPEN_READONLY : SQLITE_OPEN_READWRITE) | SQLITE_OPEN_NOMUTEX;
  if (sqlite3_open_v2(path.c_str(), &impl->db, flags, nullptr) != SQLITE_OK) impl->fail("cannot open the Atlas");
  sqlite3_busy_timeout(impl->db, 10000);
  int app = 0, version = 0;
  try {
    app = impl->pragmaInt("PRAGMA application_id");
    version = impl->pragmaInt("PRAGMA user_version");
    Impl::Statement probe(*impl, "SELECT count(*) FROM sqlite_schema");  // reads the schema pages
    probe.step();
  } catch (const FileError&) {
    throw FileError(path, "not a readable itmnav Atlas (truncated or corrupt database)");
  }
  refuseForeignOrNewer(path, app, version);
  impl->configure(read_only);
  if (version < kSchemaVersion) {
    if (read_only) throw FileError(path, "an Atlas of an older schema (version " + std::to_string(version) + "): open it once for writing (e.g. `itmnav atlas check`) to upgrade it");
    impl->migrate();
  }
  return Atlas(std::move(impl));
}

std::string Atlas::integrityCheck() const {
  Impl::Statement s(*impl_, "PRAGMA integrity_check");
  std::string verdict;
  while (s.step()) verdict += (verdict.empty() ? "" : "; ") + s.text(0);
  return verdict.empty() ? "no answer" : verdict;
}

}  // namespace itmnav::atlas
