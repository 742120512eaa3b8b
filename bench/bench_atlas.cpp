// Atlas queries at site scale (issue 17): "maps covering a point" and "the chain between two
// maps" on 10,000 maps and 30,000 relations. Goals: <= 1 ms and <= 10 ms. One thread (SQLite
// and the search are single-threaded). Prints medians over the runs.
//
// Usage: bench_atlas [--maps N] [--relations M] [--queries Q]
#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <unistd.h>
#include <filesystem>
#include <random>
#include <string>
#include <vector>

#include "itmnav/atlas/atlas.h"
#include "itmnav/core/geometry.h"

namespace {

using Clock = std::chrono::steady_clock;
double msSince(Clock::time_point t) { return std::chrono::duration<double, std::milli>(Clock::now() - t).count(); }
double median(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  return v.empty() ? 0 : v[v.size() / 2];
}

}  // namespace

int main(int argc, char** argv) {
  using namespace itmnav;
  int n_maps = 10000, n_relations = 30000, n_queries = 200;
  for (int i = 1; i + 1 < argc; i += 2) {
    if (!std::strcmp(argv[i], "--maps")) n_maps = std::stoi(argv[i + 1]);
    if (!std::strcmp(argv[i], "--relations")) n_relations = std::stoi(argv[i + 1]);
    if (!std::strcmp(argv[i], "--queries")) n_queries = std::stoi(argv[i + 1]);
  }
  const auto dir = std::filesystem::temp_directory_path() / ("itmnav_bench_atlas_" + std::to_string(::getpid()));
  std::filesystem::create_directories(dir);
  const std::string path = (dir / "site.db").string();
  std::mt19937 rng(1);
  // Maps along a 2 km traverse, a scan every 2 m with 30 m of extent, as a rover's would be.
  const auto t_fill = Clock::now();
  atlas::Atlas db = atlas::Atlas::create(path);
  std::vector<atlas::MapRecord> maps;
  for (int k = 0; k < n_maps; ++k) {
    atlas::MapRecord m;
    m.kind = k % 2 ? "itm" : "scan";
    const double x = 2.0 * (k / 2), y = 50 * std::sin(x / 300);
    m.bounds = atlas::SiteBounds{x - 15, x + 15, y - 15, y + 15};
    m.payload = std::string(64, 'p');
    maps.push_back(std::move(m));
  }
  const auto ids = db.addMaps(std::move(maps));
  std::uniform_int_distribution<int> pick(0, n_maps - 1), hop(1, 6);
  for (int r = 0; r < n_relations; ++r) {
    const int a = r < n_maps - 1 ? r : pick(rng);
    const int b = std::min(n_maps - 1, a + hop(rng));
    if (a == b) continue;
    atlas::Relation rel;
    rel.from = ids[a];
    rel.to = ids[b];
    rel.relative = withDiagonalCovariance(makePose(Point(2.0 * (b / 2 - a / 2), 0, 0), 0.0), Tangent6::Constant(0.01 + 0.001 * hop(rng)));
    rel.source = r % 3 ? "odometry" : "icp";
    db.addRelation(rel);
  }
  std::printf("atlas: %d maps, %zu relations written in %.1f s (synchronous=FULL, one transaction per relation)\n", n_maps,
              db.allRelations().size(), msSince(t_fill) / 1000);
  std::uniform_real_distribution<double> along(0, 2.0 * (n_maps / 2));
  std::vector<double> covering_ms, chain_ms;
  std::size_t found = 0;
  for (int q = 0; q < n_queries; ++q) {
    const double x = along(rng), y = 50 * std::sin(x / 300);
    const auto t = Clock::now();
    found += db.mapsCovering(x, y).size();
    covering_ms.push_back(msSince(t));
  }
  const auto t_cold = Clock::now();
  db.chain(ids.front(), ids.back());
  const double cold_ms = msSince(t_cold);
  for (int q = 0; q < n_queries; ++q) {
    const long long a = ids[pick(rng)], b = ids[pick(rng)];
    const auto t = Clock::now();
    const auto c = db.chain(a, b);
    chain_ms.push_back(msSince(t));
    if (!c) std::printf("unlinked %lld %lld\n", a, b);
  }
  std::printf("maps covering a point: median %.3f ms (goal 1 ms), %.1f maps per answer, %d queries\n", median(covering_ms),
              double(found) / n_queries, n_queries);
  std::printf("chain between two maps: median %.3f ms (goal 10 ms) over %d random pairs; the first after a write %.1f ms "
              "(loads and fuses every relation)\n",
              median(chain_ms), n_queries, cold_ms);
  if (!std::getenv("ITMNAV_BENCH_KEEP")) std::filesystem::remove_all(dir); else std::printf("kept %s\n", path.c_str());
  return 0;
}
