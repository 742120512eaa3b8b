// itmnav atlas merge DB MAP_A MAP_B [...] --out ITM.ply [--report R.json] [--radius M]
//   [--max-error M] [--target-ratio R] [--bound both|line-of-sight|points] [--prefer ...] [--select ...]
// Registered scans (or ITMs) of the Atlas merged into one ITM in the site frame, each filling the
// others' shadows (paper Fig. 14; terrain/scan_merge.h). Every vertex carries `map_id`, the map
// it came from. The report (stdout, and --report) gives the shadow area near MAP_A's sensor
// before and after, and the merged surface measured over ground no map saw (none, by
// construction; sampled independently).
#include <fmt/core.h>

#include <chrono>
#include <optional>

#include "atlas_cli.h"
#include "cli_util.h"
#include "config.h"
#include "interrupts.h"
#include "itmnav/core/errors.h"
#include "itmnav/core/geometry.h"
#include "itmnav/io/atomic_file.h"
#include "itmnav/io/ply.h"
#include "itmnav/io/scan_io.h"
#include "itmnav/terrain/scan_merge.h"
#include "itmnav/terrain/scan_to_itm.h"
#include "itmnav/terrain/xy_coverage.h"

namespace itmnav::cli {
namespace {

using nlohmann::json;

struct MergeArgs {
  std::string db, out, report, bound, prefer, select = "fuse";
  std::vector<long long> maps;
  double radius = 10;
  std::optional<double> max_error, target_ratio;
};

/// One map as the merge takes it: the ground it saw (with its points) and, alone, its ITM.
struct LoadedMap {
  atlas::MapRecord record;
  PoseWithCovariance pose;
  TriangleMesh ground, itm;  ///< own frame
  std::size_t returns = 0;
};

LoadedMap loadMap(const atlas::Atlas& db, long long id, const atlas::RelationPolicy& policy, const terrain::ItmPipelineOptions& pipeline) {
  LoadedMap m;
  const std::string name = fmt::format("map {}", id);
  m.record = db.map(id);
  const auto pose = db.pose(id, policy);
  if (!pose) throw InvalidArgument(fmt::format("{} ({}): no chain of relations links it to the anchor (map {}), so it has no place to merge in", name, m.record.kind, db.anchor()));
  m.pose = pose->chain.relation;
  if (m.record.kind == "scan") {
    const PolarScan scan = io::scanFromBytes(m.record.payload, name);
    m.returns = scan.samples.size();
    terrain::ItmPipelineResult r = terrain::buildItmFromScan(scan, pipeline);
    m.ground = std::move(r.filtered.mesh);
    m.itm = std::move(r.decimated.mesh);
  } else if (m.record.kind == "itm" || m.record.kind == "mesh") {
    m.ground = io::plyFromBytes(m.record.payload, name);
    if (m.ground.triangles.empty()) throw InvalidArgument(fmt::format("{} ({}): a mesh without triangles has no ground to merge", name, m.record.kind));
    m.itm = m.ground;
  } else {
    throw InvalidArgument(fmt::format("{} is a '{}' map: expected a scan or an itm", name, m.record.kind));
  }
  return m;
}

}  // namespace

void addAtlasMergeCommand(CLI::App* atlas_cmd, const GlobalOptions& global) {
  auto a = std::make_shared<MergeArgs>();
  auto* cmd = atlas_cmd->add_subcommand("merge", "Registered scans (or ITMs) merged into one ITM in the site frame, each filling the others' shadows (paper Fig. 14)");
  cmd->add_option("DB", a->db, "Database file")->required()->check(CLI::ExistingFile);
  cmd->add_option("MAPS", a->maps, "Two or more map ids (scans or ITMs), the first the one whose shadow the report measures")->required()->expected(2, -1);
  cmd->add_option("--out", a->out, "The merged ITM (PLY, site frame; vertex property map_id)")->required()->check(writableOutputFile());
  cmd->add_option("--report", a->report, "Also write the report (JSON) here")->check(writableOutputFile());
  cmd->add_option("--radius", a->radius, "Shadow area counted within this of MAP_A's sensor, metres (default 10)")->check(finiteIn(0, 1e4, true));
  cmd->add_option("--max-error", a->max_error, "Decimation bound in metres (default: the config's, 0.015)")->check(finiteIn(0, 10, true));
  cmd->add_option("--target-ratio", a->target_ratio, "Share of the triangles to remove (default: the config's, 0.95)")->check(finiteIn(0, 1, false, true));
  cmd->add_option("--bound", a->bound, "both (default), line-of-sight or points, as itmnav mesh")->check(CLI::IsMember({"both", "line-of-sight", "points"}));
  addPolicyOptions(cmd, a->prefer, a->select);
  cmd->callback([a, &global] {
    const auto start = std::chrono::steady_clock::now();
    refuseOverwritingInputs({{"--out", a->out}, {"--report", a->report}}, {a->db});
    for (std::size_t i = 0; i < a->maps.size(); ++i)
      for (std::size_t j = 0; j < i; ++j)
        if (a->maps[i] == a->maps[j]) throw CLI::ValidationError("MAPS", fmt::format("map {} is listed twice", a->maps[i]));
    const PipelineConfig config = loadConfig(global.config_file);
    terrain::ItmPipelineOptions pipeline = config.itm;
    if (a->max_error) pipeline.decimation.max_error_m = *a->max_error;
    if (a->target_ratio) pipeline.decimation.target_ratio = *a->target_ratio;
    if (!a->bound.empty()) terrain::parseDecimationBound(a->bound, pipeline.decimation.bound);

    const atlas::Atlas db = atlas::Atlas::open(a->db, true);
    const atlas::RelationPolicy policy = policyOf(a->prefer, a->select);
    std::vector<LoadedMap> maps;
    std::vector<terrain::MergeSource> sources;
    for (long long id : a->maps) {
      maps.push_back(loadMap(db, id, policy, pipeline));
      sources.push_back({maps.back().ground, maps.back().pose.pose});
    }
    terrain::MergeOptions mo;
    mo.decimation = pipeline.decimation;
    const terrain::MergeResult m = terrain::mergeScans(sources, mo);

    TriangleMesh merged = terrain::worldFrameMesh(m.merged);
    Attribute& map_id = merged.vertex_attributes["map_id"];
    map_id.type = "int";
    for (int s : m.source) map_id.values.push_back(static_cast<double>(a->maps[static_cast<std::size_t>(s)]));
    io::PlyWriteOptions w;
    w.comments.push_back(fmt::format("itmnav atlas merge of {} maps of {}, in its site frame (the anchor's, map {})", a->maps.size(), a->db, db.anchor()));

    // Shadow near each map's sensor, alone and merged; surface over ground no map saw.
    const terrain::XyCoverage merged_cover(merged);
    std::vector<terrain::XyCoverage> seen;
    seen.reserve(maps.size());
    for (const LoadedMap& lm : maps) seen.emplace_back(transformed(lm.ground, lm.pose.pose));
    std::vector<const terrain::XyCoverage*> seen_ptrs;
    for (const auto& c : seen) seen_ptrs.push_back(&c);
    json per_map = json::array();
    double before = 0, after = 0;
    for (std::size_t i = 0; i < maps.size(); ++i) {
      const LoadedMap& lm = maps[i];
      const Point sensor = lm.pose.pose.translation();
      const double alone = terrain::uncoveredAreaInDisk(terrain::XyCoverage(transformed(lm.itm, lm.pose.pose)), sensor, a->radius);
      const double with_others = terrain::uncoveredAreaInDisk(merged_cover, sensor, a->radius);
      if (i == 0) before = alone, after = with_others;
      const terrain::MergeSourceStats& st = m.stats.sources[i];
      per_map.push_back({{"id", lm.record.id}, {"kind", lm.record.kind}, {"sensor", lm.record.sensor}, {"pose", poseJson(lm.pose)},
                         {"returns", lm.returns}, {"points", st.points}, {"points_kept", st.points_kept}, {"vertices_out", st.vertices_out},
                         {"shadow_area_m2_alone", alone}, {"shadow_area_m2_merged", with_others}});
    }
    const double unseen = terrain::areaOutside(merged_cover, seen_ptrs);
    json report = {{"atlas", a->db}, {"anchor", db.anchor()}, {"frame", "site"}, {"out", a->out}, {"maps", per_map},
                   {"radius_m", a->radius},
                   {"shadow_area_m2", {{"before", before}, {"after", after}, {"reduction", before > 0 ? 1 - after / before : 0.0},
                                       {"around_map", a->maps.front()}}},
                   {"unseen_surface_m2", unseen}, {"area_sample_step_m", 0.02},
                   {"points", m.stats.points}, {"points_inserted", m.stats.points_inserted}, {"duplicates", m.stats.duplicates},
                   {"triangles_delaunay", m.stats.triangles_delaunay}, {"triangles_dropped_unseen", m.stats.triangles_unseen},
                   {"triangles_filtered", m.stats.triangles_filtered}, {"vertices", merged.vertices.size()},
                   {"triangles", merged.triangles.size()},
                   {"max_error_bound_m", pipeline.decimation.max_error_m}, {"max_error_m", m.stats.decimation.max_assigned_error_m},
                   {"bound", terrain::decimationBoundName(pipeline.decimation.bound)}, {"reached_target", m.stats.decimation.reached_target},
                   {"merge_time_ms", m.stats.time_ms}};
    io::writePly(a->out, merged, w);
    report["time_ms"] = elapsedMs(start);
    if (!a->report.empty()) {
      io::AtomicFile f(a->report);
      f.stream() << report.dump(2) << "\n";
      f.commit();
    }
    print(report);
  });
}

}  // namespace itmnav::cli
