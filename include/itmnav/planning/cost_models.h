// Edge costs over the cell graph (paper §5). Three models:
//   distance  - Eq. 1 with alpha = beta = gamma = 1
//   slope     - Eq. 1 with a penalty on the slope of cell j itself (the fast one, for global maps)
//   footprint - Eq. 1-10: footprint of radius r around x_j, area-weighted mean normal,
//               cross- and along-track slope, roughness
// Every finite cost is >= the 3D distance between the centroids, so the Euclidean distance to
// the goal is an admissible, consistent A* heuristic.
#pragma once

#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "itmnav/planning/rover.h"
#include "itmnav/terrain/itm.h"

namespace itmnav::planning {

enum class CostKind { distance, slope, footprint };
/// "distance" | "slope" | "footprint"; throws InvalidArgument otherwise.
CostKind parseCostKind(const std::string& name);
const char* costKindName(CostKind kind);

/// What Eq. 2-10 give for a footprint centred on cell j (cached per cell by the footprint model).
struct FootprintTerms {
  Vector mean_normal = Vector::UnitZ();  ///< Eq. 2, unit, area-weighted over the footprint (consistently oriented cells)
  double roughness_m = 0;                ///< Eq. 9: delta, max distance of footprint vertices to the mean plane
  int cells = 0;                         ///< |C|
};

/// Eq. 2 and Eq. 9 for the footprint of `cell`: the cells with a vertex within `radius` of its
/// centroid (found through shared vertices), and the vertices within `radius`.
FootprintTerms computeFootprint(const terrain::Itm& itm, const std::vector<std::vector<int>>& cells_of_vertex,
                                int cell, double radius);

/// Eq. 3-6: cross-track (phi, >= 0) and along-track (theta, positive uphill) slope angles of a
/// move along `travel` on ground of normal `mean_normal`. Radians.
struct TrackAngles {
  double phi = 0, theta = 0;
};
TrackAngles trackAngles(const Vector& mean_normal, const Vector& travel, const Vector& up = Vector::UnitZ());

/// Eq. 7, variant: alpha = 1 + ka * theta / theta_max uphill and 1 + ka * theta / theta_min
/// downhill inside the limits, infinity outside. As printed, alpha = ka * theta / theta_max is
/// 0 on flat ground and negative downhill, which breaks any shortest-path search; this keeps
/// alpha >= 1 (costs positive, heuristic admissible) and still grows with the slope.
double alphaPenalty(double theta, const RoverModel& rover);
/// Eq. 8: 1 within phi_max, else infinity.
double betaPenalty(double phi, const RoverModel& rover);
/// Eq. 10: 1 within delta_max, else infinity.
double gammaPenalty(double roughness_m, const RoverModel& rover);
/// Eq. 1's area term. `paper`: exp(d / (A_i + A_j)) as printed. Its exponent is in 1/m, so it
/// grows without bound as cells shrink: on a 2 cm cell it is e^40, and the search then prefers
/// any detour through big far-range cells to the fine cells near the rover. `shape` (default):
/// exp(d^2 / (A_i + A_j)), dimensionless; 0.385 for two equilateral cells of any size and large
/// for long thin ones, which is what the term is for ("wide cells instead of long thin cells").
/// `none`: 1. Exponents are capped at 50 so a sliver is very expensive but never a wall.
enum class AreaTerm { paper, shape, none };
AreaTerm parseAreaTerm(const std::string& name);
const char* areaTermName(AreaTerm form);
double areaTerm(double distance, double area_i, double area_j, AreaTerm form);

/// Every factor of Eq. 1 for one move from cell i into its neighbour j, as the model computed
/// it: cost = distance * alpha * beta * gamma * area term (the slope model puts its penalty in
/// alpha). Angles in radians. A factor the model does not use is 1; `footprint` says whether
/// theta, phi and roughness were computed. `cleared` is false when the planner's clearance
/// check refused the edge (cost infinity whatever the factors).
struct EdgeTerms {
  double distance_m = 0;
  double theta = 0, phi = 0, roughness_m = 0;  ///< Eq. 3-6 and 9 on the footprint of j
  int footprint_cells = 0;
  double alpha = 1, beta = 1, gamma = 1, area_term = 1;
  double cost = 0;
  bool footprint = false;
  bool cleared = true;
};

class CostModel {
 public:
  virtual ~CostModel() = default;
  /// Cost of moving from cell i to its neighbour j; +infinity when not traversable.
  virtual double edgeCost(int i, int j) = 0;
  /// The factors behind edgeCost(i, j): the same numbers, `cost` equal to it bit for bit.
  virtual EdgeTerms edgeTerms(int i, int j) = 0;
  /// Whether the rover may stand on the cell at all (some heading is within the limits).
  virtual bool cellTraversable(int cell) = 0;
  /// Cells whose footprint terms were computed so far (0 for models without a footprint).
  virtual std::size_t footprintsComputed() const { return 0; }
  /// Eq. 2 and 9 for the footprint centred on `cell` (cached as edgeCost's); nullopt for
  /// models without a footprint.
  virtual std::optional<FootprintTerms> footprintTerms(int /*cell*/) { return std::nullopt; }
};

std::unique_ptr<CostModel> makeCostModel(CostKind kind, const terrain::Itm& itm, const RoverModel& rover,
                                         AreaTerm area_term = AreaTerm::shape);

}  // namespace itmnav::planning
