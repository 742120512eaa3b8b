// Inside the Atlas: the SQLite connection, prepared statements, transactions and the rows'
// encodings, shared by atlas_open.cpp (schema), atlas_maps.cpp and atlas_relations.cpp.
#pragma once

#include <sqlite3.h>

#include <memory>
#include <optional>
#include <string>
#include <unordered_map>
#include <vector>

#include "itmnav/atlas/atlas.h"
#include "itmnav/core/errors.h"

namespace itmnav::atlas {

struct Atlas::Impl {
  std::string path;
  sqlite3* db = nullptr;

  ~Impl() {
    if (db) sqlite3_close_v2(db);
  }

  [[noreturn]] void fail(const std::string& what) const;
  void exec(const char* sql, const std::string& what) const;

  /// A prepared statement, finalised on destruction.
  class Statement {
   public:
    Statement(const Impl& atlas, const char* sql);
    Statement(const Statement&) = delete;
    Statement& operator=(const Statement&) = delete;
    ~Statement() { sqlite3_finalize(st_); }
    Statement& bind(int i, long long v) { return check(sqlite3_bind_int64(st_, i, v)); }
    Statement& bind(int i, double v) { return check(sqlite3_bind_double(st_, i, v)); }
    Statement& bind(int i, const std::string& v) {
      return check(sqlite3_bind_text(st_, i, v.data(), static_cast<int>(v.size()), SQLITE_TRANSIENT));
    }
    Statement& bindBlob(int i, const std::string& v) {
      return check(sqlite3_bind_blob(st_, i, v.data(), static_cast<int>(v.size()), SQLITE_TRANSIENT));
    }
    Statement& bindNull(int i) { return check(sqlite3_bind_null(st_, i)); }
    template <class T>
    Statement& bind(int i, const std::optional<T>& v) {
      return v ? bind(i, *v) : bindNull(i);
    }
    /// true while there is a row.
    bool step();
    void run();
    long long integer(int c) const { return sqlite3_column_int64(st_, c); }
    double real(int c) const { return sqlite3_column_double(st_, c); }
    bool isNull(int c) const { return sqlite3_column_type(st_, c) == SQLITE_NULL; }
    std::string text(int c) const;
    std::string blob(int c) const;
    /// The column's bytes in place (valid until the next step).
    std::pair<const char*, std::size_t> blobView(int c) const;
    /// Ready to run again with new bindings.
    void reset() {
      sqlite3_reset(st_);
      sqlite3_clear_bindings(st_);
    }

   private:
    Statement& check(int rc);
    const Impl& atlas_;
    sqlite3_stmt* st_ = nullptr;
  };

  /// BEGIN IMMEDIATE ... COMMIT, rolled back when an exception leaves the scope.
  class Transaction {
   public:
    explicit Transaction(const Impl& atlas);
    ~Transaction();
    void commit();

   private:
    const Impl& atlas_;
    bool done_ = false;
  };

  /// A read of several statements from one snapshot (BEGIN DEFERRED ... COMMIT), or nothing
  /// when a transaction is already open. Besides consistency, SQLite then takes its file lock
  /// once, not around every statement (a 1,000-relation chain made 2,000 fcntl calls).
  class ReadTransaction {
   public:
    explicit ReadTransaction(const Impl& atlas);
    ~ReadTransaction();

   private:
    const Impl& atlas_;
    bool open_ = false;
  };

  int pragmaInt(const char* sql) const;
  void configure(bool read_only);
  void migrate();
  void fillRelationCosts() const;  ///< schema 1 -> 2
  /// Remakes pair_edges' row of a < b from the pair's active relations (inside the caller's
  /// transaction): fused, or gone when none is active.
  void refreshPairEdge(long long a, long long b) const;
  bool mapExists(long long id) const;

  // Rows.
  static constexpr const char* kMapColumns =
      "id, kind, sensor, time, frame, metadata, payload_path, payload_sha256, min_x, max_x, min_y, max_y, footprint";
  MapRecord mapFrom(const Statement& s) const;  ///< the kMapColumns of a row, without the payload
  Relation relationFrom(const Statement& s) const;
  std::vector<Relation> selectRelations(const std::string& where, const std::vector<long long>& args) const;
  long long insertMap(MapRecord map) const;
  long long insertRelation(const Relation& relation) const;
  void checkPayload(const MapRecord& map) const;

  /// The relation graph under one policy, kept up to date as relations are added (incrementally
  /// when only new relations arrived since, rebuilt when a status changed or another connection
  /// wrote).
  const RelationGraph& graph(const RelationPolicy& policy) const;
  struct CachedGraph {
    std::unique_ptr<RelationGraph> graph;
    long long last_relation = 0;     ///< the largest relation id it has read
    long long status_revision = -1;  ///< settings' relation_status_revision when it was built
  };
  mutable std::unordered_map<std::string, CachedGraph> graphs;
  /// The default policy's graph, from pair_edges.
  const RelationGraph& fusedGraph(CachedGraph& g, long long revision) const;
  /// Rows of one table read by id for chains (columns id, from, to, pose, covariance), kept.
  struct RowCache {
    const char* sql;                                   ///< SELECT id, from, to, pose, covariance ... WHERE id = ?
    const char* what;                                  ///< names a row in errors
    std::unique_ptr<Statement> by_id;                  ///< prepared once
    std::unordered_map<long long, PoseWithCovariance> rows;
  };
  PoseWithCovariance cachedRow(RowCache& cache, long long id) const;
  /// Reads the rows of `ids` not cached yet, in the order of their ids (neighbouring rows share
  /// pages: a chain's relations read in its own order jumped about the file).
  void cacheRows(RowCache& cache, std::vector<long long> ids) const;
  /// Relations as stored (from_map -> to_map); a stored pose and covariance never change.
  mutable RowCache relation_rows{"SELECT id, from_map, to_map, pose, covariance FROM relations WHERE id = ?", "relation", {}, {}};
  /// Pair edges (a -> b); entries of changed pairs are dropped.
  mutable RowCache pair_edge_rows{"SELECT id, a, b, pose, covariance FROM pair_edges WHERE id = ?", "pair edge", {}, {}};
  long long statusRevision() const;
  void bumpStatusRevision() const;  ///< inside the caller's transaction
};

/// Bytes of a pose (12 doubles, row-major 3x4) and a covariance (36 doubles), and back.
std::string poseBlob(const Pose& pose);
std::string covarianceBlob(const Matrix6& m);
void poseFromBlob(const char* bytes, Pose& pose);
void covarianceFromBlob(const char* bytes, Matrix6& m);

}  // namespace itmnav::atlas
