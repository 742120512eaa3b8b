#include "itmnav/terrain/polar_triangulation.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <cstdint>
#include <limits>

#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>

#include "itmnav/core/errors.h"
#include "itmnav/core/geometry.h"
#include "itmnav/terrain/delaunay_2d.h"
#include "grid_recovery.h"
#include "radix_sort.h"

namespace itmnav::terrain {
namespace {

struct Direction {
  double az, el, range;
  int sample;
  float intensity;
};

enum class Returns { nearest, last, strongest };

Returns parseReturns(const std::string& name) {
  if (name == "all-nearest" || name == "first") return Returns::nearest;
  if (name == "last") return Returns::last;
  if (name == "strongest") return Returns::strongest;
  throw InvalidArgument("triangulation.returns '" + name + "': expected first, last, strongest or all-nearest");
}

/// Whether return `s` replaces `d` in its direction.
bool replaces(const PolarSample& s, const Direction& d, Returns rule) {
  switch (rule) {
    case Returns::nearest: return s.range < d.range;
    case Returns::last: return s.range > d.range;
    case Returns::strongest: return s.intensity > d.intensity || (s.intensity == d.intensity && s.range < d.range);
  }
  return false;
}

/// One return per direction, chosen by `rule` (see TriangulationOptions::returns), in the order
/// of each direction's first return. The returns are sorted by direction (then index), so a
/// direction's returns are met in their own order, as a pass over the scan would meet them; a
/// hash map of a million directions took four times as long (its every access a cache miss).
std::vector<Direction> uniqueDirections(const PolarScan& scan, double quantum, Returns rule, std::size_t& merged) {
  struct Keyed {
    std::uint64_t key;
    std::uint32_t sample;
  };
  const std::size_t n = scan.samples.size();
  std::vector<Keyed> keyed(n);
  std::vector<char> valid(n);  // a return at all: a range > 0
  tbb::parallel_for(tbb::blocked_range<std::size_t>(0, n, 4096), [&](const tbb::blocked_range<std::size_t>& r) {
    for (std::size_t i = r.begin(); i != r.end(); ++i) {
      const auto& s = scan.samples[i];
      valid[i] = s.range > 0 && std::isfinite(s.range);
      if (!valid[i]) continue;
      const auto qa = static_cast<std::uint64_t>(std::llround(wrapTwoPi(s.azimuth) / quantum));
      const auto qe = static_cast<std::uint64_t>(std::llround((s.elevation + M_PI) / quantum));
      keyed[i] = {(qa << 32) ^ qe, static_cast<std::uint32_t>(i)};
    }
  });
  std::size_t kept = 0;
  for (std::size_t i = 0; i < n; ++i)
    if (valid[i]) keyed[kept++] = keyed[i];
  keyed.resize(kept);
  // By key, then sample: the samples are in increasing order and the sort is stable.
  detail::radixSort(keyed, [](const Keyed& k) { return k.key; });
  // Per direction, at its first return: the return chosen (-1 elsewhere).
  std::vector<std::int32_t> chosen(n, -1);
  for (std::size_t g = 0; g < kept;) {
    std::size_t e = g + 1;
    while (e < kept && keyed[e].key == keyed[g].key) ++e;
    const std::uint32_t first = keyed[g].sample;
    std::uint32_t best = first;
    for (std::size_t k = g + 1; k < e; ++k) {
      const PolarSample& later = scan.samples[keyed[k].sample];
      const PolarSample& now = scan.samples[best];
      if (replaces(later, {now.azimuth, now.elevation, now.range, 0, now.intensity}, rule)) best = keyed[k].sample;
    }
    merged += e - g - 1;
    chosen[first] = static_cast<std::int32_t>(best);
    g = e;
  }
  std::vector<Direction> out;
  out.reserve(n);
  for (std::size_t i = 0; i < n; ++i) {
    if (chosen[i] < 0) continue;
    const auto& s = scan.samples[static_cast<std::size_t>(chosen[i])];
    out.push_back({wrapTwoPi(s.azimuth), s.elevation, s.range, chosen[i], s.intensity});
  }
  return out;
}

PolarMesh makeVertices(const PolarScan& scan, const std::vector<Direction>& dirs) {
  PolarMesh m;
  m.sensor_pose = scan.sensor_pose;
  const std::size_t n = dirs.size();
  m.mesh.vertices.resize(n);
  m.azimuth.resize(n);
  m.elevation.resize(n);
  m.range.resize(n);
  m.sample.resize(n);
  tbb::parallel_for(tbb::blocked_range<std::size_t>(0, n, 4096), [&](const tbb::blocked_range<std::size_t>& r) {
    for (std::size_t i = r.begin(); i != r.end(); ++i) {
      const Direction& d = dirs[i];
      m.mesh.vertices[i] = d.range * polarDirection(d.az, d.el);
      m.azimuth[i] = d.az;
      m.elevation[i] = d.el;
      m.range[i] = d.range;
      m.sample[i] = d.sample;
    }
  });
  return m;
}

/// Twice the signed area of (a, b, c) in (azimuth, elevation), azimuths unwrapped about a's.
double paramOrient(const PolarMesh& m, int a, int b, int c) {
  const double ab = wrapPi(m.azimuth[b] - m.azimuth[a]), ac = wrapPi(m.azimuth[c] - m.azimuth[a]);
  const double eb = m.elevation[b] - m.elevation[a], ec = m.elevation[c] - m.elevation[a];
  return ab * ec - eb * ac;
}

/// Appends (a, b, c) to `out` clockwise in (azimuth, elevation), i.e. with its normal facing the sensor.
void addFacingSensor(const PolarMesh& m, int a, int b, int c, std::vector<Triangle>& out) {
  if (paramOrient(m, a, b, c) > 0) std::swap(b, c);
  out.emplace_back(a, b, c);
}

// ---------------------------------------------------------------------------------------------
// Grid path: rows of constant elevation, columns of constant azimuth step (rows may be shifted
// by whole columns, as Ouster's staggered beams are). O(n).

/// An Ouster frame of 128 x 2048 with one return in 60 still passes; an absurd grid does not.
constexpr double kMaxGridCellsPerReturn = 64;
constexpr double kGridCellsAlwaysAllowed = 1 << 20;

struct GridLayout {
  int rows = 0, cols = 0;      // cols after de-staggering (wider than the scan's when not a full turn)
  bool full_turn = false;
  std::vector<int> cell;       // rows*cols -> direction index or -1
};

/// Each direction's cell in a declared grid of R x C: the sensor's (an organized scan's rows and
/// columns) or one recovered from a point list.
struct GridCells {
  int rows = 0, cols = 0;
  std::vector<int> row, col;  ///< per direction
};

GridCells sensorCells(const PolarScan& scan, const std::vector<Direction>& dirs) {
  GridCells cells{scan.rows, scan.cols, std::vector<int>(dirs.size()), std::vector<int>(dirs.size())};
  for (std::size_t i = 0; i < dirs.size(); ++i) {
    const PolarSample& s = scan.samples[static_cast<std::size_t>(dirs[i].sample)];
    cells.row[i] = s.row;
    cells.col[i] = s.col;
  }
  return cells;
}

bool buildGrid(const GridCells& declared, const std::vector<Direction>& dirs, GridLayout& g, std::string& why) {
  const int R = declared.rows, C = declared.cols;
  // Work bounded by the returns, not by the declared grid: a grid far emptier than any real
  // sensor's (a 30,000 x 30,000 grid for 9 returns) is meshed as unorganized instead.
  const double cells = static_cast<double>(R) * C;
  if (cells > kMaxGridCellsPerReturn * static_cast<double>(dirs.size()) + kGridCellsAlwaysAllowed) {
    return why = "the declared " + std::to_string(R) + "x" + std::to_string(C) + " grid has more than " +
                 std::to_string(static_cast<int>(kMaxGridCellsPerReturn)) + " cells per return", false;
  }
  std::vector<int> raw(static_cast<std::size_t>(R) * C, -1);
  for (std::size_t i = 0; i < dirs.size(); ++i) {
    const int row = declared.row[i], col = declared.col[i];
    if (row < 0 || row >= R || col < 0 || col >= C) return why = "a sample has no valid row/col", false;
    int& slot = raw[static_cast<std::size_t>(row) * C + col];
    if (slot < 0 || dirs[i].range < dirs[slot].range) slot = static_cast<int>(i);
  }
  // Azimuth step from adjacent cells of a row.
  std::vector<double> steps;
  for (int r = 0; r < R; ++r) {
    for (int c = 0; c + 1 < C; ++c) {
      const int a = raw[static_cast<std::size_t>(r) * C + c], b = raw[static_cast<std::size_t>(r) * C + c + 1];
      if (a >= 0 && b >= 0) steps.push_back(wrapPi(dirs[b].az - dirs[a].az));
    }
  }
  if (steps.size() < 2) return why = "too few adjacent returns to find the azimuth step", false;
  std::nth_element(steps.begin(), steps.begin() + steps.size() / 2, steps.end());
  const double step = steps[steps.size() / 2];
  if (std::abs(step) < 1e-9) return why = "zero azimuth step", false;
  g.full_turn = std::abs(C * std::abs(step) - 2 * M_PI) < 0.5 * std::abs(step);
  // Rows: constant elevation, strictly ordered.
  std::vector<double> row_el(R, std::nan(""));
  for (int r = 0; r < R; ++r) {
    double lo = 1e9, hi = -1e9;
    for (int c = 0; c < C; ++c) {
      const int i = raw[static_cast<std::size_t>(r) * C + c];
      if (i < 0) continue;
      lo = std::min(lo, dirs[i].el);
      hi = std::max(hi, dirs[i].el);
    }
    if (hi < lo) continue;
    row_el[r] = 0.5 * (lo + hi);
    if (hi - lo > 1e-4 + 0.01 * std::abs(step)) return why = "elevation varies along row " + std::to_string(r), false;
  }
  double el_step = 0;
  int prev = -1;
  for (int r = 0; r < R; ++r) {
    if (std::isnan(row_el[r])) continue;
    if (prev >= 0) {
      const double d = row_el[r] - row_el[prev];
      if (d == 0 || (el_step != 0 && (d > 0) != (el_step > 0))) return why = "row elevations are not monotonic", false;
      el_step = d;
    }
    prev = r;
  }
  // Rows: azimuth strictly monotonic along the columns, about one step per column.
  for (int r = 0; r < R; ++r) {
    int last = -1;
    for (int c = 0; c < C; ++c) {
      const int i = raw[static_cast<std::size_t>(r) * C + c];
      if (i < 0) continue;
      if (last >= 0) {
        const int k = raw[static_cast<std::size_t>(r) * C + last];
        const double d = wrapPi(dirs[i].az - dirs[k].az) / step;  // in steps, > 0 when monotonic
        const int gap = c - last;
        if (gap * std::abs(step) < M_PI && !(d > 0.5 * gap && d < 1.5 * gap)) {
          return why = "row " + std::to_string(r) + " does not advance one azimuth step per column", false;
        }
      }
      last = c;
    }
  }
  // De-stagger: shift each row by whole columns so columns line up (Ouster beams sit at
  // different azimuth offsets). Each row's shift is found against the previous row.
  std::vector<int> shift(R, 0);
  int min_shift = 0, max_shift = 0, prev_row = -1;
  for (int r = 0; r < R; ++r) {
    if (std::isnan(row_el[r])) continue;
    if (prev_row >= 0) {
      std::vector<double> offsets;
      for (int c = 0; c < C; ++c) {
        const int a = raw[static_cast<std::size_t>(r) * C + c], b = raw[static_cast<std::size_t>(prev_row) * C + c];
        if (a >= 0 && b >= 0) offsets.push_back(wrapPi(dirs[a].az - dirs[b].az));
      }
      shift[r] = shift[prev_row];
      if (!offsets.empty()) {  // rows with no column in common are not connected anyway
        std::nth_element(offsets.begin(), offsets.begin() + offsets.size() / 2, offsets.end());
        // Whole steps only (towards zero): a VLP-16's firing order staggers lasers by about
        // half a step, which is no reason to shift.
        shift[r] += static_cast<int>(std::trunc(offsets[offsets.size() / 2] / step));
      }
    }
    min_shift = std::min(min_shift, shift[r]);
    max_shift = std::max(max_shift, shift[r]);
    prev_row = r;
  }
  g.rows = R;
  g.cols = g.full_turn ? C : C + max_shift - min_shift;
  g.cell.assign(static_cast<std::size_t>(g.rows) * g.cols, -1);
  for (int r = 0; r < R; ++r) {
    for (int c = 0; c < C; ++c) {
      const int i = raw[static_cast<std::size_t>(r) * C + c];
      if (i < 0) continue;
      const int cc = g.full_turn ? ((c + shift[r]) % C + C) % C : c + shift[r] - min_shift;
      g.cell[static_cast<std::size_t>(r) * g.cols + cc] = i;
    }
  }
  // Adjacent rows: after de-staggering, cells of a column within one step of each other (quads
  // stay simple whatever the skew, since rows are monotonic; this keeps them well shaped).
  prev_row = -1;
  for (int r = 0; r < g.rows; ++r) {
    if (std::isnan(row_el[r])) continue;
    if (prev_row >= 0) {
      for (int c = 0; c < g.cols; ++c) {
        const int a = g.cell[static_cast<std::size_t>(r) * g.cols + c], b = g.cell[static_cast<std::size_t>(prev_row) * g.cols + c];
        if (a >= 0 && b >= 0 && std::abs(wrapPi(dirs[a].az - dirs[b].az)) > std::abs(step)) {
          return why = "rows " + std::to_string(prev_row) + " and " + std::to_string(r) + " are not aligned in azimuth at column " + std::to_string(c), false;
        }
      }
    }
    prev_row = r;
  }
  return true;
}

void triangulateGrid(PolarMesh& m, const GridLayout& g) {
  const int col_quads = g.full_turn ? g.cols : g.cols - 1;
  auto at = [&](int r, int c) { return g.cell[static_cast<std::size_t>(r) * g.cols + (c % g.cols)]; };
  // Each row of quads on its own (in parallel), the rows' triangles then joined in order.
  const int quad_rows = std::max(0, g.rows - 1);
  std::vector<std::vector<Triangle>> by_row(static_cast<std::size_t>(quad_rows));
  tbb::parallel_for(0, quad_rows, [&](int r) {
    std::vector<Triangle>& out = by_row[static_cast<std::size_t>(r)];
    for (int c = 0; c < col_quads; ++c) {
      const int a = at(r, c), b = at(r, c + 1), cc = at(r + 1, c + 1), d = at(r + 1, c);
      const int valid = (a >= 0) + (b >= 0) + (cc >= 0) + (d >= 0);
      if (valid < 3) continue;
      if (valid == 3) {
        int t[3], k = 0;
        for (int v : {a, b, cc, d}) if (v >= 0) t[k++] = v;
        addFacingSensor(m, t[0], t[1], t[2], out);
        continue;
      }
      // Both diagonals: keep the valid one; of two valid ones the Delaunay one in (az, el),
      // and on a tie (a regular grid is co-circular) the shorter in 3D.
      const double s1 = paramOrient(m, a, b, cc), s2 = paramOrient(m, a, cc, d);
      const double s3 = paramOrient(m, a, b, d), s4 = paramOrient(m, b, cc, d);
      const bool ac_ok = s1 * s2 > 0, bd_ok = s3 * s4 > 0;
      bool use_ac = ac_ok;
      if (ac_ok && bd_ok) {
        const double len_ac = (m.mesh.vertices[a] - m.mesh.vertices[cc]).squaredNorm();
        const double len_bd = (m.mesh.vertices[b] - m.mesh.vertices[d]).squaredNorm();
        // In-circle of d against (a, b, c) in the parameter plane, oriented.
        const double ax = 0, ay = 0;
        const double bx = wrapPi(m.azimuth[b] - m.azimuth[a]), by = m.elevation[b] - m.elevation[a];
        const double cx = wrapPi(m.azimuth[cc] - m.azimuth[a]), cy = m.elevation[cc] - m.elevation[a];
        const double dx = wrapPi(m.azimuth[d] - m.azimuth[a]), dy = m.elevation[d] - m.elevation[a];
        auto lift = [](double x, double y) { return x * x + y * y; };
        const double adx = ax - dx, ady = ay - dy, bdx = bx - dx, bdy = by - dy, cdx = cx - dx, cdy = cy - dy;
        double det = lift(adx, ady) * (bdx * cdy - bdy * cdx) - lift(bdx, bdy) * (adx * cdy - ady * cdx) +
                     lift(cdx, cdy) * (adx * bdy - ady * bdx);
        if (s1 < 0) det = -det;
        const double scale = std::pow(lift(bx, by) + lift(cx, cy) + lift(dx, dy), 2);
        if (std::abs(det) <= 1e-9 * scale) use_ac = len_ac <= len_bd;
        else use_ac = det < 0;  // d outside circle(a, b, c): diagonal a-c is Delaunay
      }
      if (use_ac) {
        addFacingSensor(m, a, b, cc, out);
        addFacingSensor(m, a, cc, d, out);
      } else if (bd_ok) {
        addFacingSensor(m, a, b, d, out);
        addFacingSensor(m, b, cc, d, out);
      }
    }
  });
  std::size_t total = 0;
  for (const auto& row : by_row) total += row.size();
  m.mesh.triangles.reserve(total);
  for (const auto& row : by_row) m.mesh.triangles.insert(m.mesh.triangles.end(), row.begin(), row.end());
}

// ---------------------------------------------------------------------------------------------
// General path: Delaunay of (azimuth, elevation). A 360 degree scan gets ghost copies of the
// first azimuth band appended past 2*pi; of the duplicated triangles only those whose centroid
// lies in [band/2, 2*pi + band/2) are kept, so the seam is closed exactly once.

bool coversFullTurn(const std::vector<Direction>& dirs) {
  if (dirs.size() < 3) return false;
  // Any azimuth gap narrower than this is bridged by triangles that the filters judge.
  constexpr double kMaxGap = 15.0 * M_PI / 180;
  // The widest gap between azimuths without sorting them (a million-point scan's sort took
  // 60 ms): n - 1 equal buckets over [lo, hi] (a gap of at least their width exists, so the
  // widest lies between two buckets), each keeping its least and greatest azimuth.
  double lo = dirs[0].az, hi = lo;
  for (const auto& d : dirs) lo = std::min(lo, d.az), hi = std::max(hi, d.az);
  double gap = lo + 2 * M_PI - hi;  // across the turn's seam
  if (gap >= kMaxGap) return false;
  const std::size_t buckets = dirs.size() - 1;
  const double scale = hi > lo ? static_cast<double>(buckets) / (hi - lo) : 0;
  constexpr double kInf = std::numeric_limits<double>::infinity();
  std::vector<double> least(buckets + 1, kInf), most(buckets + 1, -kInf);
  for (const auto& d : dirs) {
    const auto b = std::min(buckets, static_cast<std::size_t>((d.az - lo) * scale));
    least[b] = std::min(least[b], d.az);
    most[b] = std::max(most[b], d.az);
  }
  double previous = most[0];
  for (std::size_t b = 1; b <= buckets; ++b) {
    if (least[b] > most[b]) continue;  // empty
    gap = std::max(gap, least[b] - previous);
    previous = most[b];
  }
  return gap < kMaxGap;
}

/// Interiors of two parameter-space triangles overlap (shared edges/vertices only touch).
bool overlaps(const std::array<Eigen::Vector2d, 3>& a, const std::array<Eigen::Vector2d, 3>& b) {
  for (const auto* t : {&a, &b}) {
    for (int k = 0; k < 3; ++k) {
      const Eigen::Vector2d e = (*t)[(k + 1) % 3] - (*t)[k];
      const Eigen::Vector2d n(-e.y(), e.x());
      double amin = 1e300, amax = -1e300, bmin = 1e300, bmax = -1e300;
      for (const auto& p : a) amin = std::min(amin, n.dot(p)), amax = std::max(amax, n.dot(p));
      for (const auto& p : b) bmin = std::min(bmin, n.dot(p)), bmax = std::max(bmax, n.dot(p));
      const double eps = 1e-9 * n.squaredNorm();
      if (amax <= bmin + eps || bmax <= amin + eps) return false;
    }
  }
  return true;
}

void triangulateGeneral(PolarMesh& m, double quantum) {
  const std::size_t n = m.vertexCount();
  // Exact integer lattice, the ghost copy exactly one turn further, ties broken by the owning
  // vertex: both sides of the seam triangulate alike.
  const auto turn = std::llround(2 * M_PI / quantum);
  std::vector<Eigen::Vector2d> pts;
  std::vector<int> owner;
  pts.reserve(n + n / 8);
  owner.reserve(n + n / 8);
  auto lattice = [&](std::size_t i) {
    return Eigen::Vector2d(double(std::llround(m.azimuth[i] / quantum)),
                           double(std::llround((m.elevation[i] + M_PI / 2) / quantum)));
  };
  for (std::size_t i = 0; i < n; ++i) {
    pts.push_back(lattice(i));
    owner.push_back(static_cast<int>(i));
  }
  const double band = 10.0 * M_PI / 180;
  if (m.full_turn) {
    for (std::size_t i = 0; i < n; ++i) {
      if (m.azimuth[i] < band) {
        pts.push_back(lattice(i) + Eigen::Vector2d(double(turn), 0));
        owner.push_back(static_cast<int>(i));
      }
    }
  }
  Delaunay2dResult dt = delaunay2d(pts, 1.0, owner);
  const double to_rad = quantum;
  // Each triangle kept (in the owners' numbering, in place) or not, in parallel; then the kept
  // ones in order.
  enum : std::uint8_t { kDropped, kKept, kKeptNearSeam };
  std::vector<std::uint8_t> kind(dt.triangles.size());
  tbb::parallel_for(tbb::blocked_range<std::size_t>(0, dt.triangles.size(), 16384), [&](const tbb::blocked_range<std::size_t>& r) {
    for (std::size_t i = r.begin(); i != r.end(); ++i) {
      Triangle& t = dt.triangles[i];
      kind[i] = kDropped;
      if (m.full_turn) {
        const double x0 = pts[t[0]].x() * to_rad, x1 = pts[t[1]].x() * to_rad, x2 = pts[t[2]].x() * to_rad;
        const double centroid = (x0 + x1 + x2) / 3;
        if (centroid < 0.5 * band || centroid >= 2 * M_PI + 0.5 * band) continue;
        // Triangles wider than half the ghost band depend on points outside it: not seamless.
        if (std::max({x0, x1, x2}) - std::min({x0, x1, x2}) > 0.5 * band) continue;
      }
      const int a = owner[t[0]], b = owner[t[1]], c = owner[t[2]];
      if (a == b || b == c || a == c) continue;
      kind[i] = m.full_turn && std::abs(wrapPi(m.azimuth[a] - 0.5 * band)) < 0.3 * band ? kKeptNearSeam : kKept;
      t = Triangle(a, c, b);  // Delaunay gives counter-clockwise; reversed, the normal faces the sensor
    }
  });
  std::vector<int> near_seam;
  m.mesh.triangles.reserve(dt.triangles.size());
  for (std::size_t i = 0; i < dt.triangles.size(); ++i) {
    if (kind[i] == kDropped) continue;
    if (kind[i] == kKeptNearSeam) near_seam.push_back(static_cast<int>(m.mesh.triangles.size()));
    m.mesh.triangles.push_back(dt.triangles[i]);
  }
  if (near_seam.empty()) return;
  // Where both sides still disagree (big empty circles at the data's edge), drop the larger
  // of two overlapping triangles: a small hole, never an overlap.
  auto param = [&](int t) {
    std::array<Eigen::Vector2d, 3> p;
    const auto& tri = m.mesh.triangles[t];
    for (int k = 0; k < 3; ++k) p[k] = Eigen::Vector2d(wrapPi(m.azimuth[tri[k]] - 0.5 * band), m.elevation[tri[k]]);
    return p;
  };
  auto area = [](const std::array<Eigen::Vector2d, 3>& p) {
    return std::abs((p[1] - p[0]).x() * (p[2] - p[0]).y() - (p[1] - p[0]).y() * (p[2] - p[0]).x());
  };
  // Every pair of those triangles in index order, as if all were tested; but only pairs whose
  // boxes in the parameter plane meet can overlap, and a pair that cannot changes nothing, so
  // only those are tested (a sweep over elevation: the seam of a million-point scan holds tens
  // of thousands of triangles, and testing all pairs took 20 s).
  const std::size_t count = near_seam.size();
  std::vector<std::array<Eigen::Vector2d, 3>> params(count);
  std::vector<Eigen::Vector4d> box(count);  // azimuth min, max, elevation min, max
  for (std::size_t i = 0; i < count; ++i) {
    params[i] = param(near_seam[i]);
    const auto& q = params[i];
    box[i] << std::min({q[0].x(), q[1].x(), q[2].x()}), std::max({q[0].x(), q[1].x(), q[2].x()}),
        std::min({q[0].y(), q[1].y(), q[2].y()}), std::max({q[0].y(), q[1].y(), q[2].y()});
  }
  std::vector<std::size_t> by_elevation(count);
  for (std::size_t i = 0; i < count; ++i) by_elevation[i] = i;
  std::sort(by_elevation.begin(), by_elevation.end(), [&](std::size_t a, std::size_t b) { return box[a](2) < box[b](2) || (box[a](2) == box[b](2) && a < b); });
  std::vector<std::vector<std::size_t>> later(count);  // per triangle, the later ones whose boxes meet its own
  for (std::size_t x = 0; x < count; ++x) {
    const std::size_t i = by_elevation[x];
    for (std::size_t y = x + 1; y < count && box[by_elevation[y]](2) <= box[i](3); ++y) {
      const std::size_t j = by_elevation[y];
      if (box[j](0) > box[i](1) || box[i](0) > box[j](1)) continue;
      later[std::min(i, j)].push_back(std::max(i, j));
    }
  }
  std::vector<char> drop(m.triangleCount(), 0);
  for (std::size_t i = 0; i < count; ++i) {
    std::sort(later[i].begin(), later[i].end());
    for (std::size_t j : later[i]) {
      if (drop[near_seam[i]] || drop[near_seam[j]]) continue;
      if (overlaps(params[i], params[j])) drop[area(params[i]) >= area(params[j]) ? near_seam[i] : near_seam[j]] = 1;
    }
  }
  std::size_t w = 0;
  for (std::size_t t = 0; t < m.triangleCount(); ++t) {
    if (!drop[t]) m.mesh.triangles[w++] = m.mesh.triangles[t];
  }
  m.mesh.triangles.resize(w);
}

}  // namespace

PolarMesh triangulatePolar(const PolarScan& scan, const TriangulationOptions& options, TriangulationStats* stats) {
  if (options.method != "auto" && options.method != "grid" && options.method != "delaunay") {
    throw InvalidArgument("triangulation method must be auto, grid or delaunay, got '" + options.method + "'");
  }
  if (!(options.direction_quantum_rad > 0)) throw InvalidArgument("direction_quantum_rad must be > 0");
  TriangulationStats local;
  TriangulationStats& st = stats ? *stats : local;
  st = {};
  const Returns rule = parseReturns(options.returns);
  st.returns = options.returns;
  std::vector<Direction> dirs = uniqueDirections(scan, options.direction_quantum_rad, rule, st.duplicates_merged);
  if (dirs.empty()) throw InvalidArgument("triangulatePolar: the scan has no returns");
  std::string why;
  // A point list taken on fixed steps: its grid recovered, then the grid path as for any
  // organized scan, with the directions put in grid order (row by row) for locality.
  GridCells recovered;  // rows > 0: recovered from the point list
  if (!scan.organized() && options.method != "delaunay") {
    std::vector<double> az(dirs.size()), el(dirs.size());
    for (std::size_t i = 0; i < dirs.size(); ++i) az[i] = dirs[i].az, el[i] = dirs[i].el;
    RecoveredGrid rg;
    if (recoverGrid(az, el, rg, why)) {
      std::vector<std::uint64_t> order(dirs.size());  // (cell << 32) | direction: sorted, the grid order
      tbb::parallel_for(std::size_t{0}, dirs.size(), [&](std::size_t i) {
        const std::uint64_t cell = static_cast<std::uint64_t>(rg.row[i]) * static_cast<std::uint64_t>(rg.cols) + static_cast<std::uint64_t>(rg.col[i]);
        order[i] = cell << 32 | i;
      });
      detail::radixSort(order, [](std::uint64_t k) { return k; });
      std::vector<Direction> reordered(dirs.size());
      recovered = {rg.rows, rg.cols, std::vector<int>(dirs.size()), std::vector<int>(dirs.size())};
      tbb::parallel_for(std::size_t{0}, order.size(), [&](std::size_t i) {
        const std::size_t from = order[i] & 0xffffffffu;
        reordered[i] = dirs[from];
        recovered.row[i] = rg.row[from];
        recovered.col[i] = rg.col[from];
      });
      dirs = std::move(reordered);
      char text[256];
      std::snprintf(text, sizeof text, "%d rows x %d columns of %.4g deg%s from the point list (rows %.3g deg apart at least, %.2g deg wide at most)",
                    rg.rows, rg.cols, rg.azimuth_step * 180 / M_PI, rg.full_turn ? ", a full turn," : "", rg.min_row_gap * 180 / M_PI,
                    rg.row_spread * 180 / M_PI);
      st.grid_recovered = text;
    } else {
      why = "the scan is not organized and its grid could not be recovered: " + why;
    }
  }
  PolarMesh m = makeVertices(scan, dirs);
  GridLayout grid;
  bool grid_ok = false;
  if (options.method != "delaunay") {
    if (recovered.rows > 0) grid_ok = buildGrid(recovered, dirs, grid, why);
    else if (scan.organized()) grid_ok = buildGrid(sensorCells(scan, dirs), dirs, grid, why);
  }
  if (!grid_ok && recovered.rows > 0) st.grid_recovered += " (but the grid path refused it: " + why + ")";
  if (options.method == "grid" && !grid_ok) throw InvalidArgument("grid triangulation impossible: " + why);
  if (grid_ok) {
    st.method = "grid";
    m.full_turn = grid.full_turn;
    triangulateGrid(m, grid);
  } else {
    st.method = "delaunay";
    st.grid_rejected = why;
    m.full_turn = coversFullTurn(dirs);
    triangulateGeneral(m, options.direction_quantum_rad);
  }
  st.full_turn = m.full_turn;
  return m;
}

}  // namespace itmnav::terrain
