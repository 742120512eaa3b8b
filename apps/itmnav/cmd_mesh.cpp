// itmnav mesh SCAN --out ITM.ply --report REPORT.json [--max-error M] [--target-ratio R]
//                  [--filtered-out FILE.ply] [--frame sensor|world]
#include <fmt/core.h>

#include <chrono>

#include "commands.h"
#include "config.h"
#include "itmnav/core/errors.h"
#include "itmnav/io/atomic_file.h"
#include "itmnav/io/ply.h"
#include "itmnav/io/scan_io.h"
#include "itmnav/report/json.h"
#include "itmnav/spatial/mesh_distance.h"
#include "itmnav/terrain/itm.h"
#include "itmnav/terrain/scan_to_itm.h"

namespace itmnav::cli {
namespace {

/// The ITM as written: sensor or world frame, with per-face slope/area/normal and per-vertex
/// polar coordinates. Slopes are against gravity whatever the frame. By value: a mesh the caller
/// is done with is moved in, not copied (fresh memory is most of a small scan's write).
TriangleMesh meshForOutput(terrain::PolarMesh m, bool world) {
  const Vector up_sensor = m.sensor_pose.rotation().transpose() * Vector::UnitZ();
  TriangleMesh out =
      terrain::withCellAttributes(world ? terrain::worldFrameMesh(m) : std::move(m.mesh), world ? Vector::UnitZ() : up_sensor);
  out.vertex_attributes["azimuth"].values = std::move(m.azimuth);
  out.vertex_attributes["elevation"].values = std::move(m.elevation);
  out.vertex_attributes["range"].values = std::move(m.range);
  return out;
}

}  // namespace

void addMeshCommand(CLI::App& app, const GlobalOptions& global) {
  struct Args {
    std::string scan, out, report, filtered_out, frame = "sensor", bound, returns;
    std::optional<double> max_error, target_ratio;
    bool verify = false;
    double verify_spacing = 0.05;
  };
  auto args = std::make_shared<Args>();
  auto* cmd = app.add_subcommand("mesh", "Scan -> ITM: polar Delaunay, shadow/frontier filters, bounded decimation (paper §4)");
  cmd->add_option("SCAN", args->scan, "Polar scan (any format itmnav reads)")->required();
  cmd->add_option("--out", args->out, "Output ITM (PLY, with slope_deg/area/normal per face)")->required();
  cmd->add_option("--report", args->report, "JSON report: counts per stage, measured errors, timings");
  cmd->add_option("--max-error", args->max_error, "Decimation bound in metres (default 0.015)")->check(finiteIn(0, 10, true));
  cmd->add_option("--target-ratio", args->target_ratio, "Fraction of triangles to remove (default 0.95)")->check(finiteIn(0, 1, false, true));
  cmd->add_option("--return", args->returns,
                  "Of several returns in one direction keep: all-nearest (default) or first (the nearest), last (the "
                  "farthest: the ground under grass or a canopy), strongest (the highest intensity)")
      ->check(CLI::IsMember({"first", "last", "strongest", "all-nearest"}));
  cmd->add_option("--filtered-out", args->filtered_out, "Also write the mesh after the filters, before decimation");
  cmd->add_option("--frame", args->frame, "Frame of the written meshes")->check(CLI::IsMember({"sensor", "world"}));
  cmd->add_option("--bound", args->bound,
                  "both (default): every filtered point within --max-error of the ITM and every point of the ITM within it of the "
                  "filtered mesh (Euclidean distances); line-of-sight: both ways, each distance taken along the sensor's rays "
                  "(stricter at grazing incidence: larger ITMs); points: filtered points to the ITM only (the paper's sense)")
      ->check(CLI::IsMember({"both", "line-of-sight", "points"}));
  cmd->add_flag("--verify", args->verify,
                "Also measure the bound independently, both ways (every filtered point to the ITM; samples of the ITM "
                "to the filtered mesh): verified_max_error_m / verified_max_error_reverse_m in the report. Slow");
  cmd->add_option("--verify-spacing", args->verify_spacing, "Sample spacing on the ITM for --verify's reverse check, metres")
      ->check(finiteIn(0.001, 10));
  cmd->callback([args, &global] {
    refuseOverwritingInputs({{"--out", args->out}, {"--report", args->report}, {"--filtered-out", args->filtered_out}},
                            {args->scan, global.config_file});
    io::requireWritableFile(args->out, "--out");
    for (const auto& [flag, path] : {std::pair{"--report", args->report}, {"--filtered-out", args->filtered_out}})
      if (!path.empty()) io::requireWritableFile(path, flag);
    PipelineConfig config = loadConfig(global.config_file);
    terrain::ItmPipelineOptions options = config.itm;
    if (args->max_error) options.decimation.max_error_m = *args->max_error;
    if (args->target_ratio) options.decimation.target_ratio = *args->target_ratio;
    if (!args->bound.empty()) terrain::parseDecimationBound(args->bound, options.decimation.bound);
    if (!args->returns.empty()) options.triangulation.returns = args->returns;
    using Clock = std::chrono::steady_clock;
    auto msSince = [](Clock::time_point t) { return std::chrono::duration<double, std::milli>(Clock::now() - t).count(); };
    const auto t_read = Clock::now();  // the command's own timer starts here
    const PolarScan scan = io::readScan(args->scan);
    const double read_ms = msSince(t_read);
    terrain::ItmPipelineResult result = terrain::buildItmFromScan(scan, options);
    if (result.decimated.triangleCount() == 0) {
      throw FileError(args->scan, fmt::format("no triangle survives meshing and the shadow/frontier filters ({} returns, {} "
                                              "triangles before the filters): no ITM written",
                                              result.report.input_points, result.report.triangles_delaunay));
    }
    const auto t_write = Clock::now();
    const bool world = args->frame == "world";
    if (!args->filtered_out.empty()) io::writePly(args->filtered_out, meshForOutput(result.filtered, world));
    // --verify measures the decimated mesh below; otherwise it is not needed after this write.
    io::writePly(args->out, args->verify ? meshForOutput(result.decimated, world) : meshForOutput(std::move(result.decimated), world));
    const double write_ms = msSince(t_write);
    nlohmann::json report = report::toJson(result.report);
    // Beyond the pipeline: reading the scan and writing the meshes (the command's own time
    // before main() -- loading the shared libraries -- is outside every timer).
    report["timings_ms"]["read_scan"] = read_ms;
    report["timings_ms"]["write_meshes"] = write_ms;
    report["scan"] = args->scan;
    report["frame"] = args->frame;
    if (args->verify && result.decimated.triangleCount() > 0) {
      const auto t0 = std::chrono::steady_clock::now();
      const spatial::BoundCheck check = spatial::measureBound(result.filtered.mesh, result.decimated.mesh, args->verify_spacing);
      report::addVerification(report, check, std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count());
    }
    report["timings_ms"]["command"] = msSince(t_read);  // read + pipeline + write (+ --verify), not library loading
    if (!args->report.empty()) {
      io::AtomicFile file(args->report, false);
      file.stream() << report.dump(2) << "\n";
      file.commit();
    }
    const terrain::ItmReport& r = result.report;
    const std::string verified =
        report.contains("verified_max_error_m")
            ? fmt::format("; verified {:.4f} m / reverse {:.4f} m", report["verified_max_error_m"].get<double>(),
                          report["verified_max_error_reverse_m"].get<double>())
            : "";
    fmt::print("{} points -> {} triangles ({}) -> {} after filters -> {} vertices, {} triangles ({:.1f}% removed); "
               "max error {:.4f} m (bound {:.4f}, {}){}; {:.0f} ms -> {}\n",
               r.input_points, r.triangles_delaunay, r.triangulation.method, r.triangles_filtered, r.vertices_out,
               r.triangles_out, 100 * r.decimation_ratio_triangles, r.max_error_m, r.max_error_bound_m,
               r.bound == terrain::DecimationBound::both ? "both ways" : r.bound_both_ways ? "both ways along the rays" : "points to ITM", verified, r.timings_ms.total, args->out);
  });
}

}  // namespace itmnav::cli
