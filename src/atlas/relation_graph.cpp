#include "itmnav/atlas/relation_graph.h"

#include <Eigen/Cholesky>

#include <algorithm>
#include <functional>
#include <limits>
#include <map>
#include <queue>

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

double edgeCost(const Matrix6& covariance, double rotation_weight_m2) {
  return covariance.topLeftCorner<3, 3>().trace() + rotation_weight_m2 * covariance.bottomRightCorner<3, 3>().trace();
}

RelationGraph::RelationGraph(std::vector<GraphEdge> edges, double rotation_weight_m2) : edges_(std::move(edges)) {
  for (const auto& e : edges_) {
    node_of_map_.emplace_back(e.from, 0);
    node_of_map_.emplace_back(e.to, 0);
  }
  std::sort(node_of_map_.begin(), node_of_map_.end());
  node_of_map_.erase(std::unique(node_of_map_.begin(), node_of_map_.end(),
                                 [](const auto& x, const auto& y) { return x.first == y.first; }),
                     node_of_map_.end());
  map_of_node_.resize(node_of_map_.size());
  for (std::size_t i = 0; i < node_of_map_.size(); ++i) {
    node_of_map_[i].second = static_cast<int>(i);
    map_of_node_[i] = node_of_map_[i].first;
  }
  adjacent_.resize(node_of_map_.size());
  for (std::size_t k = 0; k < edges_.size(); ++k) {
    const int a = node(edges_[k].from), b = node(edges_[k].to);
    const double c = edgeCost(edges_[k].relation.covariance, rotation_weight_m2);
    adjacent_[a].push_back({b, static_cast<int>(k), true, c});
    adjacent_[b].push_back({a, static_cast<int>(k), false, c});
  }
}

int RelationGraph::node(long long map) const {
  const auto it = std::lower_bound(node_of_map_.begin(), node_of_map_.end(), std::pair<long long, int>(map, -1));
  return it != node_of_map_.end() && it->first == map ? it->second : -1;
}

std::optional<Chain> RelationGraph::chain(long long from, long long to) const {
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
  Chain chain;
  chain.cost = best[target];
  chain.maps.push_back(from);
  chain.relation = {Pose::Identity(), Matrix6::Zero()};
  for (auto it = steps.rbegin(); it != steps.rend(); ++it) {
    const GraphEdge& e = edges_[(*it)->edge];
    chain.relation = compose(chain.relation, (*it)->forward ? e.relation : inverse(e.relation));
    chain.maps.push_back(map_of_node_[(*it)->next]);
  }
  return chain;
}

std::optional<Chain> chainSearch(const std::vector<GraphEdge>& edges, long long from, long long to, double rotation_weight_m2) {
  return RelationGraph(edges, rotation_weight_m2).chain(from, to);
}

}  // namespace itmnav::atlas
