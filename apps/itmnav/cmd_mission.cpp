// itmnav mission --world DIR --from X,Y --to X,Y --out DIR [--seed S] [--rover ROVER.yaml] [--max-legs N]
#include <fmt/core.h>

#include <filesystem>
#include <cstdio>
#include <ctime>
#include <optional>

#include "commands.h"
#include "config.h"
#include "console/console_cli.h"
#include "interrupts.h"
#include "mission_output.h"
#include "itmnav/navigation/map_store.h"
#include "itmnav/sim/world_io.h"

namespace itmnav::cli {

int runMissionCommand(const sim::World& world, const Point& from, const Point& to, const std::string& out,
                      experiments::SimMissionOptions o, const std::string& atlas_path,
                      const std::function<void(MissionFolder&)>& on_begin) {
  MissionFolder folder(out);  // refuses a folder of someone else's files before any work
  // The maps go into the Atlas file when there is one (each leg's scan too), into one in memory
  // otherwise.
  atlas::Atlas atlas = atlas_path.empty()               ? atlas::Atlas::inMemory()
                       : std::filesystem::exists(atlas_path) ? atlas::Atlas::open(atlas_path)
                                                             : atlas::Atlas::create(atlas_path);
  navigation::AtlasMapStoreOptions store_options;
  store_options.mission = std::filesystem::absolute(out).string();
  store_options.keep_scans = !atlas_path.empty();
  store_options.time = static_cast<double>(std::time(nullptr));
  navigation::AtlasMapStore maps(atlas, store_options);
  const spatial::RayCaster caster(world.mesh);
  progress(fmt::format("mission from ({:.1f}, {:.1f}) to ({:.1f}, {:.1f}), {:.1f} m straight", from.x(), from.y(), to.x(), to.y(),
                       std::hypot(to.x() - from.x(), to.y() - from.y())));
  acceptGracefulStop();  // SIGINT/SIGTERM: the current leg ends, what was done is written, exit 130
  const auto also_stop = o.mission.stop_requested;  // a caller's own condition (the console's shutdown)
  o.mission.stop_requested = [also_stop] { return interruptRequested() || (also_stop && also_stop()); };
  o.mission.keep_scans = true;  // each leg's scan goes into the folder (the console shows it and its filtered triangles)
  folder.begin(world, caster, from, to, o);
  if (on_begin) on_begin(folder);
  const experiments::SimMissionResult r = experiments::runSimulatedMission(
      world, caster, from, to, o, [&](const navigation::Leg& leg, const Pose& truth) {
        folder.appendLeg(leg, truth);
        progress(legLine(leg, truth, to));
      },
      &maps);
  const nlohmann::json j = folder.finish(world, caster, r);
  fmt::print("{}: {} after {} scans; final error {:.2f} m; travelled {:.1f} m ({:.1f} m straight); odometry error {:.2f} %; "
             "collisions {}, tip-overs {}; {:.0f} s -> {}/mission.json, {}/map.png\n",
             j["reached"].get<bool>() ? "reached" : "NOT reached", j["outcome"].get<std::string>(), j["n_scans"].get<int>(),
             j["final_error_m"].get<double>(), j["distance_travelled_m"].get<double>(), j["straight_line_m"].get<double>(),
             j["odometry_error_pct"].get<double>(), j["collisions"].get<int>(), j["tipovers"].get<int>(), j["wall_time_s"].get<double>(),
             out, out);
  if (r.mission.status == navigation::MissionOutcome::interrupted) return kExitInterrupted;
  return j["reached"].get<bool>() ? 0 : kExitNotSucceeded;
}

void addMissionCommand(CLI::App& app, const GlobalOptions& global) {
  struct Args {
    std::string world, from, to, out, rover, atlas, localization = "scans";
    std::uint64_t seed = 1;
    int max_legs = 60;
    int serve = -1;
    console::ServerOptions server;
  };
  auto a = std::make_shared<Args>();
  auto* cmd = app.add_subcommand("mission", "Over-the-horizon traverse in simulation: global path, then scan -> ITM -> way-point -> plan -> drive");
  cmd->add_option("--world", a->world, "World directory (itmnav terrain --out)")->required()->check(CLI::ExistingDirectory);
  cmd->add_option("--from", a->from, "Start X,Y")->required();
  cmd->add_option("--to", a->to, "Goal X,Y")->required();
  cmd->add_option("--out", a->out, "Output directory: mission.json, itm_NNN.ply, map.png")->required();
  cmd->add_option("--seed", a->seed, "Rover seed (slip, sensor noise, scan noise)")->check(seedValue());
  cmd->add_option("--rover", a->rover, "Rover YAML (planning model)")->check(CLI::ExistingFile);
  cmd->add_option("--atlas", a->atlas, "Record every scan, its ITM and the odometry relations into this Atlas (created when missing)");
  cmd->add_option("--max-legs", a->max_legs, "Give up after this many scans (default 60)")->check(wholeIn(1, 100000));
  cmd->add_option("--localization", a->localization,
                  "scans (default: each scan registered against the previous one), odometry (the paper's: dead reckoning alone) or "
                  "scans+global (and against the global map, point to triangle)")
      ->check(CLI::IsMember({"odometry", "scans", "scans+global"}));
  cmd->add_option("--serve", a->serve, "Serve the operator's console on this port while the mission runs (0: any free port), "
                                    "its legs appearing as they finish; after the mission, serve until Ctrl-C")
      ->check(CLI::Range(0, 65535));
  addConsoleOptions(cmd, a->server);
  cmd->callback([a, cmd, &global] {
    const PipelineConfig config = loadConfig(global.config_file);
    experiments::SimMissionOptions o = simMissionOptions(config, a->rover, a->seed);
    if (cmd->count("--max-legs")) o.mission.max_legs = a->max_legs;
    o.mission.localization = navigation::parseLocalization(a->localization);
    const sim::World world = sim::readWorld(a->world);
    const Point from = parsePoint(a->from, "--from"), to = parsePoint(a->to, "--to");
    int rc = 0;
    if (a->serve < 0) {
      rc = runMissionCommand(world, from, to, a->out, o, a->atlas);
    } else {
      a->server.port = a->serve;
      a->server.config = config;
      console::ConsoleServer server(a->out, a->server);
      server.start();
      rc = runMissionCommand(world, from, to, a->out, o, a->atlas, [&](MissionFolder& folder) {
        server.addLiveMission("", folder.currentPath(), a->out);
        std::printf("itmnav mission: console at %s\n", server.url().c_str());
        std::fflush(stdout);
      });
      server.liveMissionDone("");
      if (rc != kExitInterrupted) serveUntilInterrupted(server, a->out);
    }
    if (rc != 0) throw CLI::RuntimeError(rc);
  });
}

}  // namespace itmnav::cli
