#include "itmnav/planning/graph_search.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <queue>

#include "itmnav/core/errors.h"
#include "itmnav/core/planar.h"

namespace itmnav::planning {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

struct Backward {
  std::vector<double> g;  ///< cost from the cell to the goal (from the root to the cell: Moves::away_from_root)
  std::vector<int> next;  ///< the next cell towards the goal
  SearchResult result;
};

/// Which way the rover drives over the edges the search relaxes: towards the search's root
/// (the goal: plans and cost-to-goal) or away from it (reach from a start).
enum class Moves { towards_root, away_from_root };

/// Dijkstra / A* from the goal. Starts are entries into a virtual source: reaching start s
/// offers the total g(s) + initial(s); the search ends when nothing left in the queue can beat
/// the best offer (with starts), or when the queue is empty (without).
Backward searchBackward(const terrain::Itm& itm, CostModel& cost, const SearchStarts* starts, int goal, SearchAlgorithm algorithm,
                        const std::function<bool()>& cancel, Moves moves = Moves::towards_root) {
  const int n = static_cast<int>(itm.cellCount());
  if (goal < 0 || goal >= n) throw InvalidArgument("searchCells: the goal is not a cell");
  Backward b;
  b.g.assign(n, kInf);
  b.next.assign(n, -1);
  std::vector<double> initial;  // a start's initial cost, or infinity
  Point anchor = Point::Zero();
  double offset = 0;
  if (starts) {
    if (starts->cells.empty() && !starts->initial_cost) throw InvalidArgument("searchCells: no start");
    if (!starts->initial_cost) {
      initial.assign(n, kInf);
      for (const auto& [c, g0] : starts->cells) {
        if (c < 0 || c >= n || !(g0 >= 0)) throw InvalidArgument("searchCells: a start is not a cell or has a negative cost");
        initial[c] = std::min(initial[c], g0);
      }
    }
    if (std::isnan(starts->anchor.x()) && starts->cells.empty()) throw InvalidArgument("searchCells: starts without an anchor");
    anchor = std::isnan(starts->anchor.x()) ? itm.centroid[starts->cells.front().first] : starts->anchor;
    offset = starts->offset;
  }
  auto initialCost = [&](int c) { return starts->initial_cost ? starts->initial_cost(c) : initial[c]; };
  const bool astar = starts && algorithm == SearchAlgorithm::astar;
  // Admissible and consistent: every edge costs at least the distance between the centroids,
  // and every start's initial cost is at least its centroid's xy distance to the anchor plus
  // the offset.
  auto h = [&](int c) {
    return astar ? xyDistance(itm.centroid[c], anchor) + offset : 0.0;
  };
  std::vector<char> closed(n, 0);
  using Entry = std::pair<double, int>;  // f, cell
  std::priority_queue<Entry, std::vector<Entry>, std::greater<Entry>> open;
  b.g[goal] = 0;
  open.emplace(h(goal), goal);
  SearchResult& r = b.result;
  double best = kInf;
  int best_start = -1;
  while (!open.empty()) {
    const auto [f, c] = open.top();
    if (f >= best) break;  // the virtual source's entry would come first
    open.pop();
    if (closed[c]) continue;
    closed[c] = 1;
    ++r.nodes_expanded;
    if (starts) {
      const double g0 = initialCost(c);
      if (b.g[c] + g0 < best && (!starts->accept || starts->accept(c))) {
        best = b.g[c] + g0;
        best_start = c;
      }
    }
    if (cancel && (r.nodes_expanded & 255) == 0 && cancel()) {
      r.cancelled = true;
      return b;
    }
    for (int k = 0; k < 3; ++k) {
      const int nb = itm.neighbours[c][k];
      if (nb < 0 || closed[nb]) continue;
      // The move nb -> c towards the goal; or c -> nb, away from the root, for reach.
      const double step = moves == Moves::towards_root ? cost.edgeCost(nb, c) : cost.edgeCost(c, nb);
      if (!std::isfinite(step)) continue;
      const double cand = b.g[c] + step;
      if (cand < b.g[nb]) {
        b.g[nb] = cand;
        b.next[nb] = c;
        open.emplace(cand + h(nb), nb);
      }
    }
  }
  if (best_start < 0) return b;
  r.found = true;
  r.cost = best;
  for (int c = best_start; c != -1; c = b.next[c]) r.cells.push_back(c);
  return b;
}

}  // namespace

SearchAlgorithm parseSearchAlgorithm(const std::string& name) {
  if (name == "astar") return SearchAlgorithm::astar;
  if (name == "dijkstra") return SearchAlgorithm::dijkstra;
  throw InvalidArgument("algorithm '" + name + "': expected astar or dijkstra");
}

SearchResult searchCells(const terrain::Itm& itm, CostModel& cost, int start, int goal, SearchAlgorithm algorithm,
                         const std::function<bool()>& cancel) {
  SearchStarts starts;
  starts.cells = {{start, 0.0}};
  return searchCells(itm, cost, starts, goal, algorithm, cancel);
}

SearchResult searchCells(const terrain::Itm& itm, CostModel& cost, const SearchStarts& starts, int goal,
                         SearchAlgorithm algorithm, const std::function<bool()>& cancel) {
  return searchBackward(itm, cost, &starts, goal, algorithm, cancel).result;
}

std::vector<double> costToGoal(const terrain::Itm& itm, CostModel& cost, int goal) {
  return searchBackward(itm, cost, nullptr, goal, SearchAlgorithm::dijkstra, {}).g;
}

std::vector<double> costFromStart(const terrain::Itm& itm, CostModel& cost, int start) {
  return searchBackward(itm, cost, nullptr, start, SearchAlgorithm::dijkstra, {}, Moves::away_from_root).g;
}

}  // namespace itmnav::planning
