// itmnav demo: the main job. An over-the-horizon mission across the emulated Mars terrain:
// the world is built, a global path planned on its 1 m map, then scan -> ITM -> way-point ->
// local plan -> drive, leg after leg, with a progress line per leg.
#include <fmt/core.h>

#include <filesystem>

#include "commands.h"
#include "config.h"
#include "itmnav/io/atomic_file.h"
#include "mission_output.h"
#include "itmnav/sim/world_io.h"

namespace itmnav::cli {

void addDemoCommand(CLI::App& app, const GlobalOptions& global) {
  struct Args {
    std::string out = "itmnav-demo", rover;
    std::uint64_t seed = 1;
  };
  auto args = std::make_shared<Args>();
  auto* cmd = app.add_subcommand("demo", "Over-the-horizon mission across the emulated Mars terrain (builds it first); writes mission.json, ITMs, map.png");
  cmd->add_option("--out", args->out, "Output directory");
  cmd->add_option("--seed", args->seed, "World and rover seed")->check(seedValue());
  cmd->add_option("--rover", args->rover, "Rover YAML (planning model)")->check(CLI::ExistingFile);
  cmd->callback([args, &global] {
    namespace fs = std::filesystem;
    // Both output folders checked before the world is built (a folder of someone else's files is refused).
    io::requireWritableFolder(fs::path(args->out) / "world", sim::WorldFiles::isWorldFile, "--out (world/)");
    io::requireWritableFolder(fs::path(args->out) / "mission", MissionFolder::isMissionFile, "--out (mission/)");
    const PipelineConfig config = loadConfig(global.config_file);
    const auto start = std::chrono::steady_clock::now();
    progress(fmt::format("[1/2] building the Mars emulation terrain (seed {})", args->seed));
    const sim::World world = sim::makeMetWorld(args->seed, config.terrain);
    const std::string world_dir = (fs::path(args->out) / "world").string();
    sim::writeWorld(world_dir, world);
    progress(fmt::format("      {:.0f} m x {:.0f} m, {} triangles, {} rocks -> {}/ ({:.1f} s)", world.width_m, world.depth_m,
                         world.mesh.triangles.size(), world.rocks.size(), world_dir, elapsedMs(start) / 1000));
    // Across the terrain's length, west to east; the sensor sees 30 m at most, 10 m usefully.
    const Point from(0.06 * world.width_m, 0.5 * world.depth_m, NAN), to(0.94 * world.width_m, 0.55 * world.depth_m, NAN);
    progress("[2/2] over-the-horizon mission");
    const int rc = runMissionCommand(world, from, to, (fs::path(args->out) / "mission").string(),
                                     simMissionOptions(config, args->rover, args->seed));
    if (rc != 0) throw CLI::RuntimeError(rc);
  });
}

}  // namespace itmnav::cli
