// The rover as the planner sees it: footprint, width and the slope and roughness limits of
// paper Eq. 7-10, with defaults for a Pioneer P2-AT-sized skid-steer rover.
#pragma once

namespace itmnav::planning {

struct RoverModel {
  double footprint_radius_m = 0.50;   ///< r: cells with a vertex this close to x_j form the footprint; the
                                      ///< body's half-diagonal (0.40 m) plus 10 cm for tracking and drift
  double width_m = 0.50;              ///< half of it is the clearance kept from untraversable or unseen terrain
  double length_m = 0.63;
  double theta_min_deg = -20;         ///< steepest descent allowed (along-track, negative downhill)
  double theta_max_deg = 20;          ///< steepest climb allowed
  double phi_max_deg = 15;            ///< steepest cross-track tilt allowed
  double delta_max_m = 0.06;          ///< roughness limit: three quarters of the 8 cm ground clearance
  double ka = 2.0;                    ///< Eq. 7 slope penalty: alpha = 1 + ka |theta| / limit
  double slope_max_deg = 35;          ///< `slope` cost: steeper cells are not acceptable (paper §5, Fig. 10)
  double slope_weight = 1.0;          ///< `slope` cost: penalty 1 + w * slope / slope_max
  double hard_cell_slope_deg = 60;    ///< a cell this steep and at least wall_min_area_m2 is a wall (rock face):
  double wall_min_area_m2 = 0.005;    ///< its edges need clearance. Smaller steep cells are range noise at close
                                      ///< range, which the footprint's roughness term judges instead.
  double min_hole_m = 0.15;           ///< holes in the mesh smaller than this across are filter speckle inside
                                      ///< seen terrain, not shadows: their rims need no clearance
  bool exact_footprint = false;       ///< Eq. 2/9 cell by cell (slow) instead of on the footprint grid

  double halfWidth() const { return 0.5 * width_m; }
};

/// Throws InvalidArgument naming the first field out of range ("rover model: key
/// 'theta_max_deg': expected an angle in (0, 90), got 95"). The planner calls it on every
/// context it builds.
void validateRover(const RoverModel& rover);

}  // namespace itmnav::planning
