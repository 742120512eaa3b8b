// itmnav scan --world DIR --sensor sick360|ilris3d --at X,Y[,YAW] --out FILE
#include <fmt/core.h>

#include <cmath>

#include "commands.h"
#include "itmnav/io/atomic_file.h"
#include "config.h"
#include "itmnav/io/ply.h"
#include "itmnav/io/scan_io.h"
#include "itmnav/sim/lidar.h"
#include "itmnav/sim/world_io.h"

namespace itmnav::cli {

void addScanCommand(CLI::App& app, const GlobalOptions& global) {
  struct Args {
    std::string world, sensor = "sick360", at, out;
    std::optional<double> mast_height;
    std::optional<std::uint64_t> seed;
  };
  auto args = std::make_shared<Args>();
  auto* cmd = app.add_subcommand("scan", "Simulate a LIDAR scan of a world (Embree ray casting)");
  cmd->add_option("--world", args->world, "World directory made by 'itmnav terrain'")->required();
  cmd->add_option("--sensor", args->sensor, "Sensor model")->check(CLI::IsMember({"sick360", "ilris3d"}));
  cmd->add_option("--at", args->at, "Sensor position X,Y in the world frame (m) and optional heading YAW (degrees, CCW from +x)")
      ->required();
  cmd->add_option("--out", args->out, "Output scan: .csv (text), .ply (points + azimuth/elevation/range), else binary")
      ->required();
  cmd->add_option("--mast-height", args->mast_height, "Sensor height above the ground (m), default 0.8")
      ->check(finiteIn(0, 100));
  cmd->add_option("--seed", args->seed, "Range-noise seed")->check(seedValue());
  cmd->callback([args, &global] {
    const auto at = parseNumberList(args->at, "--at", 2, 3);
    const std::filesystem::path world(args->world);
    refuseOverwritingInputs({{"--out", args->out}}, {(world / sim::WorldFiles::kMesh).string(), (world / sim::WorldFiles::kDescription).string(),
                                                     (world / sim::WorldFiles::kGlobalDem).string(), global.config_file});
    io::requireWritableFile(args->out, "--out");
    const PipelineConfig config = loadConfig(global.config_file);
    sim::LidarOptions lidar = lidarOptions(config, args->sensor);
    if (args->mast_height) lidar.mast_height_m = *args->mast_height;
    if (args->seed) lidar.seed = *args->seed;
    const auto start = std::chrono::steady_clock::now();
    const sim::World w = sim::readWorld(args->world);  // checks that its files are of one world
    const spatial::RayCaster caster(w.mesh);
    const double load_ms = elapsedMs(start);
    const double yaw = at.size() > 2 ? at[2] * M_PI / 180.0 : 0.0;
    const Pose pose = sim::sensorPoseAt(caster, at[0], at[1], yaw, lidar.mast_height_m);
    const auto scan_start = std::chrono::steady_clock::now();
    const PolarScan scan = sim::simulateScan(caster, pose, lidar);
    const double scan_ms = elapsedMs(scan_start);
    io::writeScan(args->out, scan);
    fmt::print("{} scan at ({:.2f}, {:.2f}, {:.2f}): {} returns of {}x{} directions; world loaded in {:.0f} ms, scanned in {:.0f} ms -> {}\n",
               scan.sensor, pose.translation().x(), pose.translation().y(), pose.translation().z(), scan.samples.size(),
               scan.rows, scan.cols, load_ms, scan_ms, args->out);
  });
}

}  // namespace itmnav::cli
