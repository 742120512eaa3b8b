#include "itmnav/experiments/registration_experiment.h"

#include <Eigen/Cholesky>

#include <chrono>
#include <cmath>
#include <set>
#include <sstream>
#include <tuple>

#include "itmnav/core/errors.h"
#include "itmnav/core/geometry.h"
#include "itmnav/core/se3.h"
#include "itmnav/registration/icp.h"
#include "itmnav/sim/random.h"
#include "lazy_world.h"
#include "scan_pairs.h"
#include "summary.h"

namespace itmnav::experiments {
namespace {

constexpr double kGoodTranslationM = 0.05, kGoodRotationDeg = 0.5;

/// The pair's true overlap: the share of the source scan's occupied voxels (`voxel` m, in its
/// own frame) whose centre, placed by the true relative pose, lies in or next to (26
/// neighbours) an occupied voxel of the target scan.
double trueOverlap(const PolarScan& target, const PolarScan& source, const Pose& truth, double voxel) {
  if (!(voxel > 0)) voxel = 0.1;
  using Key = registration::VoxelKey;
  auto keyOf = [&](const Point& p) { return registration::voxelKey(p, voxel); };
  std::set<Key> occupied, source_voxels;
  for (const auto& s : target.samples) occupied.insert(keyOf(polarToCartesian(s)));
  for (const auto& s : source.samples) source_voxels.insert(keyOf(polarToCartesian(s)));
  if (source_voxels.empty()) return 0;
  std::size_t seen = 0;
  for (const auto& [x, y, z] : source_voxels) {
    const Key k = keyOf(truth * (Point(x + 0.5, y + 0.5, z + 0.5) * voxel));
    bool near = false;
    for (long long dx = -1; dx <= 1 && !near; ++dx)
      for (long long dy = -1; dy <= 1 && !near; ++dy)
        for (long long dz = -1; dz <= 1 && !near; ++dz)
          near = occupied.count({std::get<0>(k) + dx, std::get<1>(k) + dy, std::get<2>(k) + dz}) > 0;
    seen += near;
  }
  return static_cast<double>(seen) / static_cast<double>(source_voxels.size());
}

class RegistrationExperiment final : public SplitExperiment {
 public:
  explicit RegistrationExperiment(RegistrationExperimentOptions o) : o_(std::move(o)) {
    if (o_.pairs < 1) throw InvalidArgument("registration experiment: need at least one pair");
    if (!(o_.baseline_m >= 0) || !(o_.init_error_m >= 0) || !(o_.init_error_deg >= 0))
      throw InvalidArgument("registration experiment: baseline and initial errors must be >= 0");
  }
  int unitCount() const override { return o_.pairs; }
  nlohmann::json runUnit(int i) const override;
  nlohmann::json merge(const std::vector<nlohmann::json>& units) const override;
  std::string format(const nlohmann::json& result) const override { return formatRegistrationExperiment(result); }
  std::string describeUnit(const nlohmann::json& u) const override {
    if (!u.value("scanned", false)) return "no pair (scans saw too little)";
    char line[256];
    std::snprintf(line, sizeof line, "error %.3f m, %.3f deg from %.2f m, %.2f deg off; NEES %.1f; %s", u["translation_error_m"].get<double>(),
                  u["rotation_error_deg"].get<double>(), u["initial_translation_error_m"].get<double>(),
                  u["initial_rotation_error_deg"].get<double>(), u["nees"].get<double>(), u["degenerate"].get<bool>() ? "degenerate" : "constrained");
    return line;
  }

 private:
  RegistrationExperimentOptions o_;
  LazyMetWorld met_{o_.seed, o_.terrain};
};

nlohmann::json RegistrationExperiment::runUnit(int i) const {
  sim::Rng rng(sim::hashCombine(o_.seed, 0x4E61 + static_cast<std::uint64_t>(i)));
  const ScanPair pair = simulateScanPair(met_.world(), met_.caster(), rng, o_.baseline_m, o_.lidar);
  const PolarScan &a = pair.a, &b = pair.b;
  nlohmann::json u = {{"pair", i}, {"scanned", pair.scanned}};
  if (!pair.scanned) return u;
  const Pose truth = pair.truth();  // source (b) frame -> target (a) frame
  const Pose initial = perturbedGuess(truth, rng, o_.init_error_m, o_.init_error_deg);
  const auto t0 = std::chrono::steady_clock::now();
  const registration::IcpResult r = registerPair(a, b, initial, o_.localizer);
  const double ms = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
  // Right perturbation, the covariance's convention: truth = estimate * exp(e).
  const Tangent6 e = se3Log(r.transform.inverse() * truth);
  const Eigen::LDLT<Matrix6> cov(r.covariance);
  const Tangent6 e0 = se3Log(initial.inverse() * truth);
  u.update({{"returns", {a.samples.size(), b.samples.size()}},
            {"initial_translation_error_m", e0.head<3>().norm()}, {"initial_rotation_error_deg", e0.tail<3>().norm() / kDegree},
            {"translation_error_m", e.head<3>().norm()}, {"rotation_error_deg", e.tail<3>().norm() / kDegree},
            {"error", std::vector<double>(e.data(), e.data() + 6)},
            {"covariance", std::vector<double>(r.covariance.data(), r.covariance.data() + 36)},
            {"nees", e.dot(cov.solve(e))}, {"overlap", trueOverlap(a, b, truth, o_.localizer.voxel_m)}, {"fitness", r.fitness}, {"inlier_rmse_m", r.inlier_rmse_m}, {"iterations", r.iterations},
            {"converged", r.converged}, {"degenerate", r.degenerate}, {"condition_number", r.condition_number}, {"time_ms", ms}});
  return u;
}

nlohmann::json RegistrationExperiment::merge(const std::vector<nlohmann::json>& units) const {
  std::vector<double> et, er, e0t, nees, ms, cond, et_half, er_half;
  int scanned = 0, good = 0, degenerate = 0, good_constrained = 0, constrained = 0, third = 0, good_third = 0;
  std::array<std::vector<double>, 6> per_axis;
  for (const auto& u : units) {
    if (!u.value("scanned", false)) continue;
    ++scanned;
    const double t = u["translation_error_m"].get<double>(), r = u["rotation_error_deg"].get<double>();
    const bool ok = t < kGoodTranslationM && r < kGoodRotationDeg, deg = u["degenerate"].get<bool>();
    good += ok;
    degenerate += deg;
    if (!deg) {
      ++constrained;
      good_constrained += ok;
      nees.push_back(u["nees"].get<double>());
    }
    et.push_back(t);
    er.push_back(r);
    // The goals by true overlap: accuracy at >= 50 %, success at >= 30 %.
    const double overlap = u.value("overlap", 1.0);
    if (overlap >= 0.5) {
      et_half.push_back(t);
      er_half.push_back(r);
    }
    if (overlap >= 0.3) {
      ++third;
      good_third += ok;
    }
    e0t.push_back(u["initial_translation_error_m"].get<double>());
    ms.push_back(u["time_ms"].get<double>());
    cond.push_back(u["condition_number"].get<double>());
  }
  const double n = std::max(1, scanned);
  const Stats s_nees = stats(nees);
  return {{"seed", o_.seed}, {"pairs", units.size()}, {"scanned", scanned}, {"baseline_m", o_.baseline_m},
          {"init_error_m", o_.init_error_m}, {"init_error_deg", o_.init_error_deg}, {"voxel_m", o_.localizer.voxel_m},
          {"good_translation_m", kGoodTranslationM}, {"good_rotation_deg", kGoodRotationDeg},
          {"good", good}, {"good_rate", good / n}, {"degenerate", degenerate}, {"constrained", constrained},
          {"good_rate_constrained", good_constrained / std::max(1.0, double(constrained))},
          {"translation_error_m_median", stats(et).median}, {"translation_error_m_p95", stats(et).p95},
          {"rotation_error_deg_median", stats(er).median}, {"rotation_error_deg_p95", stats(er).p95},
          {"pairs_overlap_50", et_half.size()}, {"translation_error_m_p95_overlap_50", stats(et_half).p95},
          {"rotation_error_deg_p95_overlap_50", stats(er_half).p95}, {"pairs_overlap_30", third},
          {"good_rate_overlap_30", good_third / std::max(1.0, double(third))},
          {"initial_translation_error_m_median", stats(e0t).median}, {"condition_number_median", stats(cond).median},
          {"nees_mean", s_nees.mean}, {"nees_median", s_nees.median},
          // NEES scales as 1 / inflation: the inflation that would make its mean 6.
          {"covariance_inflation", o_.localizer.icp.covariance_inflation},
          {"consistent_inflation", nees.empty() ? 0.0 : o_.localizer.icp.covariance_inflation * s_nees.mean / 6},
          {"time_ms_median", stats(ms).median}, {"pairs_detail", units}};
}

}  // namespace

std::unique_ptr<SplitExperiment> registrationExperiment(const RegistrationExperimentOptions& options) {
  return std::make_unique<RegistrationExperiment>(options);
}

std::string formatRegistrationExperiment(const nlohmann::json& r) {
  std::ostringstream s;
  char line[900];
  std::snprintf(line, sizeof line,
                "%d sick360 scan pairs %.1f m apart on met (seed %llu), initial guess off by %.2f m / %.1f deg (sigma), voxels %.2f m\n"
                "  within %.2f m and %.1f deg of the truth: %d/%d (%.0f %%); of the %d the localizer would accept (not degenerate): %.0f %%\n"
                "  translation error median %.4f m (p95 %.4f m) from %.3f m; rotation error median %.4f deg (p95 %.4f deg)\n"
                "  pairs with a true overlap of 50 %% or more: %d, translation error p95 %.4f m, rotation error p95 %.4f deg; "
                "of 30 %% or more: %d, within the bounds above: %.0f %%\n"
                "  covariance: NEES mean %.2f, median %.2f over the accepted pairs (6 when consistent); inflation %.1f, consistent at %.1f\n"
                "  condition number median %.0f; ICP time median %.1f ms\n",
                r["scanned"].get<int>(), r["baseline_m"].get<double>(), static_cast<unsigned long long>(r["seed"].get<std::uint64_t>()),
                r["init_error_m"].get<double>(), r["init_error_deg"].get<double>(), r["voxel_m"].get<double>(),
                r["good_translation_m"].get<double>(), r["good_rotation_deg"].get<double>(), r["good"].get<int>(), r["scanned"].get<int>(),
                100 * r["good_rate"].get<double>(), r["constrained"].get<int>(), 100 * r["good_rate_constrained"].get<double>(),
                r["translation_error_m_median"].get<double>(), r["translation_error_m_p95"].get<double>(),
                r["initial_translation_error_m_median"].get<double>(), r["rotation_error_deg_median"].get<double>(),
                r["rotation_error_deg_p95"].get<double>(), r["pairs_overlap_50"].get<int>(), r["translation_error_m_p95_overlap_50"].get<double>(),
                r["rotation_error_deg_p95_overlap_50"].get<double>(), r["pairs_overlap_30"].get<int>(), 100 * r["good_rate_overlap_30"].get<double>(),
                r["nees_mean"].get<double>(), r["nees_median"].get<double>(),
                r["covariance_inflation"].get<double>(), r["consistent_inflation"].get<double>(), r["condition_number_median"].get<double>(),
                r["time_ms_median"].get<double>());
  s << line;
  return s.str();
}

}  // namespace itmnav::experiments
