// The Atlas's arithmetic on relations (paper §8): fusing several estimates of how two maps lie
// relative to each other, and finding the chain of relations that links two maps with the least
// uncertainty. Pure functions of their inputs; the store (atlas.h) feeds them.
//
// A relation from map A to map B is T_AB (a point in B's frame, expressed in A's frame is
// T_AB * p) with a 6x6 covariance in core's convention (right perturbation, translation then
// rotation: T = T_AB exp(e), e ~ N(0, C)).
#pragma once

#include <functional>
#include <optional>
#include <string>
#include <vector>

#include "itmnav/atlas/flat_index.h"
#include "itmnav/core/se3.h"

namespace itmnav::atlas {

/// Information-weighted fusion of independent estimates of one relative pose, on the tangent
/// space at a common linearisation point T0, iterated (Gauss-Newton, T0 <- result) until the
/// step is below 1e-12: with e_i = log(T0^-1 T_i), the result is T0 exp(d), d = (sum C_i^-1)^-1
/// sum C_i^-1 e_i, covariance (sum C_i^-1)^-1. The Jacobian of log between nearby poses is
/// taken as the identity (exact when the estimates agree, first-order otherwise). Every
/// covariance must be positive definite (InvalidArgument otherwise); one estimate is returned as is.
PoseWithCovariance fuseRelations(const std::vector<PoseWithCovariance>& estimates);

/// One stored relation between a pair, oriented the way the caller asked, with what a policy
/// selects by.
struct Candidate {
  PoseWithCovariance relative;
  std::string source;
  double time = 0;
  long long id = 0;  ///< breaks ties in time: the later-added wins
};

/// How the relation between two maps is made from the active relations stored between them.
/// `prefer`: sources in order of trust; the relations of the first one present are used alone,
/// all of them when none is present (e.g. {"operator"}: an operator's word overrides scan
/// matching and odometry). Then `newest` takes the newest of those (by time, then id) instead
/// of fusing them (fuseRelations). The default fuses every active relation.
struct RelationPolicy {
  std::vector<std::string> prefer;
  bool newest = false;
  /// "fuse", "newest", "prefer=operator,icp;fuse": names the policy in reports and caches.
  std::string name() const;
};

/// The relation a policy makes of a pair's candidates (none: InvalidArgument).
PoseWithCovariance selectRelation(const std::vector<Candidate>& candidates, const RelationPolicy& policy);

/// One edge of the relation graph: the (fused or selected) relation from `from` to `to`.
struct GraphEdge {
  long long from = 0, to = 0;
  PoseWithCovariance relation;
};

/// The chain linking two maps: the maps in order, and the composed relation from the first to
/// the last with its propagated covariance (relations independent).
struct Chain {
  std::vector<long long> maps;
  PoseWithCovariance relation;
  double cost = 0;  ///< the sum of the edges' costs (see chainSearch)
};

/// Cost of traversing an edge: the trace of its covariance, translation (m^2) plus rotation
/// (rad^2) weighted by `rotation_weight_m2` (metres^2 per rad^2; default 1 m^2: a radian of
/// yaw at 1 m range is a metre). Traces add along a chain to first order, which makes the
/// least-uncertain chain a shortest path.
double edgeCost(const Matrix6& covariance, double rotation_weight_m2 = 1.0);

/// The relation graph, indexed once for repeated chain searches. An edge either holds its
/// relation (setEdge) or only its cost and a key by which the caller fetches the relation when a
/// chain passes through it (setEdgeByKey): a graph of a site's every relation then fits in a few
/// bytes per edge, and only a chain's own relations are ever read.
class RelationGraph {
 public:
  explicit RelationGraph(std::vector<GraphEdge> edges = {}, double rotation_weight_m2 = 1.0);
  /// Adds the edge between e.from and e.to, or replaces the one there (whichever way it was
  /// stored): a new or improved relation, without rebuilding the graph.
  void setEdge(const GraphEdge& e);
  /// The same for an edge known by its cost (edgeCost of its covariance) and a key >= 0; the
  /// relation from `from` to `to` is asked of `relation_of(key)` when a chain uses it.
  void setEdgeByKey(long long from, long long to, double cost, long long key);
  struct KeyedEdge {
    long long from, to;
    double cost;
    long long key;
  };
  /// setEdgeByKey for each edge, in order, with the graph's storage sized for them first (a
  /// site's whole graph loads in one go: growing the indexes edge by edge was most of its time).
  void setEdgesByKey(const std::vector<KeyedEdge>& edges);
  /// Dijkstra over the edges (each usable both ways: backwards as the inverse relation) from map
  /// `from` to map `to`. Empty when they are not linked. Deterministic for a given edge order.
  /// `relation_of` fetches the relations of edges set by key (needed only when there are any).
  /// `prefetch`, when given, is called once with the keys of the chain's edges set by key before
  /// `relation_of` is asked for any (a store then reads them in one ordered pass).
  std::optional<Chain> chain(long long from, long long to,
                             const std::function<PoseWithCovariance(long long key)>& relation_of = {},
                             const std::function<void(std::vector<long long> keys)>& prefetch = {}) const;
  std::size_t edgeCount() const { return edges_.size(); }

 private:
  struct Step {
    int next;         ///< node index
    int edge;         ///< index into edges_
    bool forward;
    double cost;
  };
  struct Edge {
    long long from, to;  ///< as its relation is oriented
    long long key;       ///< the caller's key, or -1 - (index into stored_)
  };
  std::vector<Edge> edges_;
  std::vector<PoseWithCovariance> stored_;
  double rotation_weight_m2_;
  std::vector<long long> map_of_node_;
  std::vector<std::vector<Step>> adjacent_;
  // Map -> node. Map ids are a database's row ids, mostly dense from 1: those below a bound that
  // grows with the graph are indexed directly, the others hashed (node() looks in both).
  std::vector<int> node_of_dense_map_;
  FlatIndex<long long> node_of_sparse_map_;
  FlatIndex<std::pair<long long, long long>> edge_of_pair_;  ///< (smaller id, larger) -> edge
  int node(long long map) const;
  int addNode(long long map);
  void put(long long from, long long to, double cost, long long key);
  void link(int a, int b, long long from, long long to, double cost, long long key);  ///< put, nodes a and b found
};

/// One search on a graph built for it (RelationGraph for many).
std::optional<Chain> chainSearch(const std::vector<GraphEdge>& edges, long long from, long long to,
                                 double rotation_weight_m2 = 1.0);

}  // namespace itmnav::atlas
