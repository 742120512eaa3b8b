// An experiment as independent units, so that one process, a workstation's cores or a cluster's
// job array can run it and give the same result: the units are drawn from the options alone
// (every process that builds the experiment from the same options draws the same units), each
// unit's result is plain JSON (doubles round-trip exactly), and merge() turns the units' results,
// in unit order, into the experiment's result. runSplitExperiment is the one-process path that
// `itmnav experiment ...` takes; `itmnav campaign` runs the units wherever and merges them.
#pragma once

#include <functional>
#include <memory>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

namespace itmnav::experiments {

class SplitExperiment {
 public:
  virtual ~SplitExperiment() = default;
  /// Known from the options alone (no world is built to answer it).
  virtual int unitCount() const = 0;
  /// Runs unit `i` in [0, unitCount()). Thread-safe: units run concurrently. Shared set-up (a
  /// world, a ray caster, the drawn start/goal pairs) is built once, on the first call.
  virtual nlohmann::json runUnit(int i) const = 0;
  /// The experiment's result from every unit's result, in unit order.
  virtual nlohmann::json merge(const std::vector<nlohmann::json>& units) const = 0;
  /// The table `itmnav experiment ...` prints for a result.
  virtual std::string format(const nlohmann::json& result) const = 0;
  /// One line for a finished unit's progress report; empty: count only.
  virtual std::string describeUnit(const nlohmann::json& unit) const { (void)unit; return {}; }
};

using UnitProgress = std::function<void(int done, int total, const nlohmann::json& unit)>;

/// How runSplitExperiment runs the units.
enum class UnitSchedule {
  side_by_side,   ///< in parallel (TBB): the most units per hour
  one_at_a_time,  ///< in order, each with every thread: each unit's own times are then those of it alone
};

/// Every unit in this process, then merge().
nlohmann::json runSplitExperiment(const SplitExperiment& experiment, const UnitProgress& progress = {},
                                  UnitSchedule schedule = UnitSchedule::side_by_side);

}  // namespace itmnav::experiments
