#include "itmnav/experiments/split_experiment.h"

#include <tbb/parallel_for.h>

#include <atomic>
#include <mutex>

namespace itmnav::experiments {

nlohmann::json runSplitExperiment(const SplitExperiment& experiment, const UnitProgress& progress, UnitSchedule schedule) {
  const int n = experiment.unitCount();
  std::vector<nlohmann::json> units(static_cast<std::size_t>(n));
  std::atomic<int> done{0};
  std::mutex m;
  auto run = [&](int i) {
    units[static_cast<std::size_t>(i)] = experiment.runUnit(i);
    const int k = ++done;
    if (progress) {
      std::lock_guard<std::mutex> lock(m);
      progress(k, n, units[static_cast<std::size_t>(i)]);
    }
  };
  if (schedule == UnitSchedule::one_at_a_time) {
    for (int i = 0; i < n; ++i) run(i);
  } else {
    tbb::parallel_for(0, n, run);
  }
  return experiment.merge(units);
}

}  // namespace itmnav::experiments
