// Atlas queries at site scale (issue 17): "maps covering a point" and "the chain between two
// maps" on 10,000 maps and 30,000 relations. Goals: <= 1 ms and <= 10 ms. One thread (SQLite
// and the search are single-threaded). Prints medians over the runs: the queries in a process
// that keeps the Atlas open (warm), the first chain on a fresh connection (which reads every
// pair's cost from the pair_edges index, then only the chain's own relations), the chain right
// after a new relation (the graph is updated in place), and the wall time of the commands a user types (`itmnav atlas chain`, `itmnav atlas query --covering`),
// beside `itmnav --version` (the process start they all pay).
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
  std::vector<double> cold_ms, cold_longest_ms;
  constexpr int kColdRuns = 21;
  for (int k = 0; k < kColdRuns; ++k) {
    const long long a = ids[pick(rng)], b = ids[pick(rng)];
    auto t_cold = Clock::now();
    const atlas::Atlas fresh = atlas::Atlas::open(path, true);
    fresh.chain(a, b);
    cold_ms.push_back(msSince(t_cold));
    t_cold = Clock::now();
    const atlas::Atlas again = atlas::Atlas::open(path, true);
    again.chain(ids.front(), ids.back());
    cold_longest_ms.push_back(msSince(t_cold));
  }
  db.chain(ids.front(), ids.back());
  for (int q = 0; q < n_queries; ++q) {
    const long long a = ids[pick(rng)], b = ids[pick(rng)];
    const auto t = Clock::now();
    const auto c = db.chain(a, b);
    chain_ms.push_back(msSince(t));
    if (!c) std::printf("unlinked %lld %lld\n", a, b);
  }
  std::vector<double> after_write_ms;
  for (int q = 0; q < 50; ++q) {
    const int a = pick(rng), b = std::min(n_maps - 1, a + hop(rng));
    if (a == b) continue;
    atlas::Relation rel;
    rel.from = ids[a];
    rel.to = ids[b];
    rel.relative = withDiagonalCovariance(makePose(Point(2.0 * (b / 2 - a / 2), 0, 0), 0.0), Tangent6::Constant(0.005));
    rel.source = "icp";
    db.addRelation(rel);
    const auto t = Clock::now();
    db.chain(ids[pick(rng)], ids[pick(rng)]);
    after_write_ms.push_back(msSince(t));
  }
  std::printf("maps covering a point: median %.3f ms (goal 1 ms), %.1f maps per answer, %d queries\n", median(covering_ms),
              double(found) / n_queries, n_queries);
  std::printf("chain between two maps: median %.3f ms (goal 10 ms) over %d random pairs, Atlas kept open\n", median(chain_ms), n_queries);
  std::printf("chain right after a new relation: median %.3f ms over %zu writes (the graph updated in place)\n", median(after_write_ms),
              after_write_ms.size());
  std::printf("first chain on a fresh connection (open + load the graph + search + read the chain's relations): median %.1f ms "
              "(random pairs), %.1f ms (the first map to the last), %d each\n",
              median(cold_ms), median(cold_longest_ms), kColdRuns);
#ifdef ITMNAV_CLI
  auto wall = [](const std::string& command) {
    std::vector<double> ms;
    for (int k = 0; k < 7; ++k) {
      const auto t = Clock::now();
      if (std::system((command + " > /dev/null").c_str()) != 0) std::printf("failed: %s\n", command.c_str());
      ms.push_back(msSince(t));
    }
    return median(ms);
  };
  const std::string cli = ITMNAV_CLI;
  const double version = wall(cli + " --version");
  const double chain_cli = wall(cli + " atlas chain " + path + " " + std::to_string(ids[n_maps / 4]) + " " + std::to_string(ids[3 * n_maps / 4]));
  const double covering_cli = wall(cli + " atlas query " + path + " --covering 1000,0");
  std::printf("commands (wall, median of 7): itmnav atlas chain %.0f ms, itmnav atlas query --covering %.0f ms; itmnav --version %.0f ms\n",
              chain_cli, covering_cli, version);
#endif
  if (!std::getenv("ITMNAV_BENCH_KEEP")) std::filesystem::remove_all(dir); else std::printf("kept %s\n", path.c_str());
  return 0;
}
