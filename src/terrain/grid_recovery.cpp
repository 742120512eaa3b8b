#include "grid_recovery.h"

#include <tbb/parallel_for.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstring>

#include "radix_sort.h"

namespace itmnav::terrain {
namespace {

constexpr int kMaxRows = 1 << 16;
/// Rows are told apart when the gap between them is this many times the widest gap inside one.
constexpr double kMinRowSeparation = 8;
/// A row's azimuth gaps must lie this close (in steps) to a whole number of steps.
constexpr double kStepTolerance = 0.2;
/// ... for this share of the gaps (a few stray returns may fall off the lattice).
constexpr double kOnLatticeShare = 0.995;

/// Sorts angles (finite doubles) by value: radix-sorted by their bits, ordered as the values
/// are (the sign bit flipped for positives, every bit for negatives). A million angles sort in
/// a fraction of the time tbb::parallel_sort takes on two threads.
void sortAngles(std::vector<double>& values) {
  detail::radixSort(values, [](double x) {
    std::uint64_t bits;
    std::memcpy(&bits, &x, sizeof bits);
    return bits >> 63 ? ~bits : bits | (std::uint64_t{1} << 63);
  });
}

std::string degrees(double rad) {
  char t[32];
  std::snprintf(t, sizeof t, "%.4g deg", rad * 180 / M_PI);
  return t;
}

}  // namespace

bool recoverGrid(const std::vector<double>& az, const std::vector<double>& el, RecoveredGrid& g, std::string& why) {
  const std::size_t n = el.size();
  if (n < 64) return why = "too few returns to find angular steps", false;
  // Rows: the widest gaps between sorted elevations, where the widest ones end and jitter begins.
  std::vector<double> sorted = el;
  sortAngles(sorted);
  auto gap = [&](std::size_t i) { return sorted[i + 1] - sorted[i]; };
  const std::size_t top = std::min<std::size_t>(n - 1, kMaxRows);
  std::vector<double> widest(n - 1);  // its first `top`: the widest gaps, widest first
  for (std::size_t i = 0; i + 1 < n; ++i) widest[i] = gap(i);
  std::nth_element(widest.begin(), widest.begin() + static_cast<std::ptrdiff_t>(top) - 1, widest.end(), std::greater<>());
  std::sort(widest.begin(), widest.begin() + static_cast<std::ptrdiff_t>(top), std::greater<>());
  std::size_t split = 0;  // rows - 1
  double best = 0;
  for (std::size_t k = 0; k + 1 < top; ++k) {
    const double ratio = widest[k] / std::max(widest[k + 1], 1e-12);
    if (widest[k] > 1e-9 && ratio > best) best = ratio, split = k + 1;
  }
  if (best < kMinRowSeparation) {
    return why = "elevations do not fall into rows (the widest gap between rows is only " + std::to_string(best) +
                 " times the widest inside one)", false;
  }
  const double threshold = std::sqrt(widest[split - 1] * std::max(widest[split], 1e-12));
  std::vector<double> bounds;  // elevations between rows, ascending
  g.row_spread = 0;
  g.min_row_gap = widest[split - 1];
  double row_lo = sorted[0];
  for (std::size_t i = 0; i + 1 < n; ++i) {
    if (gap(i) > threshold) {
      bounds.push_back(0.5 * (sorted[i] + sorted[i + 1]));
      g.row_spread = std::max(g.row_spread, sorted[i] - row_lo);
      row_lo = sorted[i + 1];
    }
  }
  g.row_spread = std::max(g.row_spread, sorted[n - 1] - row_lo);
  const int clusters = static_cast<int>(bounds.size()) + 1;
  if (static_cast<double>(n) < 3.0 * clusters) return why = std::to_string(clusters) + " elevation rows for " + std::to_string(n) + " returns: no grid", false;
  // Rows on a lattice (a constant elevation step): a row with no return at all stays an empty row
  // between its neighbours, which must not be joined across it. Rows at uneven elevations (an
  // Ouster's beams) are consecutive.
  std::vector<double> centre(static_cast<std::size_t>(clusters), 0);
  {
    std::vector<double> sum(static_cast<std::size_t>(clusters), 0);
    std::vector<std::size_t> count(static_cast<std::size_t>(clusters), 0);
    for (std::size_t i = 0, r = 0; i < n; ++i) {
      while (r < bounds.size() && sorted[i] > bounds[r]) ++r;
      sum[r] += sorted[i];
      ++count[r];
    }
    for (int r = 0; r < clusters; ++r) centre[r] = sum[r] / static_cast<double>(count[r]);
  }
  std::vector<int> lattice(static_cast<std::size_t>(clusters), 0);
  double min_gap = 1e9;
  for (int r = 1; r < clusters; ++r) min_gap = std::min(min_gap, centre[r] - centre[r - 1]);
  bool uniform = clusters > 1;
  for (int r = 1; r < clusters && uniform; ++r) {
    const double k = (centre[r] - centre[r - 1]) / min_gap;
    uniform = std::abs(k - std::round(k)) < 0.1;
    lattice[r] = lattice[r - 1] + static_cast<int>(std::lround(k));
  }
  if (!uniform) for (int r = 0; r < clusters; ++r) lattice[r] = r;
  g.rows = lattice.back() + 1;
  g.row.resize(n);
  // Each return's row: the number of bounds at or below its elevation (as upper_bound counts
  // them), looked up in a table of even elevation steps from the lowest and then corrected by
  // the few bounds between (a binary search over a thousand bounds per return took longer).
  const double el_lo = sorted.front(), el_span = sorted.back() - sorted.front();
  const std::size_t slots = 4 * bounds.size() + 1;
  std::vector<std::uint32_t> below(slots);
  for (std::size_t k = 0; k < slots; ++k)
    below[k] = static_cast<std::uint32_t>(std::upper_bound(bounds.begin(), bounds.end(), el_lo + el_span * static_cast<double>(k) / static_cast<double>(slots)) -
                                          bounds.begin());
  tbb::parallel_for(std::size_t{0}, n, [&](std::size_t i) {
    const double e = el[i];
    const double at = el_span > 0 ? (e - el_lo) / el_span * static_cast<double>(slots) : 0;
    std::size_t r = below[at > 0 ? (at < static_cast<double>(slots - 1) ? static_cast<std::size_t>(at) : slots - 1) : 0];
    while (r > 0 && bounds[r - 1] > e) --r;
    while (r < bounds.size() && bounds[r] <= e) ++r;
    g.row[i] = lattice[r];
  });
  // Each row's azimuths, sorted.
  std::vector<std::size_t> start(static_cast<std::size_t>(g.rows) + 1, 0);
  for (std::size_t i = 0; i < n; ++i) ++start[static_cast<std::size_t>(g.row[i]) + 1];
  for (int r = 0; r < g.rows; ++r) start[r + 1] += start[r];
  std::vector<double> row_az(n);
  std::vector<std::size_t> fill(start.begin(), start.end() - 1);
  for (std::size_t i = 0; i < n; ++i) row_az[fill[g.row[i]]++] = az[i];
  tbb::parallel_for(0, g.rows, [&](int r) { std::sort(row_az.begin() + start[r], row_az.begin() + start[r + 1]); });
  // The step: the median gap between neighbours in a row (most neighbours are one step apart).
  std::vector<double> steps;
  steps.reserve(n);
  for (int r = 0; r < g.rows; ++r)
    for (std::size_t i = start[r] + 1; i < start[r + 1]; ++i)
      if (row_az[i] - row_az[i - 1] > 1e-9) steps.push_back(row_az[i] - row_az[i - 1]);
  if (steps.size() < 16) return why = "too few neighbours along the rows to find the azimuth step", false;
  std::nth_element(steps.begin(), steps.begin() + static_cast<std::ptrdiff_t>(steps.size() / 2), steps.end());  // the count below needs no order
  const double step = steps[steps.size() / 2];
  std::size_t on_lattice = 0;
  for (double s : steps) {
    const double k = s / step;
    if (k > 1 - kStepTolerance && std::abs(k - std::round(k)) < kStepTolerance) ++on_lattice;
  }
  if (static_cast<double>(on_lattice) < kOnLatticeShare * static_cast<double>(steps.size())) {
    return why = "azimuths do not advance by whole steps of " + degrees(step) + " (" +
                 std::to_string(100.0 * static_cast<double>(on_lattice) / static_cast<double>(steps.size())) + " % of gaps do)", false;
  }
  g.azimuth_step = step;
  const int turn_cols = static_cast<int>(std::lround(2 * M_PI / step));
  // Where the data starts: after the widest empty arc (none of note on a full turn).
  std::vector<double> all(az);
  sortAngles(all);
  double widest_arc = all.front() + 2 * M_PI - all.back(), origin = all.front();
  for (std::size_t i = 1; i < all.size(); ++i)
    if (all[i] - all[i - 1] > widest_arc) widest_arc = all[i] - all[i - 1], origin = all[i];
  g.full_turn = widest_arc < 1.5 * step && std::abs(turn_cols * step - 2 * M_PI) < 0.5 * step;
  // Columns: whole steps from the origin, after each row's own offset (a fraction of a step).
  std::vector<double> phase(static_cast<std::size_t>(g.rows), 0);
  tbb::parallel_for(0, g.rows, [&](int r) {
    double c = 0, s = 0;
    for (std::size_t i = start[r]; i < start[r + 1]; ++i) {
      const double a = 2 * M_PI * std::fmod(row_az[i] - origin + 4 * M_PI, step) / step;
      c += std::cos(a), s += std::sin(a);
    }
    phase[r] = std::atan2(s, c) / (2 * M_PI) * step;
  });
  g.col.resize(n);
  tbb::parallel_for(std::size_t{0}, n, [&](std::size_t i) {
    double a = az[i] - origin;
    if (a < -0.5 * step) a += 2 * M_PI;
    int c = static_cast<int>(std::lround((a - phase[g.row[i]]) / step));
    if (g.full_turn) c = ((c % turn_cols) + turn_cols) % turn_cols;
    g.col[i] = std::max(c, 0);
  });
  g.cols = g.full_turn ? turn_cols : *std::max_element(g.col.begin(), g.col.end()) + 1;
  return true;
}

}  // namespace itmnav::terrain
