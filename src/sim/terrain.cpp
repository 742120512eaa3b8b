#include "itmnav/sim/terrain.h"

#include <algorithm>
#include <cmath>
#include <functional>
#include <limits>

#include "itmnav/core/errors.h"
#include "itmnav/sim/random.h"
#include "itmnav/spatial/ray_caster.h"

namespace itmnav::sim {
namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

using HeightFunction = std::function<double(double x, double y)>;

double smoothstep(double e0, double e1, double x) {
  const double t = std::clamp((x - e0) / (e1 - e0), 0.0, 1.0);
  return t * t * (3 - 2 * t);
}

/// Sand: wind ripples (a few cm wavelength variation) plus grain-scale noise.
double microRelief(double x, double y, double amplitude, std::uint64_t seed) {
  const double warp = 0.6 * fractalNoise(x, y, 4.0, 2, 0.5, hashCombine(seed, 11));
  const double ripple = std::sin(2 * M_PI * (0.8 * x + 0.35 * y) / 0.35 + warp * 4.0);
  const double grains = fractalNoise(x, y, 0.6, 3, 0.5, hashCombine(seed, 12));
  return amplitude * (0.45 * ripple + 0.55 * grains);
}

/// Vertex heights of the fine grid; NaN where the source has no data.
struct FineGrid {
  int nx = 0, ny = 0;  // vertices per row / column
  double cell = 0;
  std::vector<double> z;
  double at(int i, int j) const { return z[static_cast<std::size_t>(j) * nx + i]; }
};

FineGrid sampleGrid(double width, double depth, double cell, const HeightFunction& height) {
  FineGrid g;
  g.cell = cell;
  g.nx = static_cast<int>(std::round(width / cell)) + 1;
  g.ny = static_cast<int>(std::round(depth / cell)) + 1;
  g.z.resize(static_cast<std::size_t>(g.nx) * g.ny);
  for (int j = 0; j < g.ny; ++j) {
    for (int i = 0; i < g.nx; ++i) g.z[static_cast<std::size_t>(j) * g.nx + i] = height(i * cell, j * cell);
  }
  return g;
}

void appendGroundMesh(const FineGrid& g, TriangleMesh& mesh) {
  std::vector<int> index(g.z.size(), -1);
  for (int j = 0; j < g.ny; ++j) {
    for (int i = 0; i < g.nx; ++i) {
      const double z = g.at(i, j);
      if (std::isnan(z)) continue;
      index[static_cast<std::size_t>(j) * g.nx + i] = static_cast<int>(mesh.vertices.size());
      mesh.vertices.emplace_back(i * g.cell, j * g.cell, z);
    }
  }
  auto id = [&](int i, int j) { return index[static_cast<std::size_t>(j) * g.nx + i]; };
  for (int j = 0; j + 1 < g.ny; ++j) {
    for (int i = 0; i + 1 < g.nx; ++i) {
      const int a = id(i, j), b = id(i + 1, j), c = id(i + 1, j + 1), d = id(i, j + 1);
      // Alternate the diagonal so the grid has no preferred direction.
      if ((i + j) % 2 == 0) {
        if (a >= 0 && b >= 0 && c >= 0) mesh.triangles.emplace_back(a, b, c);
        if (a >= 0 && c >= 0 && d >= 0) mesh.triangles.emplace_back(a, c, d);
      } else {
        if (a >= 0 && b >= 0 && d >= 0) mesh.triangles.emplace_back(a, b, d);
        if (b >= 0 && c >= 0 && d >= 0) mesh.triangles.emplace_back(b, c, d);
      }
    }
  }
}

/// A sharp-edged rock: an icosahedron with its vertices pushed in and out, flattened
/// underneath and sunk into the ground so its base is hidden.
void appendRock(const Rock& rock, Rng& rng, TriangleMesh& mesh) {
  static const double p = (1 + std::sqrt(5.0)) / 2;
  static const double base[12][3] = {{-1, p, 0}, {1, p, 0}, {-1, -p, 0}, {1, -p, 0}, {0, -1, p}, {0, 1, p},
                                     {0, -1, -p}, {0, 1, -p}, {p, 0, -1}, {p, 0, 1}, {-p, 0, -1}, {-p, 0, 1}};
  static const int faces[20][3] = {{0, 11, 5}, {0, 5, 1},  {0, 1, 7},   {0, 7, 10}, {0, 10, 11},
                                   {1, 5, 9},  {5, 11, 4}, {11, 10, 2}, {10, 7, 6}, {7, 1, 8},
                                   {3, 9, 4},  {3, 4, 2},  {3, 2, 6},   {3, 6, 8},  {3, 8, 9},
                                   {4, 9, 5},  {2, 4, 11}, {6, 2, 10},  {8, 6, 7},  {9, 8, 1}};
  const double yaw = rng.uniform(0, 2 * M_PI);
  const double tilt = rng.uniform(-0.3, 0.3);
  const double aspect = rng.uniform(0.6, 1.0);
  const double sink = 0.25 * rock.height;
  const double half_height = 0.5 * (rock.height + sink);
  const Eigen::Matrix3d rot = (Eigen::AngleAxisd(yaw, Vector::UnitZ()) * Eigen::AngleAxisd(tilt, Vector::UnitX())).toRotationMatrix();
  const Point centre = rock.center + Vector(0, 0, half_height - sink);
  const int first = static_cast<int>(mesh.vertices.size());
  for (const auto& b : base) {
    Vector v = Vector(b[0], b[1], b[2]).normalized() * rng.uniform(0.72, 1.12);
    v = Vector(v.x() * rock.radius, v.y() * rock.radius * aspect, std::max(v.z(), -0.6) * half_height);
    mesh.vertices.push_back(centre + rot * v);
  }
  for (const auto& f : faces) mesh.triangles.emplace_back(first + f[0], first + f[1], first + f[2]);
}

/// Rock diameters follow a power law between min and max: many pebbles, a few boulders.
double rockDiameter(Rng& rng, const TerrainOptions& o) {
  return o.rock_min_m * std::pow(o.rock_max_m / o.rock_min_m, std::pow(rng.uniform(), 2.2));
}

std::vector<Rock> scatterRocks(const std::vector<RockField>& fields, double background_density, double width,
                               double depth, const HeightFunction& ground, const TerrainOptions& o, Rng& rng) {
  std::vector<Rock> rocks;
  auto place = [&](double x, double y) {
    if (x < 0.5 || y < 0.5 || x > width - 0.5 || y > depth - 0.5) return;
    const double z = ground(x, y);
    if (std::isnan(z)) return;
    Rock r;
    r.radius = 0.5 * rockDiameter(rng, o);
    r.height = 2 * r.radius * rng.uniform(0.45, 0.85);
    r.center = Point(x, y, z);
    rocks.push_back(r);
  };
  const double scale = o.rock_density_scale;
  double expected = background_density * scale * width * depth;
  for (const auto& f : fields) expected += f.density * scale * M_PI * f.radius * f.radius;
  if (expected > o.max_rocks) {
    throw InvalidArgument("the world would hold " + std::to_string(static_cast<long long>(expected)) +
                          " rocks, more than terrain.max_rocks (" + std::to_string(static_cast<long long>(o.max_rocks)) +
                          "): lower terrain.rock_density_scale or raise the cap");
  }
  const int background = static_cast<int>(std::round(background_density * scale * width * depth));
  for (int k = 0; k < background; ++k) place(rng.uniform(0, width), rng.uniform(0, depth));
  for (const auto& f : fields) {
    const int n = static_cast<int>(std::round(f.density * scale * M_PI * f.radius * f.radius));
    for (int k = 0; k < n; ++k) {
      // Denser towards the middle of the field.
      const double r = f.radius * std::sqrt(rng.uniform()) * rng.uniform(0.7, 1.0);
      const double a = rng.uniform(0, 2 * M_PI);
      place(f.x + r * std::cos(a), f.y + r * std::sin(a));
    }
  }
  return rocks;
}

/// The global map: each cell the mean of the true surface (rocks included) sampled from above.
Dem rasterizeGlobalDem(const TriangleMesh& mesh, double width, double depth, double cell) {
  const spatial::RayCaster caster(mesh);
  Dem dem;
  dem.cols = std::max(1, static_cast<int>(std::floor(width / cell + 1e-9)));
  dem.rows = std::max(1, static_cast<int>(std::floor(depth / cell + 1e-9)));
  dem.cell_x = dem.cell_y = cell;
  dem.origin_x = 0;
  dem.origin_y = dem.rows * cell;
  dem.z.assign(static_cast<std::size_t>(dem.cols) * dem.rows, kNaN);
  constexpr int kSub = 4;
  for (int r = 0; r < dem.rows; ++r) {
    for (int c = 0; c < dem.cols; ++c) {
      double sum = 0;
      int n = 0;
      for (int a = 0; a < kSub; ++a) {
        for (int b = 0; b < kSub; ++b) {
          const double x = dem.origin_x + (c + (a + 0.5) / kSub) * cell;
          const double y = dem.origin_y - (r + (b + 0.5) / kSub) * cell;
          if (const auto h = caster.heightAt(x, y)) {
            sum += *h;
            ++n;
          }
        }
      }
      if (n >= kSub * kSub / 2) dem.at(r, c) = sum / n;
    }
  }
  return dem;
}

nlohmann::json rocksJson(const std::vector<Rock>& rocks) {
  nlohmann::json out = nlohmann::json::array();
  for (const auto& r : rocks) out.push_back({r.center.x(), r.center.y(), r.center.z(), r.radius, r.height});
  return out;
}

nlohmann::json fieldsJson(const std::vector<RockField>& fields) {
  nlohmann::json out = nlohmann::json::array();
  for (const auto& f : fields) out.push_back({{"x", f.x}, {"y", f.y}, {"radius", f.radius}, {"density", f.density}});
  return out;
}

void finishWorld(World& w, const FineGrid& grid, const std::vector<RockField>& fields, double background_density,
                 const HeightFunction& ground, const TerrainOptions& o, Rng& rng) {
  appendGroundMesh(grid, w.mesh);
  w.rocks = scatterRocks(fields, background_density, w.width_m, w.depth_m, ground, o, rng);
  for (const auto& r : w.rocks) appendRock(r, rng, w.mesh);
  w.global_dem = rasterizeGlobalDem(w.mesh, w.width_m, w.depth_m, o.global_dem_cell_m);
  w.features["rock_fields"] = fieldsJson(fields);
  w.features["background_rock_density"] = background_density;
  w.features["rocks_columns"] = {"x", "y", "z", "radius", "height"};
  w.features["rocks"] = rocksJson(w.rocks);
  w.features["cell_m"] = grid.cell;
}

void validate(const TerrainOptions& o) {
  if (!(o.cell_m > 0.005 && o.cell_m <= 1.0)) throw InvalidArgument("terrain.cell_m must be in (0.005, 1] m, got " + std::to_string(o.cell_m));
  if (!(o.global_dem_cell_m >= o.cell_m)) throw InvalidArgument("terrain.global_dem_cell_m must be >= cell_m");
  if (!(o.rock_min_m > 0 && o.rock_max_m >= o.rock_min_m)) throw InvalidArgument("terrain.rock_min_m/rock_max_m must satisfy 0 < min <= max");
  if (!(o.rock_density_scale >= 0)) throw InvalidArgument("terrain.rock_density_scale must be >= 0");
  if (!(o.max_area_m2 > 0) || !(o.max_rocks >= 0)) throw InvalidArgument("terrain.max_area_m2 must be > 0 and terrain.max_rocks >= 0");
  if (!(o.max_fine_vertices >= 1000 && o.max_fine_vertices <= 1e8)) throw InvalidArgument("terrain.max_fine_vertices must be in [1000, 1e8]");
  if (!(o.width_m > 0 && o.depth_m > 0 && o.width_m * o.depth_m <= o.max_area_m2)) {
    throw InvalidArgument("terrain.width_m x depth_m must be positive and at most terrain.max_area_m2");
  }
}

}  // namespace

World makeMetWorld(std::uint64_t seed, const TerrainOptions& o) {
  validate(o);
  if (!(o.width_m >= 10 && o.depth_m >= 10)) throw InvalidArgument("terrain.width_m and depth_m must be >= 10 m");
  if (o.width_m * o.depth_m / (o.cell_m * o.cell_m) > o.max_fine_vertices) {
    throw InvalidArgument("terrain: a " + std::to_string(o.width_m) + " m x " + std::to_string(o.depth_m) + " m world at cell_m " +
                          std::to_string(o.cell_m) + " needs more than terrain.max_fine_vertices vertices: raise cell_m");
  }
  Rng rng(hashCombine(seed, 0x4D4554));
  World w;
  w.preset = "met";
  w.seed = seed;
  w.width_m = o.width_m;
  w.depth_m = o.depth_m;
  const double W = o.width_m, D = o.depth_m;
  // Layout in fractions of the extent, jittered per seed.
  const double hx = W * rng.uniform(0.70, 0.80), hy = D * rng.uniform(0.45, 0.60);
  const double cy = D * rng.uniform(0.75, 0.85), cx0 = W * 0.08, cx1 = W * rng.uniform(0.55, 0.62);
  const double c_phase = rng.uniform(0, 2 * M_PI);
  const std::uint64_t noise_seed = hashCombine(seed, 7);
  const double sigma = o.hill_radius_m;

  auto canyonCentre = [&](double x) { return cy + 0.08 * D * std::sin(2 * M_PI * x / (0.45 * W) + c_phase); };
  auto ground = [&, noise_seed](double x, double y) {
    double z = 0.25 * fractalNoise(x, y, 14.0, 3, 0.45, noise_seed);  // plains: gentle undulation
    z += o.hill_height_m * std::exp(-((x - hx) * (x - hx) + (y - hy) * (y - hy)) / (2 * sigma * sigma));
    // Canyon: a flat floor, steep walls, tapering out at both ends so it can be entered.
    const double along = smoothstep(cx0, cx0 + 4.0, x) * (1 - smoothstep(cx1 - 4.0, cx1, x));
    const double across = std::abs(y - canyonCentre(x));
    const double half = 0.5 * o.canyon_width_m;
    const double wall = 1 - smoothstep(half, half + 0.9, across);
    z -= o.canyon_depth_m * along * wall;
    return z + microRelief(x, y, o.micro_relief_m, noise_seed);
  };
  const FineGrid grid = sampleGrid(W, D, o.cell_m, ground);
  const std::vector<RockField> fields = {
      {W * rng.uniform(0.18, 0.28), D * rng.uniform(0.25, 0.40), 0.10 * W, 0.60},  // dense
      {W * rng.uniform(0.42, 0.52), D * rng.uniform(0.30, 0.50), 0.09 * W, 0.25},  // medium
      {W * rng.uniform(0.85, 0.92), D * rng.uniform(0.15, 0.30), 0.08 * W, 0.10},  // sparse
  };
  w.features["hill"] = {{"x", hx}, {"y", hy}, {"height", o.hill_height_m}, {"sigma", sigma}};
  w.features["canyon"] = {{"x_start", cx0}, {"x_end", cx1}, {"y_centre", cy}, {"depth", o.canyon_depth_m},
                          {"floor_width", o.canyon_width_m}};
  finishWorld(w, grid, fields, 0.02, ground, o, rng);
  return w;
}

World makeDemWorld(const Dem& dem, std::uint64_t seed, const TerrainOptions& o) {
  validate(o);
  if (dem.cols < 2 || dem.rows < 2) throw InvalidArgument("DEM world: the DEM needs at least 2x2 cells");
  Rng rng(hashCombine(seed, 0x44454D));
  World w;
  w.preset = "dem";
  w.seed = seed;
  w.width_m = dem.width();
  w.depth_m = dem.height();
  const double area = w.width_m * w.depth_m;
  if (!(area <= o.max_area_m2)) {
    throw InvalidArgument("DEM world: the DEM spans " + std::to_string(static_cast<long long>(w.width_m)) + " m x " +
                          std::to_string(static_cast<long long>(w.depth_m)) + " m = " + std::to_string(static_cast<long long>(area)) +
                          " m^2, more than terrain.max_area_m2 (" + std::to_string(static_cast<long long>(o.max_area_m2)) +
                          " m^2): crop it (gdal_translate -srcwin) or raise the cap in the config");
  }
  const double cell = std::max(o.cell_m, std::sqrt(area / o.max_fine_vertices));
  const std::uint64_t noise_seed = hashCombine(seed, 9);
  // Bicubic (Catmull-Rom) interpolation of the DEM in the local frame (lower-left at 0, 0).
  auto sample = [&](int r, int c) {
    return dem.at(std::clamp(r, 0, dem.rows - 1), std::clamp(c, 0, dem.cols - 1));
  };
  auto cubic = [](double p0, double p1, double p2, double p3, double t) {
    return p1 + 0.5 * t * (p2 - p0 + t * (2 * p0 - 5 * p1 + 4 * p2 - p3 + t * (3 * (p1 - p2) + p3 - p0)));
  };
  auto base = [&](double x, double y) {
    const double fc = x / dem.cell_x - 0.5, fr = (w.depth_m - y) / dem.cell_y - 0.5;
    const int c = static_cast<int>(std::floor(fc)), r = static_cast<int>(std::floor(fr));
    const double tc = fc - c, tr = fr - r;
    double rows[4];
    for (int k = 0; k < 4; ++k) {
      rows[k] = cubic(sample(r - 1 + k, c - 1), sample(r - 1 + k, c), sample(r - 1 + k, c + 1), sample(r - 1 + k, c + 2), tc);
    }
    return cubic(rows[0], rows[1], rows[2], rows[3], tr);
  };
  auto ground = [&, noise_seed](double x, double y) {
    const double z = base(x, y);
    if (std::isnan(z)) return kNaN;
    return z + o.dem_detail_m * fractalNoise(x, y, 2.0, 4, 0.55, noise_seed) +
           microRelief(x, y, o.micro_relief_m, noise_seed);
  };
  const FineGrid grid = sampleGrid(w.width_m, w.depth_m, cell, ground);
  std::vector<RockField> fields;
  const int n_fields = 1 + static_cast<int>(area / 1500.0);
  for (int k = 0; k < n_fields; ++k) {
    fields.push_back({rng.uniform(0, w.width_m), rng.uniform(0, w.depth_m),
                      rng.uniform(0.05, 0.12) * std::min(w.width_m, w.depth_m) + 2.0, rng.uniform(0.1, 0.5)});
  }
  w.features["source_origin"] = {dem.origin_x, dem.origin_y - dem.height()};
  w.features["source_cell"] = {dem.cell_x, dem.cell_y};
  w.features["source_size"] = {dem.cols, dem.rows};
  finishWorld(w, grid, fields, 0.02, ground, o, rng);
  return w;
}

}  // namespace itmnav::sim
