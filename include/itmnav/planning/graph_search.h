// Generic best-first search over the cell graph (triangles are nodes, shared edges are graph
// edges): A* with the Euclidean heuristic, or Dijkstra (heuristic zero). Binary heap with lazy
// deletion; edge costs from a CostModel, looked up lazily.
//
// The search runs backwards, from the goal towards the start(s), pricing each edge as the move
// towards the goal. The optimum is the same as forwards; what changes is where the work goes.
// A scan ITM is densest around its own origin, where a rover's plans begin: ~40k of a
// full-resolution sick360 ITM's ~190k cells lie within 2 m of the mast. Forwards, A* expands the
// whole disk around its source whose g + h stays under the optimum, which with costs 1.5-2x the
// distance is all of that dense field; backwards, the dense field is at the search's target,
// where A* only expands a cone opening towards the goal.
#pragma once

#include <functional>
#include <vector>

#include "itmnav/planning/cost_models.h"

namespace itmnav::planning {

enum class SearchAlgorithm { astar, dijkstra };
SearchAlgorithm parseSearchAlgorithm(const std::string& name);

struct SearchResult {
  bool found = false;
  bool cancelled = false;
  std::vector<int> cells;       ///< start ... goal
  double cost = 0;              ///< including the chosen start's initial cost
  std::size_t nodes_expanded = 0;
};

/// Where a path may begin: cells, each with an initial cost (>= 0).
struct SearchStarts {
  std::vector<std::pair<int, double>> cells;
  /// Instead of `cells`: any cell's initial cost (infinity: not a start), asked when the
  /// search reaches the cell. Near a sick360's mast 2 m hold ~130k cells of a full ITM.
  std::function<double(int)> initial_cost;
  /// The A* heuristic is the xy distance to `anchor` plus `offset`, so every start's initial
  /// cost must be at least its centroid's xy distance to the anchor plus the offset.
  /// NaN: the first start's centroid.
  Point anchor = Point::Constant(std::numeric_limits<double>::quiet_NaN());
  double offset = 0;
  /// Use a start only if this says so (when set), asked when the search reaches it and the
  /// start would be the best so far (the blind-spot candidates are hundreds; checking them all
  /// up front cost more than the search).
  std::function<bool(int)> accept;
};

/// Lowest-cost cell sequence from `start` to `goal`. `cancel` is polled every 256 expansions.
SearchResult searchCells(const terrain::Itm& itm, CostModel& cost, int start, int goal, SearchAlgorithm algorithm,
                         const std::function<bool()>& cancel = {});

/// The same from several start cells; the path begins at whichever start gives the lowest total.
SearchResult searchCells(const terrain::Itm& itm, CostModel& cost, const SearchStarts& starts, int goal,
                         SearchAlgorithm algorithm, const std::function<bool()>& cancel = {});

/// Cost of the cheapest way from every cell to `goal` (the same backward search, run to the
/// end); infinity where the goal cannot be reached.
std::vector<double> costToGoal(const terrain::Itm& itm, CostModel& cost, int goal);

/// Cost of the cheapest drive from `start` to every cell; infinity where it cannot go. Differs
/// from costToGoal(start) where the cost is not symmetric (climb and descent limits differ).
std::vector<double> costFromStart(const terrain::Itm& itm, CostModel& cost, int start);

}  // namespace itmnav::planning
