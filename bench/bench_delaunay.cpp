// The general 2D Delaunay (terrain/delaunay_2d.h, exact predicates) against CGAL 5.5's
// Delaunay_triangulation_2 (Epick: filtered exact predicates, spatially sorted insertion) on the
// same points in the same run, from 100 k to 4 M points: the scaling curve of issue 19.
// Two inputs per size, both in (azimuth, elevation) with a 4:1 aspect (a 360 x 90 degree scan),
// in shuffled order (an unorganized export):
//   grid     - exact fixed angular steps: every cell's four corners co-circular
//   jittered - the same steps with +-0.3 step of noise (a real terrestrial scanner's directions)
// Usage: bench_delaunay [--sizes 100000,400000,1000000,4000000] [--runs 3] [--json FILE]
// Prints the median wall time of each (1 thread: both are serial), the ratio CGAL / ours and
// ours in ns per n log2 n. GPL CGAL is linked into this benchmark only.
// The heap is the CLI's (one arena, large blocks advised for huge pages: apps/itmnav/heap.h), for
// ours and CGAL alike, as in bench_terrain_peers: `itmnav mesh` triangulates under it. Under
// glibc's default heap every million-point run faults in its arrays afresh, 4 KB at a time
// (measured 2026-12-24: ours 666 ms, CGAL 864 ms at 1 M jittered points; under this heap 386
// and 533).
#include <CGAL/Delaunay_triangulation_2.h>
#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <functional>
#include <random>
#include <sstream>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "bench_timing.h"
#include "heap.h"

#include "itmnav/terrain/delaunay_2d.h"

using namespace itmnav;

namespace {

using bench::medianMs;

std::vector<Eigen::Vector2d> scanDirections(std::size_t n, bool jitter, double step) {
  const auto rows = static_cast<std::size_t>(std::max(2.0, std::round(std::sqrt(n / 4.0))));
  const std::size_t cols = (n + rows - 1) / rows;
  std::mt19937_64 rng(20261219 + n + (jitter ? 1 : 0));
  std::uniform_real_distribution<double> u(-0.3, 0.3);
  std::vector<Eigen::Vector2d> p;
  p.reserve(rows * cols);
  for (std::size_t r = 0; r < rows; ++r)
    for (std::size_t c = 0; c < cols && p.size() < n; ++c)
      p.emplace_back((c + (jitter ? u(rng) : 0.0)) * step, (r + (jitter ? u(rng) : 0.0)) * step);
  std::shuffle(p.begin(), p.end(), rng);
  return p;
}

}  // namespace

int main(int argc, char** argv) {
  itmnav::cli::tuneHeap();  // the CLI's heap, for both (see above)
  std::vector<std::size_t> sizes = {100000, 400000, 1000000, 4000000};
  int runs = 3;
  std::string json_path;
  for (int i = 1; i < argc; ++i) {
    if (!std::strcmp(argv[i], "--runs") && i + 1 < argc) {
      runs = std::max(1, std::atoi(argv[++i]));
    } else if (!std::strcmp(argv[i], "--json") && i + 1 < argc) {
      json_path = argv[++i];
    } else if (!std::strcmp(argv[i], "--sizes") && i + 1 < argc) {
      sizes.clear();
      std::stringstream ss(argv[++i]);
      for (std::string item; std::getline(ss, item, ',');) sizes.push_back(std::stoull(item));
    } else {
      std::fprintf(stderr, "usage: bench_delaunay [--sizes N,N,...] [--runs R] [--json FILE]\n");
      return 2;
    }
  }
  using K = CGAL::Exact_predicates_inexact_constructions_kernel;
  nlohmann::json out = nlohmann::json::array();
  std::printf("general Delaunay, 1 thread each, median of %d, the CLI's heap for both\n", runs);
  std::printf("%-9s %9s %11s %11s %9s %14s %11s\n", "input", "points", "ours ms", "CGAL ms", "CGAL/ours", "ours ns/nlogn", "triangles");
  for (bool jitter : {false, true}) {
    for (std::size_t n : sizes) {
      const double step = 0.25 * M_PI / 180;  // a quarter degree
      const auto pts = scanDirections(n, jitter, step);
      std::size_t ours_tris = 0, cgal_tris = 0;
      const double quantum = jitter ? step / 1000 : step / 4;
      const double ours = medianMs(runs, [&] { ours_tris = terrain::delaunay2d(pts, quantum).triangles.size(); });
      std::vector<K::Point_2> cp;
      cp.reserve(pts.size());
      for (const auto& p : pts) cp.emplace_back(p.x(), p.y());
      const double cgal = medianMs(runs, [&] {
        CGAL::Delaunay_triangulation_2<K> dt(cp.begin(), cp.end());
        cgal_tris = dt.number_of_faces();
      });
      const double nlogn = double(pts.size()) * std::log2(double(pts.size()));
      std::printf("%-9s %9zu %11.1f %11.1f %8.2fx %14.1f %11zu", jitter ? "jittered" : "grid", pts.size(), ours, cgal, cgal / ours,
                  ours * 1e6 / nlogn, ours_tris);
      // Ours snaps to a lattice (exact predicates): a nearly collinear hull point may change sides.
      if (ours_tris != cgal_tris) std::printf("  (CGAL %zu)", cgal_tris);
      std::printf("\n");
      std::fflush(stdout);
      out.push_back({{"input", jitter ? "jittered" : "grid"}, {"points", pts.size()}, {"ours_ms", ours}, {"cgal_ms", cgal},
                     {"cgal_over_ours", cgal / ours}, {"ours_ns_per_nlogn", ours * 1e6 / nlogn}, {"ours_triangles", ours_tris},
                     {"cgal_triangles", cgal_tris}, {"runs", runs}, {"threads", 1}});
    }
  }
  if (!json_path.empty()) std::ofstream(json_path) << out.dump(2) << "\n";
  return 0;
}
