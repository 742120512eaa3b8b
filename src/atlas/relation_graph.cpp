#include "itmnav/atlas/relation_graph.h"

#include <Eigen/Cholesky>

#include <algorithm>
#include <functional>
#include <limits>
#include <map>
#include <queue>
#include <tuple>

#include "itmnav/core/errors.h"

namespace itmnav::atlas {

namespace {
Matrix6 informationOf(const Matrix6& covariance) {
  const Eigen::LLT<Matrix6> llt(covariance);
  if (llt.info() != Eigen::Success) throw InvalidArgument("relation covariance is not positive definite");
  return llt.solve(Matrix6::Identity());
}
}  // namespace

PoseWithCovariance fuseRelations(const std::vector<PoseWithCovariance>& estimates) {
  if (estimates.empty()) throw InvalidArgument("fuseRelations: no estimate to fuse");
  std::vector<Matrix6> information;
  information.reserve(estimates.size());
  for (const auto& e : estimates) information.push_back(informationOf(e.covariance));
  if (estimates.size() == 1) return estimates.front();
  Matrix6 total = Matrix6::Zero();
  for (const auto& w : information) total += w;
  const Matrix6 covariance = informationOf(total);  // (sum C_i^-1)^-1
  Pose t0 = estimates.front().pose;
  for (int iteration = 0; iteration < 50; ++iteration) {
    Tangent6 weighted = Tangent6::Zero();
    for (std::size_t i = 0; i < estimates.size(); ++i) weighted += information[i] * se3Log(t0.inverse() * estimates[i].pose);
    const Tangent6 step = covariance * weighted;
    t0 = t0 * se3Exp(step);
    if (step.norm() < 1e-12) break;
  }
  return {t0, 0.5 * (covariance + covariance.transpose())};
}

std::string RelationPolicy::name() const {
  std::string out;
  if (!prefer.empty()) {
    out = "prefer=";
    for (std::size_t i = 0; i < prefer.size(); ++i) out += (i ? "," : "") + prefer[i];
    out += ";";
  }
  return out + (newest ? "newest" : "fuse");
}

PoseWithCovariance selectRelation(const std::vector<Candidate>& candidates, const RelationPolicy& policy) {
  if (candidates.empty()) throw InvalidArgument("selectRelation: no relation to select from");
  std::vector<const Candidate*> chosen;
  for (const std::string& source : policy.prefer) {
    for (const Candidate& c : candidates)
      if (c.source == source) chosen.push_back(&c);
    if (!chosen.empty()) break;
  }
  if (chosen.empty())
    for (const Candidate& c : candidates) chosen.push_back(&c);
  if (policy.newest) {
    return (*std::max_element(chosen.begin(), chosen.end(), [](const Candidate* x, const Candidate* y) {
             return std::tie(x->time, x->id) < std::tie(y->time, y->id);
           }))->relative;
  }
  if (chosen.size() == 1) return chosen.front()->relative;  // stored relations are checked positive definite
  std::vector<PoseWithCovariance> estimates;
  for (const Candidate* c : chosen) estimates.push_back(c->relative);
  return fuseRelations(estimates);
}

double edgeCost(const Matrix6& covariance, double rotation_weight_m2) {
  return covariance.topLeftCorner<3, 3>().trace() + rotation_weight_m2 * covariance.bottomRightCorner<3, 3>().trace();
}

RelationGraph::RelationGraph(std::vector<GraphEdge> edges, double rotation_weight_m2) : rotation_weight_m2_(rotation_weight_m2) {
  edges_.reserve(edges.size());
  for (const auto& e : edges) setEdge(e);
}

int RelationGraph::node(long long map) const {
  if (map >= 0 && map < static_cast<long long>(node_of_dense_map_.size()) && node_of_dense_map_[static_cast<std::size_t>(map)] >= 0) {
    return node_of_dense_map_[static_cast<std::size_t>(map)];
  }
  return node_of_sparse_map_.find(map);
}

int RelationGraph::addNode(long long map) {
  if (const int n = node(map); n >= 0) return n;
  const int n = static_cast<int>(map_of_node_.size());
  map_of_node_.push_back(map);
  adjacent_.emplace_back();
  // Directly indexed while the ids stay within 4 slots per node (plus a start): 16 bytes per node at most.
  const long long dense_limit = 4 * (static_cast<long long>(map_of_node_.size()) + 4096);
  if (map >= 0 && map < dense_limit) {
    if (map >= static_cast<long long>(node_of_dense_map_.size())) {
      node_of_dense_map_.resize(std::max<std::size_t>(static_cast<std::size_t>(map) + 1, 2 * node_of_dense_map_.size()), -1);
    }
    node_of_dense_map_[static_cast<std::size_t>(map)] = n;
  } else {
    node_of_sparse_map_.emplace(map, n);
  }
  return n;
}

void RelationGraph::setEdge(const GraphEdge& e) {
  const int existing = edge_of_pair_.find({std::min(e.from, e.to), std::max(e.from, e.to)});
  if (existing >= 0 && edges_[static_cast<std::size_t>(existing)].key < 0) {  // its storage is reused
    const long long key = edges_[static_cast<std::size_t>(existing)].key;
    stored_[static_cast<std::size_t>(-1 - key)] = e.relation;
    put(e.from, e.to, edgeCost(e.relation.covariance, rotation_weight_m2_), key);
    return;
  }
  stored_.push_back(e.relation);
  put(e.from, e.to, edgeCost(e.relation.covariance, rotation_weight_m2_), -static_cast<long long>(stored_.size()));
}

void RelationGraph::setEdgeByKey(long long from, long long to, double cost, long long key) {
  if (key < 0) throw InvalidArgument("relation graph: an edge's key is >= 0");
  put(from, to, cost, key);
}

void RelationGraph::setEdgesByKey(const std::vector<KeyedEdge>& edges) {
  edges_.reserve(edges_.size() + edges.size());
  edge_of_pair_.reserve(edge_of_pair_.size() + edges.size());
  std::vector<std::pair<int, int>> nodes;  // each edge's two, found once
  nodes.reserve(edges.size());
  std::vector<int> degree;
  for (const KeyedEdge& e : edges) {
    if (e.key < 0) throw InvalidArgument("relation graph: an edge's key is >= 0");
    if (e.from == e.to) throw InvalidArgument("relation graph: an edge links two different maps");
    nodes.emplace_back(addNode(e.from), addNode(e.to));
    degree.resize(adjacent_.size(), 0);
    ++degree[static_cast<std::size_t>(nodes.back().first)];
    ++degree[static_cast<std::size_t>(nodes.back().second)];
  }
  for (std::size_t n = 0; n < degree.size(); ++n) adjacent_[n].reserve(adjacent_[n].size() + degree[n]);
  for (std::size_t i = 0; i < edges.size(); ++i) link(nodes[i].first, nodes[i].second, edges[i].from, edges[i].to, edges[i].cost, edges[i].key);
}

void RelationGraph::put(long long from, long long to, double cost, long long key) {
  if (from == to) throw InvalidArgument("relation graph: an edge links two different maps");
  link(addNode(from), addNode(to), from, to, cost, key);
}

void RelationGraph::link(int a, int b, long long from, long long to, double cost, long long key) {
  const auto [k, added] = edge_of_pair_.emplace({std::min(from, to), std::max(from, to)}, static_cast<int>(edges_.size()));
  if (!added) {  // replaced: both directions' steps carry the new cost and orientation
    const int old_a = node(edges_[static_cast<std::size_t>(k)].from);
    edges_[static_cast<std::size_t>(k)] = {from, to, key};
    for (int n : {a, b})
      for (Step& s : adjacent_[static_cast<std::size_t>(n)])
        if (s.edge == k) {
          s.cost = cost;
          if (old_a != a) s.forward = !s.forward;
        }
    return;
  }
  edges_.push_back({from, to, key});  // k is its index
  adjacent_[static_cast<std::size_t>(a)].push_back({b, k, true, cost});
  adjacent_[static_cast<std::size_t>(b)].push_back({a, k, false, cost});
}

std::optional<Chain> RelationGraph::chain(long long from, long long to,
                                          const std::function<PoseWithCovariance(long long key)>& relation_of,
                                          const std::function<void(std::vector<long long> keys)>& prefetch) const {
  if (from == to) return Chain{{from}, {Pose::Identity(), Matrix6::Zero()}, 0};
  const int source = node(from), target = node(to);
  if (source < 0 || target < 0) return std::nullopt;
  const double inf = std::numeric_limits<double>::infinity();
  std::vector<double> best(adjacent_.size(), inf);
  std::vector<int> via_node(adjacent_.size(), -1), via_step(adjacent_.size(), -1);
  using Item = std::pair<double, int>;
  std::priority_queue<Item, std::vector<Item>, std::greater<Item>> open;
  best[source] = 0;
  open.push({0, source});
  while (!open.empty()) {
    const auto [cost, n] = open.top();
    open.pop();
    if (cost > best[n]) continue;
    if (n == target) break;
    for (std::size_t k = 0; k < adjacent_[n].size(); ++k) {
      const Step& s = adjacent_[n][k];
      const double c = cost + s.cost;
      if (c < best[s.next]) {
        best[s.next] = c;
        via_node[s.next] = n;
        via_step[s.next] = static_cast<int>(k);
        open.push({c, s.next});
      }
    }
  }
  if (best[target] == inf) return std::nullopt;
  std::vector<const Step*> steps;
  for (int n = target; n != source; n = via_node[n]) steps.push_back(&adjacent_[via_node[n]][via_step[n]]);
  if (prefetch) {
    std::vector<long long> keys;
    for (const Step* s : steps)
      if (edges_[static_cast<std::size_t>(s->edge)].key >= 0) keys.push_back(edges_[static_cast<std::size_t>(s->edge)].key);
    if (!keys.empty()) prefetch(std::move(keys));
  }
  Chain chain;
  chain.cost = best[target];
  chain.maps.push_back(from);
  chain.relation = {Pose::Identity(), Matrix6::Zero()};
  for (auto it = steps.rbegin(); it != steps.rend(); ++it) {
    const Edge& e = edges_[static_cast<std::size_t>((*it)->edge)];
    if (e.key >= 0 && !relation_of) throw InvalidArgument("relation graph: an edge set by key needs relation_of");
    const PoseWithCovariance relation = e.key < 0 ? stored_[static_cast<std::size_t>(-1 - e.key)] : relation_of(e.key);
    chain.relation = compose(chain.relation, (*it)->forward ? relation : inverse(relation));
    chain.maps.push_back(map_of_node_[(*it)->next]);
  }
  return chain;
}

std::optional<Chain> chainSearch(const std::vector<GraphEdge>& edges, long long from, long long to, double rotation_weight_m2) {
  return RelationGraph(edges, rotation_weight_m2).chain(from, to);
}

}  // namespace itmnav::atlas
