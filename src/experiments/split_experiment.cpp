#include "itmnav/experiments/split_experiment.h"

#include <tbb/parallel_for.h>

#include <atomic>
#include <mutex>

namespace itmnav::experiments {

nlohmann::json runSplitExperiment(const SplitExperiment& experiment, const UnitProgress& progress) {
  const int n = experiment.unitCount();
  std::vector<nlohmann::json> units(static_cast<std::size_t>(n));
  std::atomic<int> done{0};
  std::mutex m;
  tbb::parallel_for(0, n, [&](int i) {
    units[static_cast<std::size_t>(i)] = experiment.runUnit(i);
    const int k = ++done;
    if (progress) {
      std::lock_guard<std::mutex> lock(m);
      progress(k, n, units[static_cast<std::size_t>(i)]);
    }
  });
  return experiment.merge(units);
}

}  // namespace itmnav::experiments
