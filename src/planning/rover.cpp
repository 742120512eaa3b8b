#include "itmnav/planning/rover.h"

#include <fmt/core.h>

#include <cmath>

#include "itmnav/core/errors.h"

namespace itmnav::planning {

void validateRover(const RoverModel& r) {
  auto need = [](bool ok, const char* key, double value, const char* expected) {
    if (!ok) throw InvalidArgument(fmt::format("rover model: key '{}': expected {}, got {}", key, expected, value));
  };
  need(r.footprint_radius_m > 0, "footprint_radius_m", r.footprint_radius_m, "a positive radius");
  need(r.width_m > 0, "width_m", r.width_m, "a positive width");
  need(r.length_m > 0, "length_m", r.length_m, "a positive length");
  need(r.theta_max_deg > 0 && r.theta_max_deg < 90, "theta_max_deg", r.theta_max_deg, "an angle in (0, 90)");
  need(r.theta_min_deg < 0 && r.theta_min_deg > -90, "theta_min_deg", r.theta_min_deg, "an angle in (-90, 0)");
  need(r.phi_max_deg > 0 && r.phi_max_deg < 90, "phi_max_deg", r.phi_max_deg, "an angle in (0, 90)");
  need(r.delta_max_m > 0, "delta_max_m", r.delta_max_m, "a positive height");
  need(r.ka >= 0, "ka", r.ka, "a non-negative factor");
  need(r.slope_max_deg > 0 && r.slope_max_deg <= 90, "slope_max_deg", r.slope_max_deg, "an angle in (0, 90]");
  need(r.slope_weight >= 0, "slope_weight", r.slope_weight, "a non-negative factor");
  need(r.hard_cell_slope_deg > 0 && r.hard_cell_slope_deg <= 90, "hard_cell_slope_deg", r.hard_cell_slope_deg, "an angle in (0, 90]");
  need(r.wall_min_area_m2 >= 0, "wall_min_area_m2", r.wall_min_area_m2, "a non-negative area");
  need(r.min_hole_m >= 0, "min_hole_m", r.min_hole_m, "a non-negative length");
}

}  // namespace itmnav::planning
