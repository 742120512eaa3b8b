// Summary statistics shared by the experiments (internal).
#pragma once

#include <algorithm>
#include <cmath>
#include <vector>

namespace itmnav::experiments {

struct Stats {
  double mean = 0, std = 0, median = 0, p95 = 0;
};

/// Mean, sample standard deviation, median and 95th percentile (linear between the order
/// statistics, as numpy's default); zeros for an empty list.
inline Stats stats(std::vector<double> v) {
  Stats s;
  if (v.empty()) return s;
  for (double x : v) s.mean += x;
  s.mean /= double(v.size());
  for (double x : v) s.std += (x - s.mean) * (x - s.mean);
  s.std = v.size() > 1 ? std::sqrt(s.std / double(v.size() - 1)) : 0.0;
  std::sort(v.begin(), v.end());
  s.median = v.size() % 2 ? v[v.size() / 2] : 0.5 * (v[v.size() / 2 - 1] + v[v.size() / 2]);
  const double rank = 0.95 * double(v.size() - 1);
  const std::size_t lo = static_cast<std::size_t>(std::floor(rank)), hi = std::min(lo + 1, v.size() - 1);
  s.p95 = v[lo] + (rank - double(lo)) * (v[hi] - v[lo]);
  return s;
}

}  // namespace itmnav::experiments
