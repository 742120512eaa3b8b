// Emulated worlds for simulation: CSA's Mars emulation terrain (MET) preset, or a real DEM
// upsampled with fractal detail, both strewn with sharp-edged rocks.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "itmnav/core/dem.h"
#include "itmnav/core/types.h"

namespace itmnav::sim {

struct TerrainOptions {
  double width_m = 60.0;          ///< x extent of the MET preset
  double depth_m = 30.0;          ///< y extent of the MET preset
  double cell_m = 0.05;           ///< fine mesh spacing (the detail of the world mesh)
  double max_fine_vertices = 2.5e6;  ///< DEM worlds: cell_m grows so the mesh stays this small
  double global_dem_cell_m = 1.0; ///< resolution of the global map (paper: 1 m)
  double hill_height_m = 2.5;
  double hill_radius_m = 6.0;     ///< Gaussian sigma of the hill
  double canyon_depth_m = 1.5;
  double canyon_width_m = 3.0;    ///< floor width
  double rock_density_scale = 1.0;  ///< multiplies every rock-field density
  double rock_min_m = 0.05;       ///< smallest rock diameter
  double rock_max_m = 0.60;       ///< largest rock diameter
  double micro_relief_m = 0.012;  ///< amplitude of sandy ripples and grain-scale noise
  double dem_detail_m = 0.05;     ///< DEM worlds: amplitude of the added fractal detail
  double max_area_m2 = 250000;    ///< larger worlds are refused (a 15 KB DEM of 30 m cells spans 2 km^2)
  double max_rocks = 200000;      ///< a world that would hold more rocks is refused
};

/// A rock as the safety monitors see it: footprint centre, radius, top height above ground.
struct Rock {
  Point center;           ///< on the ground surface
  double radius = 0;      ///< horizontal radius of the bounding circle, metres
  double height = 0;      ///< top above the ground at the centre, metres
};

struct RockField {
  double x = 0, y = 0, radius = 0;
  double density = 0;  ///< rocks per square metre
};

/// A simulated world. The frame is local: x east, y north, z up, (0, 0) at the south-west corner.
struct World {
  std::string preset;          ///< "met" or "dem"
  std::uint64_t seed = 0;
  double width_m = 0, depth_m = 0;
  TriangleMesh mesh;           ///< the true surface: ground and rocks
  Dem global_dem;              ///< the coarse global map (cell global_dem_cell_m)
  std::vector<Rock> rocks;
  nlohmann::json features;     ///< hill, canyon, rock fields, source DEM: what the world contains
};

/// The MET-like preset: plains, a hill, a canyon, rock fields of varying density, sandy
/// micro-relief. Bit-for-bit deterministic per seed.
World makeMetWorld(std::uint64_t seed, const TerrainOptions& options = {});

/// A world from a real DEM: bicubic upsampling plus fractal detail, rocks and micro-relief.
/// Missing DEM cells stay holes in the mesh. x/y are shifted so the DEM's lower-left corner
/// is (0, 0); the shift is kept in `features["source_origin"]`.
World makeDemWorld(const Dem& dem, std::uint64_t seed, const TerrainOptions& options = {});

}  // namespace itmnav::sim
