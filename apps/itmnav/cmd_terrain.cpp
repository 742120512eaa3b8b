// itmnav terrain --preset met --seed N --out DIR [--dem FILE]
#include <fmt/core.h>

#include "commands.h"
#include "itmnav/io/atomic_file.h"
#include "config.h"
#include "itmnav/core/errors.h"
#include "itmnav/io/dem_io.h"
#include "itmnav/sim/world_io.h"

namespace itmnav::cli {

namespace {
/// A world from a DEM; a DEM the world builder refuses (too large, too small) is named.
sim::World demWorld(const std::string& dem_path, std::uint64_t seed, const PipelineConfig& config) {
  const Dem dem = io::readDem(dem_path);
  try {
    return sim::makeDemWorld(dem, seed, config.terrain);
  } catch (const InvalidArgument& e) {
    throw FileError(dem_path, e.what());
  }
}
}  // namespace

void addTerrainCommand(CLI::App& app, const GlobalOptions& global) {
  struct Args {
    std::string preset = "met", out, dem;
    std::uint64_t seed = 1;
  };
  auto args = std::make_shared<Args>();
  auto* cmd = app.add_subcommand("terrain", "Build an emulated world: fine mesh (PLY), 1 m global DEM (GeoTIFF), world.json");
  cmd->add_option("--preset", args->preset, "World preset (met: CSA's Mars emulation terrain, 60 m x 30 m)")
      ->check(CLI::IsMember({"met"}));
  cmd->add_option("--seed", args->seed, "Random seed; the same seed gives the same world bit for bit")->check(seedValue());
  cmd->add_option("--out", args->out, "Output directory")->required();
  cmd->add_option("--dem", args->dem, "Build the world from this DEM (ESRI ASCII, GeoTIFF, PDS) instead of the preset")
      ->check(CLI::ExistingFile);
  cmd->callback([args, &global] {
    if (!args->dem.empty()) refuseOverwritingInputs({{"--out", args->out}}, {args->dem});
    io::requireWritableFolder(args->out, sim::WorldFiles::isWorldFile, "--out");
    const PipelineConfig config = loadConfig(global.config_file);
    const auto start = std::chrono::steady_clock::now();
    const sim::World world = args->dem.empty() ? sim::makeMetWorld(args->seed, config.terrain) : demWorld(args->dem, args->seed, config);
    const double build_ms = elapsedMs(start);
    sim::writeWorld(args->out, world);
    fmt::print("world '{}' seed {}: {:.1f} m x {:.1f} m, {} vertices, {} triangles, {} rocks, global DEM {}x{} @ {} m\n",
               world.preset, world.seed, world.width_m, world.depth_m, world.mesh.vertices.size(),
               world.mesh.triangles.size(), world.rocks.size(), world.global_dem.cols, world.global_dem.rows,
               world.global_dem.cell_x);
    fmt::print("built in {:.0f} ms, written to {}/ in {:.0f} ms\n", build_ms, args->out, elapsedMs(start) - build_ms);
  });
}

}  // namespace itmnav::cli
