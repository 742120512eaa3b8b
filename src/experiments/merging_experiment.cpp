#include "itmnav/experiments/merging_experiment.h"

#include <chrono>
#include <cmath>
#include <sstream>

#include "itmnav/core/errors.h"
#include "itmnav/core/geometry.h"
#include "itmnav/spatial/mesh_distance.h"
#include "itmnav/terrain/scan_merge.h"
#include "itmnav/terrain/xy_coverage.h"
#include "lazy_world.h"
#include "scan_pairs.h"
#include "summary.h"

namespace itmnav::experiments {
namespace {

/// The goal: the merged ITM's shadow area near the first sensor this much smaller.
constexpr double kGoalReduction = 0.4;

class MergingExperiment final : public SplitExperiment {
 public:
  explicit MergingExperiment(MergingExperimentOptions o) : o_(std::move(o)) {
    if (o_.pairs < 1) throw InvalidArgument("merging experiment: need at least one pair");
    if (!(o_.min_baseline_m >= 0 && o_.max_baseline_m >= o_.min_baseline_m))
      throw InvalidArgument("merging experiment: need 0 <= min_baseline_m <= max_baseline_m");
    if (!(o_.radius_m > 0) || !(o_.sample_step_m > 0)) throw InvalidArgument("merging experiment: radius and sample step must be > 0");
  }
  int unitCount() const override { return o_.pairs; }
  nlohmann::json runUnit(int i) const override;
  nlohmann::json merge(const std::vector<nlohmann::json>& units) const override;
  std::string format(const nlohmann::json& result) const override { return formatMergingExperiment(result); }
  std::string describeUnit(const nlohmann::json& u) const override {
    if (!u.value("scanned", false)) return "no pair (scans saw too little)";
    char line[256];
    std::snprintf(line, sizeof line, "%.1f m apart: shadow %.1f -> %.1f m^2 (-%.0f %%), unseen surface %.4f m^2", u["baseline_m"].get<double>(),
                  u["shadow_single_m2"].get<double>(), u["shadow_merged_m2"].get<double>(), 100 * u["shadow_reduction"].get<double>(),
                  u["unseen_surface_m2"].get<double>());
    return line;
  }

 private:
  MergingExperimentOptions o_;
  LazyMetWorld met_{o_.seed, o_.terrain};
};

nlohmann::json MergingExperiment::runUnit(int i) const {
  sim::Rng rng(sim::hashCombine(o_.seed, 0x3E26 + static_cast<std::uint64_t>(i)));
  const double baseline = rng.uniform(o_.min_baseline_m, o_.max_baseline_m);
  const ScanPair pair = simulateScanPair(met_.world(), met_.caster(), rng, baseline, o_.lidar);
  nlohmann::json u = {{"pair", i}, {"scanned", pair.scanned}, {"baseline_m", baseline}};
  if (!pair.scanned) return u;
  const Pose truth = pair.truth();
  const registration::IcpResult icp = registerPair(pair.a, pair.b, perturbedGuess(truth, rng, o_.init_error_m, o_.init_error_deg), o_.localizer);
  const Tangent6 e = se3Log(icp.transform.inverse() * truth);

  // The merge in the world frame: a at its true pose, b where the registration put it.
  const terrain::ItmPipelineResult ia = terrain::buildItmFromScan(pair.a, o_.pipeline), ib = terrain::buildItmFromScan(pair.b, o_.pipeline);
  const Pose pb = pair.pa * icp.transform;
  terrain::MergeOptions mo;
  mo.decimation = o_.pipeline.decimation;
  const terrain::MergeResult m = terrain::mergeScans({{ia.filtered.mesh, pair.pa}, {ib.filtered.mesh, pb}}, mo);

  const TriangleMesh merged = terrain::worldFrameMesh(m.merged);
  const terrain::XyCoverage single(transformed(ia.decimated.mesh, pair.pa)), merged_cover(merged);
  const terrain::XyCoverage seen_a(transformed(ia.filtered.mesh, pair.pa)), seen_b(transformed(ib.filtered.mesh, pb));
  const Point sensor = pair.pa.translation();
  Bounds world;  // beyond the emulated terrain there is nothing to see
  world.add(Point(0, 0, 0));
  world.add(Point(met_.world().width_m, met_.world().depth_m, 0));
  const double before = terrain::uncoveredAreaInDisk(single, sensor, o_.radius_m, o_.sample_step_m, &world);
  const double after = terrain::uncoveredAreaInDisk(merged_cover, sensor, o_.radius_m, o_.sample_step_m, &world);
  // The floor any merge of the two scans can reach: ground within the radius that neither
  // scan's filtered mesh covers (both saw it as shadow, or never saw it).
  const double neither = terrain::uncoveredAreaInDisk({&seen_a, &seen_b}, sensor, o_.radius_m, o_.sample_step_m, &world);
  const double lost = terrain::areaOutside(single, {&merged_cover}, o_.sample_step_m);
  const double unseen = terrain::areaOutside(merged_cover, {&seen_a, &seen_b}, o_.sample_step_m);
  const spatial::BoundCheck check = spatial::measureBound(terrain::worldFrameMesh(m.filtered), merged, 0.05, 4000000);
  u.update({{"returns", {pair.a.samples.size(), pair.b.samples.size()}},
            {"registration_translation_error_m", e.head<3>().norm()}, {"registration_rotation_error_deg", e.tail<3>().norm() / kDegree},
            {"registration_degenerate", icp.degenerate}, {"registration_fitness", icp.fitness},
            {"shadow_single_m2", before}, {"shadow_merged_m2", after}, {"shadow_reduction", before > 0 ? 1 - after / before : 0.0},
            {"shadow_seen_by_neither_m2", neither}, {"shadow_reduction_possible", before > 0 ? 1 - neither / before : 0.0},
            {"unseen_surface_m2", unseen}, {"lost_m2", lost}, {"triangles_single", ia.decimated.triangleCount()},
            {"triangles_merged", m.merged.triangleCount()}, {"triangles_dropped_unseen", m.stats.triangles_unseen},
            {"points_kept", {m.stats.sources[0].points_kept, m.stats.sources[1].points_kept}},
            {"points", {m.stats.sources[0].points, m.stats.sources[1].points}},
            {"max_error_m", m.stats.decimation.max_assigned_error_m}, {"verified_max_error_m", check.forward_max_m},
            {"verified_max_error_reverse_m", check.reverse_max_m}, {"merge_time_ms", m.stats.time_ms}});
  return u;
}

nlohmann::json MergingExperiment::merge(const std::vector<nlohmann::json>& units) const {
  std::vector<double> before, after, reduction, unseen, ms, fwd, rev, lost;
  int scanned = 0, met_goal = 0, goal_possible = 0;
  for (const auto& u : units) {
    if (!u.value("scanned", false)) continue;
    ++scanned;
    before.push_back(u["shadow_single_m2"].get<double>());
    after.push_back(u["shadow_merged_m2"].get<double>());
    reduction.push_back(u["shadow_reduction"].get<double>());
    met_goal += reduction.back() >= kGoalReduction;
    goal_possible += u.value("shadow_reduction_possible", reduction.back()) >= kGoalReduction;  // (units of older runs lack it)
    unseen.push_back(u["unseen_surface_m2"].get<double>());
    lost.push_back(u["lost_m2"].get<double>());
    ms.push_back(u["merge_time_ms"].get<double>());
    fwd.push_back(u["verified_max_error_m"].get<double>());
    rev.push_back(u["verified_max_error_reverse_m"].get<double>());
  }
  auto maxOf = [](const std::vector<double>& v) { return v.empty() ? 0.0 : *std::max_element(v.begin(), v.end()); };
  auto minOf = [](const std::vector<double>& v) { return v.empty() ? 0.0 : *std::min_element(v.begin(), v.end()); };
  double unseen_total = 0;
  for (double x : unseen) unseen_total += x;
  return {{"seed", o_.seed}, {"pairs", units.size()}, {"scanned", scanned}, {"min_baseline_m", o_.min_baseline_m},
          {"max_baseline_m", o_.max_baseline_m}, {"radius_m", o_.radius_m}, {"sample_step_m", o_.sample_step_m},
          {"max_error_bound_m", o_.pipeline.decimation.max_error_m}, {"bound", terrain::decimationBoundName(o_.pipeline.decimation.bound)},
          {"shadow_single_m2_median", stats(before).median}, {"shadow_merged_m2_median", stats(after).median},
          {"shadow_reduction_median", stats(reduction).median}, {"shadow_reduction_min", minOf(reduction)},
          {"goal_reduction", kGoalReduction}, {"pairs_meeting_goal", met_goal},
          {"pairs_goal_possible", goal_possible},
          {"unseen_surface_m2_total", unseen_total}, {"unseen_surface_m2_max", maxOf(unseen)},
          {"lost_m2_median", stats(lost).median}, {"lost_m2_max", maxOf(lost)},
          {"verified_max_error_m_max", maxOf(fwd)}, {"verified_max_error_reverse_m_max", maxOf(rev)},
          {"merge_time_ms_median", stats(ms).median}, {"pairs_detail", units}};
}

}  // namespace

std::unique_ptr<SplitExperiment> mergingExperiment(const MergingExperimentOptions& options) {
  return std::make_unique<MergingExperiment>(options);
}

std::string formatMergingExperiment(const nlohmann::json& r) {
  char line[900];
  std::snprintf(line, sizeof line,
                "%d sick360 scan pairs %.0f-%.0f m apart on met (seed %llu), the second registered onto the first and merged\n"
                "  shadow within %.0f m of the first sensor: median %.1f m^2 alone, %.1f m^2 merged; reduction median %.0f %%, least %.0f %%\n"
                "  pairs at least %.0f %% smaller: %d/%d (%d/%d where any merge could: elsewhere neither scan saw enough of the shadow)\n"
                "  merged surface over ground neither scan saw (sampled every %.2f m): %.4f m^2 in all, %.4f m^2 at most in a pair\n"
                "  ground the first scan's ITM covered that the merged one does not: median %.2f m^2, at most %.2f m^2\n"
                "  bound %.3f m (%s): measured at most %.4f m (points to ITM), %.4f m (ITM to points)\n"
                "  merge time median %.0f ms\n",
                r["scanned"].get<int>(), r["min_baseline_m"].get<double>(), r["max_baseline_m"].get<double>(),
                static_cast<unsigned long long>(r["seed"].get<std::uint64_t>()), r["radius_m"].get<double>(),
                r["shadow_single_m2_median"].get<double>(), r["shadow_merged_m2_median"].get<double>(),
                100 * r["shadow_reduction_median"].get<double>(), 100 * r["shadow_reduction_min"].get<double>(),
                100 * r["goal_reduction"].get<double>(), r["pairs_meeting_goal"].get<int>(), r["scanned"].get<int>(),
                r["pairs_meeting_goal"].get<int>(), r["pairs_goal_possible"].get<int>(),
                r["sample_step_m"].get<double>(), r["unseen_surface_m2_total"].get<double>(), r["unseen_surface_m2_max"].get<double>(),
                r["lost_m2_median"].get<double>(), r["lost_m2_max"].get<double>(), r["max_error_bound_m"].get<double>(), r["bound"].get<std::string>().c_str(), r["verified_max_error_m_max"].get<double>(),
                r["verified_max_error_reverse_m_max"].get<double>(), r["merge_time_ms_median"].get<double>());
  return line;
}

}  // namespace itmnav::experiments
