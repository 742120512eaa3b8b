// itmnav plan ITM.ply --from X,Y[,Z] --to X,Y[,Z] [--cost distance|slope|footprint]
//                     [--algorithm astar|dijkstra] [--rover ROVER.yaml] --out PATH.json
#include <fmt/core.h>

#include <cmath>
#include <cstdio>

#include "commands.h"
#include "itmnav/core/errors.h"
#include "config.h"
#include "itmnav/io/atomic_file.h"
#include "itmnav/io/ply.h"
#include "itmnav/planning/planner.h"
#include "itmnav/report/json.h"

namespace itmnav::cli {

void addPlanCommand(CLI::App& app, const GlobalOptions& global) {
  struct Args {
    std::string itm, from, to, out, cost = "footprint", algorithm = "astar", smoothing = "funnel", rover;
    double snap = 2.0, time_limit_ms = 0;
  };
  auto args = std::make_shared<Args>();
  auto* cmd = app.add_subcommand("plan", "A* over the ITM's cells with a rover cost, a straightened safe path and its spline (paper §5)");
  cmd->add_option("ITM", args->itm, "ITM as PLY (z up; e.g. from itmnav mesh)")->required()->check(CLI::ExistingFile);
  cmd->add_option("--from", args->from, "Start X,Y[,Z] in the ITM's frame")->required();
  cmd->add_option("--to", args->to, "Goal X,Y[,Z] in the ITM's frame")->required();
  cmd->add_option("--out", args->out, "PATH.json")->required();
  cmd->add_option("--cost", args->cost, "distance | slope | footprint (default)")->check(CLI::IsMember({"distance", "slope", "footprint"}));
  cmd->add_option("--algorithm", args->algorithm, "astar (default) | dijkstra")->check(CLI::IsMember({"astar", "dijkstra"}));
  cmd->add_option("--smoothing", args->smoothing, "funnel (default) | greedy (the paper's) | none")
      ->check(CLI::IsMember({"funnel", "greedy", "none"}));
  cmd->add_option("--rover", args->rover, "Rover YAML (footprint_radius_m, width_m, theta_min_deg, theta_max_deg, phi_max_deg, delta_max_m, ka, ...)")
      ->check(CLI::ExistingFile);
  cmd->add_option("--snap-radius", args->snap, "A start on no good cell moves to the nearest one this close (default 2 m)")
      ->check(finiteIn(0, 100));
  cmd->add_option("--time-limit-ms", args->time_limit_ms, "Stop the search after this long (default: none)")->check(finiteIn(0, 1e9));
  cmd->callback([args, cmd, &global] {
    refuseOverwritingInputs({{"--out", args->out}}, {args->itm, args->rover, global.config_file});
    io::requireWritableFile(args->out, "--out");
    const PipelineConfig config = loadConfig(global.config_file);
    // The config's planner section, then the flags given on the command line over it.
    planning::PlannerOptions o = config.mission.local;
    o.rover = loadRover(args->rover, config.rover);
    if (cmd->count("--cost")) o.cost = planning::parseCostKind(args->cost);
    if (cmd->count("--algorithm")) o.algorithm = planning::parseSearchAlgorithm(args->algorithm);
    if (cmd->count("--smoothing")) o.smoothing = planning::parseSmoothing(args->smoothing);
    if (cmd->count("--snap-radius")) o.start_snap_radius_m = args->snap;
    if (cmd->count("--time-limit-ms")) o.time_limit_ms = args->time_limit_ms;
    args->cost = planning::costKindName(o.cost);
    args->algorithm = o.algorithm == planning::SearchAlgorithm::astar ? "astar" : "dijkstra";
    const Point from = parsePoint(args->from, "--from"), to = parsePoint(args->to, "--to");
    TriangleMesh mesh = io::readPly(args->itm);
    if (mesh.triangles.empty()) throw FileError(args->itm, "the mesh holds no triangle: nothing to plan on");
    const terrain::Itm itm = terrain::buildItm(std::move(mesh));
    const planning::PlanResult r = planning::plan(itm, from, to, o);
    nlohmann::json j = report::planToJson(r, itm);
    j["itm"] = args->itm;
    j["cost_model"] = args->cost;
    j["algorithm"] = args->algorithm;
    io::AtomicFile f(args->out, false);
    f.stream() << j.dump(2) << "\n";
    f.commit();
    std::printf("%s", fmt::format("{}: {} way-points, {:.2f} m ({:.2f} m straight), {} cells expanded, {:.1f} ms{}\n",
                                  j["status"].get<std::string>(), r.waypoints.size(), r.stats.length_m, r.stats.euclidean_m,
                                  r.stats.nodes_expanded, r.stats.time_ms,
                                  r.message.empty() ? "" : " - " + r.message).c_str());
    if (r.status != planning::PlanStatus::ok) throw CLI::RuntimeError(4);  // PATH.json says why
  });
}

}  // namespace itmnav::cli
