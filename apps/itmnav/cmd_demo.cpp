// itmnav demo: the emulated Mars terrain, one simulated scan, a summary.
#include <fmt/core.h>

#include <filesystem>

#include "commands.h"
#include "config.h"
#include "itmnav/io/scan_io.h"
#include "itmnav/sim/lidar.h"
#include "itmnav/sim/world_io.h"

namespace itmnav::cli {

void addDemoCommand(CLI::App& app, const GlobalOptions& global) {
  struct Args {
    std::string out = "itmnav-demo";
    std::uint64_t seed = 1;
  };
  auto args = std::make_shared<Args>();
  auto* cmd = app.add_subcommand("demo", "Build the emulated Mars terrain, take a simulated scan, write both, summarize");
  cmd->add_option("--out", args->out, "Output directory");
  cmd->add_option("--seed", args->seed, "World seed");
  cmd->callback([args, &global] {
    namespace fs = std::filesystem;
    const PipelineConfig config = loadConfig(global.config_file);
    auto start = std::chrono::steady_clock::now();
    progress(fmt::format("[1/3] building the Mars emulation terrain (seed {})", args->seed));
    const sim::World world = sim::makeMetWorld(args->seed, config.terrain);
    const std::string world_dir = (fs::path(args->out) / "world").string();
    sim::writeWorld(world_dir, world);
    progress(fmt::format("      {} triangles, {} rocks -> {}/ ({:.1f} s)", world.mesh.triangles.size(),
                         world.rocks.size(), world_dir, elapsedMs(start) / 1000));
    start = std::chrono::steady_clock::now();
    progress("[2/3] simulating a sick360 scan from the start of the traverse");
    const sim::RayCaster caster(world.mesh);
    const sim::LidarOptions lidar = lidarOptions(config, "sick360");
    const Pose pose = sim::sensorPoseAt(caster, 0.1 * world.width_m, 0.5 * world.depth_m, 0.0, lidar.mast_height_m);
    const PolarScan scan = sim::simulateScan(caster, pose, lidar);
    const std::string scan_path = (fs::path(args->out) / "scan_000.pscan").string();
    io::writeScan(scan_path, scan);
    progress(fmt::format("      {} returns -> {} ({:.2f} s)", scan.samples.size(), scan_path, elapsedMs(start) / 1000));
    progress("[3/3] summary");
    fmt::print("world: {:.0f} m x {:.0f} m, {} rocks, global DEM {}x{} @ {:.0f} m ({})\n", world.width_m, world.depth_m,
               world.rocks.size(), world.global_dem.cols, world.global_dem.rows, world.global_dem.cell_x, world_dir);
    fmt::print("scan:  sensor at ({:.1f}, {:.1f}, {:.2f}), {} returns of {} directions ({})\n", pose.translation().x(),
               pose.translation().y(), pose.translation().z(), scan.samples.size(),
               static_cast<long>(scan.rows) * scan.cols, scan_path);
  });
}

}  // namespace itmnav::cli
