#include "itmnav/atlas/relation_graph.h"

#include <Eigen/Cholesky>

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

std::optional<Chain> chainSearch(const std::vector<GraphEdge>& edges, long long from, long long to, double rotation_weight_m2) {
  struct Step {
    long long next;
    const GraphEdge* edge;
    bool forward;
  };
  std::map<long long, std::vector<Step>> adjacent;
  for (const auto& e : edges) {
    adjacent[e.from].push_back({e.to, &e, true});
    adjacent[e.to].push_back({e.from, &e, false});
  }
  if (from == to) return Chain{{from}, {Pose::Identity(), Matrix6::Zero()}, 0};
  if (!adjacent.count(from) || !adjacent.count(to)) return std::nullopt;
  std::map<long long, double> best;
  std::map<long long, Step> came_from;
  using Item = std::pair<double, long long>;
  std::priority_queue<Item, std::vector<Item>, std::greater<Item>> open;
  best[from] = 0;
  open.push({0, from});
  while (!open.empty()) {
    const auto [cost, map] = open.top();
    open.pop();
    if (cost > best[map]) continue;
    if (map == to) break;
    for (const Step& s : adjacent[map]) {
      const double c = cost + edgeCost(s.edge->relation.covariance, rotation_weight_m2);
      const auto it = best.find(s.next);
      if (it == best.end() || c < it->second) {
        best[s.next] = c;
        came_from[s.next] = {map, s.edge, s.forward};
        open.push({c, s.next});
      }
    }
  }
  if (!best.count(to)) return std::nullopt;
  Chain chain;
  chain.cost = best[to];
  std::vector<Step> steps;
  for (long long m = to; m != from; m = came_from.at(m).next) steps.push_back(came_from.at(m));
  chain.maps.push_back(from);
  chain.relation = {Pose::Identity(), Matrix6::Zero()};
  for (auto it = steps.rbegin(); it != steps.rend(); ++it) {
    const PoseWithCovariance r = it->forward ? it->edge->relation : inverse(it->edge->relation);
    chain.relation = compose(chain.relation, r);
    chain.maps.push_back(it->forward ? it->edge->to : it->edge->from);
  }
  return chain;
}

}  // namespace itmnav::atlas
