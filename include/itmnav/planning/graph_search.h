// Generic best-first search over the cell graph (triangles are nodes, shared edges are graph
// edges): A* with the Euclidean heuristic, or Dijkstra (heuristic zero). Binary heap with lazy
// deletion; edge costs from a CostModel, looked up lazily.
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
  double cost = 0;
  std::size_t nodes_expanded = 0;
};

/// Lowest-cost cell sequence from `start` to `goal`. `cancel` is polled every 256 expansions.
SearchResult searchCells(const terrain::Itm& itm, CostModel& cost, int start, int goal, SearchAlgorithm algorithm,
                         const std::function<bool()>& cancel = {});

/// The same from several start cells, each with an initial cost (>= 0); the path begins at
/// whichever start gives the lowest total.
SearchResult searchCells(const terrain::Itm& itm, CostModel& cost, const std::vector<std::pair<int, double>>& starts, int goal,
                         SearchAlgorithm algorithm, const std::function<bool()>& cancel = {});

/// Cost of the cheapest way from every cell to `goal` (Dijkstra backwards: each edge priced as
/// the move towards the goal); infinity where the goal cannot be reached.
std::vector<double> costToGoal(const terrain::Itm& itm, CostModel& cost, int goal);

}  // namespace itmnav::planning
