#include "itmnav/planning/graph_search.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <queue>

#include "itmnav/core/errors.h"

namespace itmnav::planning {

SearchAlgorithm parseSearchAlgorithm(const std::string& name) {
  if (name == "astar") return SearchAlgorithm::astar;
  if (name == "dijkstra") return SearchAlgorithm::dijkstra;
  throw InvalidArgument("algorithm '" + name + "': expected astar or dijkstra");
}

SearchResult searchCells(const terrain::Itm& itm, CostModel& cost, int start, int goal, SearchAlgorithm algorithm,
                         const std::function<bool()>& cancel) {
  return searchCells(itm, cost, std::vector<std::pair<int, double>>{{start, 0.0}}, goal, algorithm, cancel);
}

SearchResult searchCells(const terrain::Itm& itm, CostModel& cost, const std::vector<std::pair<int, double>>& starts, int goal,
                         SearchAlgorithm algorithm, const std::function<bool()>& cancel) {
  SearchResult r;
  const int n = static_cast<int>(itm.cellCount());
  if (starts.empty() || goal < 0 || goal >= n) throw InvalidArgument("searchCells: no start, or the goal is not a cell");
  for (const auto& [c, g0] : starts)
    if (c < 0 || c >= n || !(g0 >= 0)) throw InvalidArgument("searchCells: a start is not a cell or has a negative cost");
  constexpr double kInf = std::numeric_limits<double>::infinity();
  // Per-search arrays sized to the mesh; a closed cell is never re-expanded (the heuristic is
  // consistent: every edge costs at least the distance between the centroids).
  std::vector<double> g(n, kInf);
  std::vector<int> parent(n, -1);
  std::vector<char> closed(n, 0);
  const Point target = itm.centroid[goal];
  auto h = [&](int c) { return algorithm == SearchAlgorithm::astar ? (itm.centroid[c] - target).norm() : 0.0; };
  using Entry = std::pair<double, int>;  // f, cell
  std::priority_queue<Entry, std::vector<Entry>, std::greater<Entry>> open;
  for (const auto& [c, g0] : starts) {
    if (g0 >= g[c]) continue;
    g[c] = g0;
    open.emplace(g0 + h(c), c);
  }
  while (!open.empty()) {
    const auto [f, c] = open.top();
    open.pop();
    if (closed[c]) continue;
    closed[c] = 1;
    ++r.nodes_expanded;
    if (c == goal) break;
    if (cancel && (r.nodes_expanded & 255) == 0 && cancel()) {
      r.cancelled = true;
      return r;
    }
    for (int k = 0; k < 3; ++k) {
      const int nb = itm.neighbours[c][k];
      if (nb < 0 || closed[nb]) continue;
      const double step = cost.edgeCost(c, nb);
      if (!std::isfinite(step)) continue;
      const double cand = g[c] + step;
      if (cand < g[nb]) {
        g[nb] = cand;
        parent[nb] = c;
        open.emplace(cand + h(nb), nb);
      }
    }
  }
  if (!closed[goal]) return r;
  r.found = true;
  r.cost = g[goal];
  for (int c = goal; c != -1; c = parent[c]) r.cells.push_back(c);
  std::reverse(r.cells.begin(), r.cells.end());
  return r;
}

std::vector<double> costToGoal(const terrain::Itm& itm, CostModel& cost, int goal) {
  const int n = static_cast<int>(itm.cellCount());
  if (goal < 0 || goal >= n) throw InvalidArgument("costToGoal: the goal is not a cell");
  std::vector<double> g(n, std::numeric_limits<double>::infinity());
  std::vector<char> closed(n, 0);
  using Entry = std::pair<double, int>;
  std::priority_queue<Entry, std::vector<Entry>, std::greater<Entry>> open;
  g[goal] = 0;
  open.emplace(0.0, goal);
  while (!open.empty()) {
    const auto [d, c] = open.top();
    open.pop();
    if (closed[c]) continue;
    closed[c] = 1;
    for (int k = 0; k < 3; ++k) {
      const int nb = itm.neighbours[c][k];
      if (nb < 0 || closed[nb]) continue;
      const double step = cost.edgeCost(nb, c);
      if (std::isfinite(step) && d + step < g[nb]) {
        g[nb] = d + step;
        open.emplace(g[nb], nb);
      }
    }
  }
  return g;
}

}  // namespace itmnav::planning
