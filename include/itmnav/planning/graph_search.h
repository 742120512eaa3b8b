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

}  // namespace itmnav::planning
