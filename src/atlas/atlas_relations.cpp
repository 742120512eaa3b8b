// The Atlas's relations: every estimate kept (superseded or disabled, never overwritten), the
// best relation of a pair under a policy, the relation graph kept up to date between queries,
// chains and the poses derived through them.
#include <Eigen/Eigenvalues>

#include <cmath>
#include <cstring>
#include <algorithm>
#include <set>

#include "atlas_db.h"

namespace itmnav::atlas {

const char* statusName(RelationStatus status) {
  switch (status) {
    case RelationStatus::active: return "active";
    case RelationStatus::superseded: return "superseded";
    default: return "disabled";
  }
}

Relation makeRelation(long long from, long long to, const PoseWithCovariance& relative, std::string source, double time) {
  Relation r;
  r.from = from;
  r.to = to;
  r.relative = relative;
  r.source = std::move(source);
  r.time = time;
  return r;
}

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

void poseFromBlob(const char* bytes, Pose& pose) {
  double v[12];
  std::memcpy(v, bytes, sizeof v);
  pose = Pose::Identity();
  for (int r = 0; r < 3; ++r)
    for (int c = 0; c < 4; ++c) pose.matrix()(r, c) = v[r * 4 + c];
}

void covarianceFromBlob(const char* bytes, Matrix6& m) {
  double v[36];
  std::memcpy(v, bytes, sizeof v);
  for (int r = 0; r < 6; ++r)
    for (int c = 0; c < 6; ++c) m(r, c) = v[r * 6 + c];
}

namespace {

constexpr const char* kRelationColumns = "id, from_map, to_map, pose, covariance, source, time, fitness, inlier_rmse, status, superseded_by";

/// The pose and covariance of a row (columns 3 and 4), their sizes checked.
void readRelative(const Atlas::Impl& atlas, const Atlas::Impl::Statement& s, long long id, PoseWithCovariance& out) {
  const auto [pose, pose_size] = s.blobView(3);
  const auto [cov, cov_size] = s.blobView(4);
  if (pose_size != 12 * sizeof(double) || cov_size != 36 * sizeof(double)) {
    throw ParseError({atlas.path, std::nullopt, std::nullopt}, "relation " + std::to_string(id), "a pose of 12 and a covariance of 36 doubles",
                     std::to_string(pose_size) + " and " + std::to_string(cov_size) + " bytes");
  }
  poseFromBlob(pose, out.pose);
  covarianceFromBlob(cov, out.covariance);
}

/// One row of `s` (kRelationColumns) as a candidate oriented from the smaller map id to the larger.
Candidate candidateFrom(const Atlas::Impl& atlas, const Atlas::Impl::Statement& s, std::pair<long long, long long>& pair) {
  Candidate c;
  c.id = s.integer(0);
  const long long from = s.integer(1), to = s.integer(2);
  readRelative(atlas, s, c.id, c.relative);
  c.source = s.text(5);
  c.time = s.real(6);
  if (from > to) c.relative = inverse(c.relative);
  pair = {std::min(from, to), std::max(from, to)};
  return c;
}

using PairKey = std::pair<long long, long long>;
struct PairHash {
  std::size_t operator()(const PairKey& p) const { return std::hash<long long>()(p.first * 1000003 ^ p.second); }
};

}  // namespace

Relation Atlas::Impl::relationFrom(const Statement& s) const {
  Relation r;
  r.id = s.integer(0);
  r.from = s.integer(1);
  r.to = s.integer(2);
  readRelative(*this, s, r.id, r.relative);
  r.source = s.text(5);
  r.time = s.real(6);
  if (!s.isNull(7)) r.fitness = s.real(7);
  if (!s.isNull(8)) r.inlier_rmse_m = s.real(8);
  const std::string status = s.text(9);
  r.status = status == "active" ? RelationStatus::active : status == "superseded" ? RelationStatus::superseded : RelationStatus::disabled;
  if (!s.isNull(10)) r.superseded_by = s.integer(10);
  return r;
}

std::vector<Relation> Atlas::Impl::selectRelations(const std::string& where, const std::vector<long long>& args) const {
  const std::string sql = std::string("SELECT ") + kRelationColumns + " FROM relations " + where + " ORDER BY id";
  Statement s(*this, sql.c_str());
  for (std::size_t i = 0; i < args.size(); ++i) s.bind(static_cast<int>(i + 1), args[i]);
  std::vector<Relation> out;
  while (s.step()) out.push_back(relationFrom(s));
  return out;
}

long long Atlas::Impl::insertRelation(const Relation& r) const {
  if (r.from == r.to) throw InvalidArgument("atlas: a relation links two different maps");
  if (!mapExists(r.from) || !mapExists(r.to)) throw InvalidArgument(path + ": no map " + std::to_string(mapExists(r.from) ? r.to : r.from));
  if (!r.relative.pose.matrix().allFinite() || !r.relative.covariance.allFinite()) {
    throw InvalidArgument("atlas: a relation's pose and covariance must be finite");
  }
  const Eigen::SelfAdjointEigenSolver<Matrix6> eig(0.5 * (r.relative.covariance + r.relative.covariance.transpose()));
  if (!(eig.eigenvalues().minCoeff() > 0)) throw InvalidArgument("atlas: a relation's covariance must be positive definite");
  if (r.source.empty()) throw InvalidArgument("atlas: a relation needs a source (odometry, icp, operator, gps, ...)");
  if (!std::isfinite(r.time)) throw InvalidArgument("atlas: a relation's time must be finite");
  Statement s(*this,
              "INSERT INTO relations(from_map, to_map, pose, covariance, source, time, fitness, inlier_rmse, status, cost)"
              " VALUES (?, ?, ?, ?, ?, ?, ?, ?, 'active', ?)");
  s.bind(1, r.from).bind(2, r.to).bindBlob(3, poseBlob(r.relative.pose)).bindBlob(4, covarianceBlob(r.relative.covariance));
  s.bind(5, r.source).bind(6, r.time).bind(7, r.fitness).bind(8, r.inlier_rmse_m).bind(9, edgeCost(r.relative.covariance));
  s.run();
  const long long id = sqlite3_last_insert_rowid(db);
  refreshPairEdge(std::min(r.from, r.to), std::max(r.from, r.to));
  return id;
}

long long Atlas::Impl::statusRevision() const {
  Statement s(*this, "SELECT value FROM settings WHERE key = 'relation_status_revision'");
  return s.step() ? std::stoll(s.text(0)) : 0;
}

void Atlas::Impl::bumpStatusRevision() const {
  exec("INSERT INTO settings(key, value) VALUES ('relation_status_revision', '1') ON CONFLICT(key) DO UPDATE SET value = CAST(value AS "
       "INTEGER) + 1",
       "cannot record a relation's change of status");
}

void Atlas::Impl::refreshPairEdge(long long a, long long b) const {
  std::vector<Candidate> candidates;
  // The pair's relations through relations_from / relations_to (a status term in the WHERE
  // would send SQLite to relations_graph and a scan of every active relation).
  for (const Relation& r : selectRelations("WHERE (from_map = ?1 AND to_map = ?2) OR (from_map = ?2 AND to_map = ?1)", {a, b}))
    if (r.status == RelationStatus::active) candidates.push_back({r.from == a ? r.relative : inverse(r.relative), r.source, r.time, r.id});
  if (candidates.empty()) {
    Statement d(*this, "DELETE FROM pair_edges WHERE a = ? AND b = ?");
    d.bind(1, a).bind(2, b);
    d.run();
    return;
  }
  const PoseWithCovariance edge = selectRelation(candidates, RelationPolicy{});
  Statement u(*this,
              "INSERT INTO pair_edges(a, b, pose, covariance, cost, relations) VALUES (?, ?, ?, ?, ?, ?) ON CONFLICT(a, b) DO UPDATE SET "
              "pose = excluded.pose, covariance = excluded.covariance, cost = excluded.cost, relations = excluded.relations");
  u.bind(1, a).bind(2, b).bindBlob(3, poseBlob(edge.pose)).bindBlob(4, covarianceBlob(edge.covariance));
  u.bind(5, edgeCost(edge.covariance)).bind(6, static_cast<long long>(candidates.size()));
  u.run();
}

PoseWithCovariance Atlas::Impl::cachedRow(RowCache& cache, long long id) const {
  const auto cached = cache.rows.find(id);
  if (cached != cache.rows.end()) return cached->second;
  if (!cache.by_id) cache.by_id = std::make_unique<Statement>(*this, cache.sql);
  Statement& s = *cache.by_id;
  s.reset();
  s.bind(1, id);
  if (!s.step()) throw FileError(path, std::string(cache.what) + " " + std::to_string(id) + " vanished while a chain was read");
  PoseWithCovariance r;
  readRelative(*this, s, id, r);
  s.reset();
  cache.rows.emplace(id, r);
  return r;
}

void Atlas::Impl::cacheRows(RowCache& cache, std::vector<long long> ids) const {
  std::sort(ids.begin(), ids.end());
  ids.erase(std::unique(ids.begin(), ids.end()), ids.end());
  cache.rows.reserve(cache.rows.size() + ids.size());
  for (long long id : ids) cachedRow(cache, id);
}

const RelationGraph& Atlas::Impl::graph(const RelationPolicy& policy) const {
  CachedGraph& g = graphs[policy.name()];
  const long long revision = statusRevision();
  if (policy.prefer.empty() && !policy.newest) return fusedGraph(g, revision);
  const std::string select = std::string("SELECT ") + kRelationColumns + " FROM relations WHERE status = 'active'";
  // A pair's relations: one is its edge by key (whatever the policy, its relation is the one);
  // several are selected or fused by the policy and the edge holds the result.
  auto remake = [&](long long a, long long b) {
    // Two index lookups (relations_graph), not a scan: an OR of the two orientations would not use it.
    Statement s(*this, (select + " AND from_map = ?1 AND to_map = ?2 UNION ALL " + select + " AND from_map = ?2 AND to_map = ?1 ORDER BY id").c_str());
    s.bind(1, a).bind(2, b);
    std::vector<Candidate> candidates;
    PairKey pair, stored;  // the relation's own orientation and cost: the key fetches it as stored
    double stored_cost = 0;
    while (s.step()) {
      stored = {s.integer(1), s.integer(2)};
      PoseWithCovariance raw;
      readRelative(*this, s, s.integer(0), raw);
      stored_cost = edgeCost(raw.covariance);  // as the cost column holds it
      candidates.push_back(candidateFrom(*this, s, pair));
      g.last_relation = std::max(g.last_relation, candidates.back().id);
    }
    if (candidates.size() == 1)
      g.graph->setEdgeByKey(stored.first, stored.second, stored_cost, candidates[0].id);
    else if (!candidates.empty())
      g.graph->setEdge({a, b, selectRelation(candidates, policy)});
  };
  if (!g.graph || revision != g.status_revision) {  // built from every active relation
    // From the relations_graph index alone (no pose is read): pairs of one relation become edges
    // by key at once; pairs of several are remade from their relations.
    g.last_relation = 0;
    g.graph = std::make_unique<RelationGraph>();
    Statement ids(*this, "SELECT from_map, to_map, cost, id FROM relations INDEXED BY relations_graph WHERE status = 'active'");
    struct Row {
      long long from, to;
      double cost;
      long long id;
    };
    std::vector<Row> rows;
    std::unordered_map<PairKey, int, PairHash> count;
    while (ids.step()) {
      rows.push_back({ids.integer(0), ids.integer(1), ids.real(2), ids.integer(3)});
      ++count[{std::min(rows.back().from, rows.back().to), std::max(rows.back().from, rows.back().to)}];
    }
    std::sort(rows.begin(), rows.end(), [](const Row& x, const Row& y) { return x.id < y.id; });  // a deterministic edge order
    for (const Row& r : rows) {
      g.last_relation = std::max(g.last_relation, r.id);
      const PairKey pair{std::min(r.from, r.to), std::max(r.from, r.to)};
      int& n = count[pair];
      if (n == 1) g.graph->setEdgeByKey(r.from, r.to, r.cost, r.id);
      else if (n > 1) remake(pair.first, pair.second), n = 0;  // once per pair
    }
    g.status_revision = revision;
    return *g.graph;
  }
  // Relations are never deleted and every change of status bumps the revision: what is new is
  // what has a larger id. Each pair it touches gets its edge remade from all its relations.
  Statement fresh(*this, "SELECT min(from_map, to_map), max(from_map, to_map) FROM relations WHERE id > ? AND status = 'active'");
  fresh.bind(1, g.last_relation);
  std::vector<PairKey> touched;
  while (fresh.step()) touched.emplace_back(fresh.integer(0), fresh.integer(1));
  std::sort(touched.begin(), touched.end());
  touched.erase(std::unique(touched.begin(), touched.end()), touched.end());
  for (const auto& [a, b] : touched) remake(a, b);
  return *g.graph;
}

const RelationGraph& Atlas::Impl::fusedGraph(CachedGraph& g, long long revision) const {
  auto edgeOf = [&](Statement& s) { g.graph->setEdgeByKey(s.integer(0), s.integer(1), s.real(2), s.integer(3)); };
  Statement newest(*this, "SELECT max(id) FROM relations");
  newest.step();
  const long long last = newest.isNull(0) ? 0 : newest.integer(0);
  if (!g.graph || revision != g.status_revision) {  // the whole site, from the pair_edges_graph index alone
    g.graph = std::make_unique<RelationGraph>();
    pair_edge_rows.rows.clear();
    Statement s(*this, "SELECT a, b, cost, id FROM pair_edges INDEXED BY pair_edges_graph");
    std::vector<RelationGraph::KeyedEdge> edges;
    while (s.step()) edges.push_back({s.integer(0), s.integer(1), s.real(2), s.integer(3)});
    g.graph->setEdgesByKey(edges);
    g.status_revision = revision;
  } else if (last != g.last_relation) {  // the pairs that new relations touched
    Statement fresh(*this,
                    "SELECT a, b, cost, id FROM pair_edges WHERE (a, b) IN (SELECT min(from_map, to_map), max(from_map, to_map) FROM "
                    "relations WHERE id > ?)");
    fresh.bind(1, g.last_relation);
    while (fresh.step()) {
      pair_edge_rows.rows.erase(fresh.integer(3));
      edgeOf(fresh);
    }
  }
  g.last_relation = last;
  return *g.graph;
}

long long Atlas::addRelation(Relation r) {
  Impl::Transaction t(*impl_);
  const long long id = impl_->insertRelation(r);
  t.commit();
  return id;
}

std::vector<Relation> Atlas::relations(long long a, long long b) const {
  return impl_->selectRelations("WHERE (from_map = ?1 AND to_map = ?2) OR (from_map = ?2 AND to_map = ?1)", {a, b});
}

std::vector<Relation> Atlas::allRelations() const { return impl_->selectRelations("", {}); }

std::vector<Relation> Atlas::activeRelations() const { return impl_->selectRelations("WHERE status = 'active'", {}); }

void Atlas::disableRelation(long long id) {
  Impl::Transaction t(*impl_);
  Impl::Statement s(*impl_, "UPDATE relations SET status = 'disabled' WHERE id = ? AND status = 'active'");
  s.bind(1, id);
  s.run();
  if (sqlite3_changes(impl_->db) != 1) throw InvalidArgument(impl_->path + ": no active relation " + std::to_string(id));
  const Relation r = impl_->selectRelations("WHERE id = ?1", {id}).front();
  impl_->refreshPairEdge(std::min(r.from, r.to), std::max(r.from, r.to));
  impl_->bumpStatusRevision();
  t.commit();
}

long long Atlas::supersedeRelation(long long old_id, Relation replacement) {
  Impl::Transaction t(*impl_);  // both or neither
  if (impl_->selectRelations("WHERE id = ?1 AND status = 'active'", {old_id}).empty()) {
    throw InvalidArgument(impl_->path + ": no active relation " + std::to_string(old_id));
  }
  const long long id = impl_->insertRelation(replacement);
  Impl::Statement s(*impl_, "UPDATE relations SET status = 'superseded', superseded_by = ? WHERE id = ?");
  s.bind(1, id).bind(2, old_id);
  s.run();
  const Relation old = impl_->selectRelations("WHERE id = ?1", {old_id}).front();
  impl_->refreshPairEdge(std::min(old.from, old.to), std::max(old.from, old.to));
  impl_->bumpStatusRevision();
  t.commit();
  return id;
}

std::optional<PoseWithCovariance> Atlas::bestRelation(long long a, long long b, const RelationPolicy& policy) const {
  std::vector<Candidate> candidates;
  for (const Relation& r : relations(a, b)) {
    if (r.status != RelationStatus::active) continue;
    candidates.push_back({r.from == a ? r.relative : inverse(r.relative), r.source, r.time, r.id});
  }
  if (candidates.empty()) return std::nullopt;
  return selectRelation(candidates, policy);
}

std::optional<Chain> Atlas::chain(long long a, long long b, const RelationPolicy& policy) const {
  const Impl::ReadTransaction snapshot(*impl_);  // the graph and the chain's relations as of one moment
  const RelationGraph& graph = impl_->graph(policy);
  Impl::RowCache& rows = policy.prefer.empty() && !policy.newest ? impl_->pair_edge_rows : impl_->relation_rows;
  return graph.chain(
      a, b, [&](long long id) { return impl_->cachedRow(rows, id); }, [&](std::vector<long long> ids) { impl_->cacheRows(rows, std::move(ids)); });
}

long long Atlas::anchor() const {
  {
    Impl::Statement s(*impl_, "SELECT value FROM settings WHERE key = 'anchor'");
    if (s.step()) return std::stoll(s.text(0));
  }
  Impl::Statement s(*impl_, "SELECT MIN(id) FROM maps");
  if (!s.step() || s.isNull(0)) throw InvalidArgument(impl_->path + ": the Atlas holds no map, so no anchor");
  return s.integer(0);
}

void Atlas::setAnchor(long long map) {
  if (!impl_->mapExists(map)) throw InvalidArgument(impl_->path + ": no map " + std::to_string(map));
  Impl::Transaction t(*impl_);
  Impl::Statement s(*impl_, "INSERT INTO settings(key, value) VALUES ('anchor', ?) ON CONFLICT(key) DO UPDATE SET value = excluded.value");
  s.bind(1, std::to_string(map));
  s.run();
  t.commit();
}

std::optional<DerivedPose> Atlas::pose(long long map, const RelationPolicy& policy) const {
  if (!impl_->mapExists(map)) throw InvalidArgument(impl_->path + ": no map " + std::to_string(map));
  const long long a = anchor();
  auto c = chain(a, map, policy);
  if (!c) return std::nullopt;
  return DerivedPose{map, a, std::move(*c)};
}

std::vector<long long> Atlas::neighbours(long long map) const {
  std::set<long long> out;
  for (const Relation& r : impl_->selectRelations("WHERE status = 'active' AND (from_map = ?1 OR to_map = ?1)", {map})) {
    out.insert(r.from == map ? r.to : r.from);
  }
  return {out.begin(), out.end()};
}

}  // namespace itmnav::atlas
