#include <gtest/gtest.h>

#include <cmath>

#include "itmnav/experiments/decimation_table.h"

namespace itmnav {
namespace {

TEST(Experiments, DecimationTableRunsAndIsConsistent) {
  experiments::DecimationExperimentOptions o;
  o.sick_scans = 1;
  o.ilris_scans = 1;
  o.terrain.cell_m = 0.2;  // a coarse world keeps the test quick
  o.pipeline.decimation.bound = terrain::DecimationBound::points;
  const auto r = experiments::runDecimationExperiment(o);
  ASSERT_TRUE(r.contains("sick360"));
  ASSERT_TRUE(r.contains("ilris3d"));
  EXPECT_EQ(r["sick360"]["scans"], 1);
  const auto& t = r["sick360"]["targets"];
  ASSERT_EQ(t.size(), 3u);
  // More decimation never keeps more triangles; the 80 % target is reached on a sick360 scan.
  EXPECT_GE(t[0]["triangles"].get<double>(), t[1]["triangles"].get<double>());
  EXPECT_GE(t[1]["triangles"].get<double>(), t[2]["triangles"].get<double>());
  EXPECT_NEAR(t[0]["triangles_pct"].get<double>(), 80.0, 0.5);
  EXPECT_NE(experiments::formatDecimationTable(r).find("sick360 points (mean)"), std::string::npos);
}

}  // namespace
}  // namespace itmnav

#include "itmnav/experiments/filter_quality.h"

namespace itmnav {
namespace {

TEST(Experiments, FiltersRaisePrecisionAgainstTheTrueSurface) {
  experiments::FilterQualityOptions o;
  o.scans = 2;
  o.terrain.cell_m = 0.1;
  const auto r = experiments::runFilterQuality(o);
  const auto& s = r["settings"];
  ASSERT_GE(s.size(), 2u);
  const auto& defaults = s.front();
  const auto& none = s.back();  // the last setting switches every filter off
  EXPECT_DOUBLE_EQ(none["coverage"].get<double>(), 1.0);
  EXPECT_GT(defaults["precision"].get<double>(), none["precision"].get<double>() + 0.05);
  EXPECT_GT(defaults["coverage"].get<double>(), 0.8);
}

}  // namespace
}  // namespace itmnav

#include "itmnav/experiments/grid_vs_itm.h"

namespace itmnav {
namespace {

TEST(Experiments, GridVsItmMeasuresBoth) {
  experiments::GridVsItmOptions o;
  o.scans = 1;
  o.terrain.cell_m = 0.1;
  o.effective_range_m = 8;
  o.pipeline.decimation.bound = terrain::DecimationBound::points;
  const auto r = experiments::runGridVsItm(o);
  EXPECT_GT(r["itm_coverage"].get<double>(), 0.3);
  EXPECT_GT(r["grid_cells_mean"].get<double>(), 100);
  EXPECT_NEAR(r["grid_cells_mean"].get<double>(), r["itm_points_mean"].get<double>(), 2 * std::sqrt(r["itm_points_mean"].get<double>()) + 1);
  EXPECT_GT(r["fictitious_share"].get<double>(), 0.0);  // shadows and the corners beyond range
  EXPECT_LT(r["itm_error"]["rms_m"].get<double>(), 0.05);
}

}  // namespace
}  // namespace itmnav

#include <atomic>
#include <chrono>
#include <thread>

#include "itmnav/experiments/split_experiment.h"

namespace itmnav {
namespace {

/// Units that say how many units were running when they ran, and their result is their index.
class OverlapProbe : public experiments::SplitExperiment {
 public:
  int unitCount() const override { return 8; }
  nlohmann::json runUnit(int i) const override {
    const int now = ++running_;
    int seen = now;
    for (int k = 0; k < 20; ++k) {  // long enough for a second thread to start a unit beside it
      std::this_thread::sleep_for(std::chrono::milliseconds(1));
      seen = std::max(seen, running_.load());
    }
    --running_;
    return {{"index", i}, {"running_at_once", seen}};
  }
  nlohmann::json merge(const std::vector<nlohmann::json>& units) const override {
    nlohmann::json order = nlohmann::json::array();
    int most = 0;
    for (const auto& u : units) order.push_back(u["index"]), most = std::max(most, u["running_at_once"].get<int>());
    return {{"order", order}, {"most_at_once", most}};
  }
  std::string format(const nlohmann::json& r) const override { return r.dump(); }

 private:
  mutable std::atomic<int> running_{0};
};

TEST(SplitExperiment, OneAtATimeRunsEachUnitAloneAndMergesTheSameAsSideBySide) {
  const OverlapProbe probe;
  std::vector<int> progress_order;
  const nlohmann::json alone = experiments::runSplitExperiment(
      probe, [&](int, int, const nlohmann::json& unit) { progress_order.push_back(unit["index"].get<int>()); },
      experiments::UnitSchedule::one_at_a_time);
  EXPECT_EQ(alone["most_at_once"].get<int>(), 1) << alone.dump();
  EXPECT_EQ(progress_order, (std::vector<int>{0, 1, 2, 3, 4, 5, 6, 7}));
  const nlohmann::json together = experiments::runSplitExperiment(probe);
  EXPECT_EQ(together["order"], alone["order"]);  // merged in unit order either way
  if (std::thread::hardware_concurrency() < 2) GTEST_SKIP() << "one core: units cannot run side by side here";
  EXPECT_GE(together["most_at_once"].get<int>(), 2) << together.dump();
}

}  // namespace
}  // namespace itmnav
