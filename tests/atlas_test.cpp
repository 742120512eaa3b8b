// The Atlas (issue 17, first part): the store, relation fusion, chains, derived poses, queries
// and the refusals that keep a database intact.
#include <gtest/gtest.h>
#include <sqlite3.h>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <functional>
#include <limits>
#include <random>

#include "itmnav/atlas/atlas.h"
#include "itmnav/core/errors.h"
#include "itmnav/core/geometry.h"
#include "test_util.h"

namespace itmnav::atlas {
namespace {

namespace fs = std::filesystem;

PoseWithCovariance relation(double x, double y, double yaw_rad, double variance) {
  return withDiagonalCovariance(makePose(Point(x, y, 0), yaw_rad), Tangent6::Constant(variance));
}


MapRecord scanMap(double x0, double y0, double size = 10) {
  MapRecord m;
  m.kind = "scan";
  m.sensor = "sick360";
  m.bounds = SiteBounds{x0, x0 + size, y0, y0 + size};
  m.payload = "payload of a scan at " + std::to_string(x0) + "," + std::to_string(y0);
  return m;
}

TEST(AtlasFusion, TwoTranslationsFuseByTheirInformation) {
  // Hand-computed: 1 m with variance 1 and 3 m with variance 3 give (1/1 + 3/3) / (1/1 + 1/3)
  // = 1.5 m, variance 1 / (1 + 1/3) = 0.75.
  const PoseWithCovariance a = relation(1, 0, 0, 1), b = relation(3, 0, 0, 3);
  const PoseWithCovariance f = fuseRelations({a, b});
  EXPECT_NEAR(f.pose.translation().x(), 1.5, 1e-12);
  EXPECT_NEAR(f.pose.translation().y(), 0, 1e-12);
  EXPECT_NEAR(f.covariance(0, 0), 0.75, 1e-12);
  EXPECT_NEAR(f.covariance(5, 5), 0.75, 1e-12);
  // Agreeing estimates: the pose is theirs, the variance halves.
  const PoseWithCovariance g = fuseRelations({relation(2, 1, 0.3, 0.04), relation(2, 1, 0.3, 0.04)});
  EXPECT_NEAR((g.pose.matrix() - makePose(Point(2, 1, 0), 0.3).matrix()).norm(), 0, 1e-12);
  EXPECT_NEAR(g.covariance(3, 3), 0.02, 1e-12);
  EXPECT_THROW(fuseRelations({}), InvalidArgument);
  EXPECT_THROW(fuseRelations({relation(1, 0, 0, 0)}), InvalidArgument);  // not positive definite
}

TEST(AtlasChains, DijkstraAgreesWithBruteForceOnRandomGraphs) {
  std::mt19937 rng(7);
  for (int trial = 0; trial < 40; ++trial) {
    const int n = 7;
    std::vector<GraphEdge> edges;
    for (int a = 0; a < n; ++a)
      for (int b = a + 1; b < n; ++b)
        if (std::uniform_real_distribution<>(0, 1)(rng) < 0.4) {
          edges.push_back({a, b, relation(1, 0, 0.1, std::uniform_real_distribution<>(0.01, 1)(rng))});
        }
    // Brute force: every simple path from 0 to n-1.
    double best = std::numeric_limits<double>::infinity();
    std::vector<bool> seen(n, false);
    std::function<void(int, double)> walk = [&](int at, double cost) {
      if (at == n - 1) return void(best = std::min(best, cost));
      seen[at] = true;
      for (const auto& e : edges) {
        const int next = e.from == at ? e.to : e.to == at ? e.from : -1;
        if (next >= 0 && !seen[next]) walk(next, cost + edgeCost(e.relation.covariance));
      }
      seen[at] = false;
    };
    walk(0, 0);
    const auto chain = chainSearch(edges, 0, n - 1);
    if (!std::isfinite(best)) {
      EXPECT_FALSE(chain) << "trial " << trial;
      continue;
    }
    ASSERT_TRUE(chain) << "trial " << trial;
    EXPECT_NEAR(chain->cost, best, 1e-12) << "trial " << trial;
    EXPECT_EQ(chain->maps.front(), 0);
    EXPECT_EQ(chain->maps.back(), n - 1);
  }
}

TEST(AtlasChains, AnyMapIdsAndBulkLoadingGiveTheSameChains) {
  // The graph indexes small ids directly and hashes the rest: the same random graph under dense
  // ids, under negative and huge ones, loaded edge by edge or in one go, gives the same chains.
  std::mt19937 rng(11);
  const int n = 300;
  std::vector<RelationGraph::KeyedEdge> dense;
  for (int a = 0; a < n; ++a)
    for (int k = 0; k < 3; ++k) {
      const int b = std::uniform_int_distribution<>(0, n - 1)(rng);
      if (b != a) dense.push_back({a, b, std::uniform_real_distribution<>(0.01, 1)(rng), static_cast<long long>(dense.size())});
    }
  const auto sparse_id = [](long long id) { return id % 3 == 0 ? -1000003 * id - 7 : id * 1000000007LL + (1LL << 50); };
  std::vector<RelationGraph::KeyedEdge> sparse = dense, mixed = dense;
  for (auto& e : sparse) e.from = sparse_id(e.from), e.to = sparse_id(e.to);
  const auto mixedId = [&](long long id) { return id % 2 ? sparse_id(id) : id; };
  for (auto& e : mixed) e.from = mixedId(e.from), e.to = mixedId(e.to);
  RelationGraph bulk_dense, bulk_sparse, bulk_mixed, one_by_one;
  bulk_dense.setEdgesByKey(dense);
  bulk_sparse.setEdgesByKey(sparse);
  bulk_mixed.setEdgesByKey(mixed);
  for (const auto& e : sparse) one_by_one.setEdgeByKey(e.from, e.to, e.cost, e.key);
  const auto relation_of = [](long long key) { return relation(1 + 0.001 * key, 0, 0.01, 0.1); };
  for (int q = 0; q < 200; ++q) {
    const long long a = std::uniform_int_distribution<>(0, n - 1)(rng), b = std::uniform_int_distribution<>(0, n - 1)(rng);
    const auto reference = bulk_dense.chain(a, b, relation_of);
    for (const auto& [graph, id] : {std::pair<const RelationGraph*, std::function<long long(long long)>>{&bulk_sparse, sparse_id},
                                    {&bulk_mixed, mixedId}, {&one_by_one, sparse_id}}) {
      const auto other = graph->chain(id(a), id(b), relation_of);
      ASSERT_EQ(reference.has_value(), other.has_value()) << a << " -> " << b;
      if (!reference) continue;
      EXPECT_EQ(reference->cost, other->cost);
      ASSERT_EQ(reference->maps.size(), other->maps.size());
      for (std::size_t i = 0; i < reference->maps.size(); ++i) EXPECT_EQ(id(reference->maps[i]), other->maps[i]);
    }
  }
  EXPECT_FALSE(bulk_dense.chain(0, n + 5, relation_of));  // an id the graph does not hold
  EXPECT_FALSE(bulk_sparse.chain(sparse_id(0), 12345, relation_of));
}

TEST(AtlasChains, TheFlatIndexFindsWhatItHoldsAndNothingElse) {
  FlatIndex<long long> index;
  std::mt19937_64 rng(3);
  std::vector<long long> keys;
  for (int i = 0; i < 50000; ++i) keys.push_back(static_cast<long long>(rng()) >> (i % 40));
  std::sort(keys.begin(), keys.end());
  keys.erase(std::unique(keys.begin(), keys.end()), keys.end());
  for (std::size_t i = 0; i < keys.size(); ++i) EXPECT_TRUE(index.emplace(keys[i], static_cast<int>(i)).second);
  EXPECT_EQ(index.size(), keys.size());
  for (std::size_t i = 0; i < keys.size(); ++i) {
    EXPECT_EQ(index.find(keys[i]), static_cast<int>(i));
    EXPECT_EQ(index.emplace(keys[i], 7).first, static_cast<int>(i));  // already there: kept
  }
  int strays = 0;
  for (int i = 0; i < 20000; ++i) {
    const long long probe = static_cast<long long>(rng());
    if (!std::binary_search(keys.begin(), keys.end(), probe) && index.find(probe) != -1) ++strays;
  }
  EXPECT_EQ(strays, 0);
}

TEST(AtlasStore, PosesAndCovariancesRoundTripBitForBit) {
  test::TempDir dir;
  Atlas atlas = Atlas::create(dir.file("a.db"));
  const long long a = atlas.addMap(scanMap(0, 0)), b = atlas.addMap(scanMap(5, 0));
  Relation r;
  r.from = a;
  r.to = b;
  r.relative.pose = makePose(Point(5.123456789012345, -0.1, 0.02), 0.123456789);
  r.relative.pose.linear() = r.relative.pose.linear() * so3Exp(Vector(0.01, -0.02, 0.003));
  Matrix6 m = Matrix6::Random();
  r.relative.covariance = m * m.transpose() + Matrix6::Identity() * 1e-3;
  r.source = "icp";
  r.fitness = 0.93;
  r.inlier_rmse_m = 0.021;
  const long long id = atlas.addRelation(r);
  Atlas again = Atlas::open(dir.file("a.db"));
  const auto stored = again.relations(a, b);
  ASSERT_EQ(stored.size(), 1u);
  EXPECT_EQ(stored[0].id, id);
  EXPECT_TRUE((stored[0].relative.pose.matrix().array() == r.relative.pose.matrix().array()).all());
  EXPECT_TRUE((stored[0].relative.covariance.array() == r.relative.covariance.array()).all());
  EXPECT_EQ(*stored[0].fitness, 0.93);
  EXPECT_EQ(again.map(b).payload, scanMap(5, 0).payload);
}

TEST(AtlasStore, EveryRelationIsKeptAndTheBestFusesTheActiveOnes) {
  test::TempDir dir;
  Atlas atlas = Atlas::create(dir.file("a.db"));
  const long long a = atlas.addMap(scanMap(0, 0)), b = atlas.addMap(scanMap(5, 0));
  const Relation odo = makeRelation(a, b, relation(1, 0, 0, 1), "odometry");
  const Relation icp = makeRelation(b, a, relation(-3, 0, 0, 3), "icp");  // stored the other way round
  const long long r1 = atlas.addRelation(odo);
  atlas.addRelation(icp);
  auto best = atlas.bestRelation(a, b);
  ASSERT_TRUE(best);
  EXPECT_NEAR(best->pose.translation().x(), 1.5, 1e-9);
  atlas.disableRelation(r1);
  best = atlas.bestRelation(a, b);
  EXPECT_NEAR(best->pose.translation().x(), 3, 1e-9);
  EXPECT_EQ(atlas.relations(a, b).size(), 2u);  // disabled, not deleted
  EXPECT_THROW(atlas.disableRelation(r1), InvalidArgument);
}

TEST(AtlasStore, ImprovingARelationDeepInAChainMovesTheDerivedPose) {
  test::TempDir dir;
  Atlas atlas = Atlas::create(dir.file("a.db"));
  std::vector<long long> ids;
  for (int k = 0; k < 5; ++k) ids.push_back(atlas.addMap(scanMap(4.0 * k, 0)));
  std::vector<long long> rel;
  for (int k = 0; k + 1 < 5; ++k) rel.push_back(atlas.addRelation(makeRelation(ids[k], ids[k + 1], relation(4, 0, 0, 0.01), "odometry")));
  const auto before = atlas.pose(ids[4]);
  ASSERT_TRUE(before);
  EXPECT_EQ(before->anchor, ids[0]);
  EXPECT_NEAR(before->chain.relation.pose.translation().x(), 16, 1e-9);
  EXPECT_NEAR(before->chain.relation.covariance(0, 0), 0.04, 1e-9);  // four relations of 0.01
  const Relation better = makeRelation(ids[1], ids[2], relation(4.5, 0, 0, 0.0001), "icp");
  atlas.supersedeRelation(rel[1], better);
  const auto after = atlas.pose(ids[4]);
  EXPECT_NEAR(after->chain.relation.pose.translation().x(), 16.5, 1e-9);
  EXPECT_LT(after->chain.relation.covariance(0, 0), before->chain.relation.covariance(0, 0));
  const auto kept = atlas.relations(ids[1], ids[2]);
  ASSERT_EQ(kept.size(), 2u);
  EXPECT_EQ(kept[0].status, RelationStatus::superseded);
  EXPECT_EQ(*kept[0].superseded_by, kept[1].id);
  EXPECT_EQ(atlas.neighbours(ids[2]), (std::vector<long long>{ids[1], ids[3]}));
}

TEST(AtlasStore, CoveringQueriesAgreeWithBruteForceOnTenThousandMaps) {
  test::TempDir dir;
  Atlas atlas = Atlas::create(dir.file("a.db"));
  std::mt19937 rng(3);
  std::uniform_real_distribution<> at(-500, 500), size(0.5, 40);
  std::vector<MapRecord> maps;
  for (int k = 0; k < 10000; ++k) {
    MapRecord m = scanMap(at(rng), at(rng), size(rng));
    m.payload.clear();
    maps.push_back(m);
  }
  const auto ids = atlas.addMaps(maps);
  for (int q = 0; q < 200; ++q) {
    const double x = at(rng), y = at(rng);
    std::vector<long long> brute;
    for (std::size_t k = 0; k < maps.size(); ++k)
      if (maps[k].bounds->contains(x, y)) brute.push_back(ids[k]);
    EXPECT_EQ(atlas.mapsCovering(x, y), brute) << x << ", " << y;
  }
  // A point exactly on a box's edge counts (the R*Tree's float rounding must not drop it).
  EXPECT_EQ(atlas.mapsCovering(maps[0].bounds->max_x, maps[0].bounds->min_y).front() <= ids[0], true);
}

TEST(AtlasStore, ForeignNewerDamagedAndChangedFilesAreRefusedUntouched) {
  test::TempDir dir;
  {
    Atlas atlas = Atlas::create(dir.file("a.db"));
    test::writeText(dir.file("scan.bin"), "the scan's bytes");
    MapRecord m = scanMap(0, 0);
    m.payload.clear();
    m.payload_path = "scan.bin";
    const long long id = atlas.addMap(m);
    EXPECT_EQ(atlas.map(id).payload, "the scan's bytes");
    test::writeText(dir.file("scan.bin"), "the scan's bytes, edited");
    try {
      atlas.map(id);
      FAIL() << "a changed payload was read";
    } catch (const ParseError& e) {
      EXPECT_NE(std::string(e.what()).find("scan.bin"), std::string::npos) << e.what();
      EXPECT_NE(std::string(e.what()).find("SHA-256"), std::string::npos) << e.what();
    }
  }
  EXPECT_THROW(Atlas::create(dir.file("a.db")), FileError);  // never replaces a database
  // A database from a newer itmnav: refused, named, untouched.
  fs::copy_file(dir.file("a.db"), dir.file("newer.db"));
  {
    sqlite3* db = nullptr;
    ASSERT_EQ(sqlite3_open(dir.file("newer.db").c_str(), &db), SQLITE_OK);
    ASSERT_EQ(sqlite3_exec(db, "PRAGMA user_version = 99", nullptr, nullptr, nullptr), SQLITE_OK);
    sqlite3_close(db);
  }
  const std::string newer = test::readText(dir.file("newer.db"));
  try {
    Atlas::open(dir.file("newer.db"));
    FAIL() << "a newer schema was opened";
  } catch (const FileError& e) {
    EXPECT_NE(std::string(e.what()).find("newer.db"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("schema version 99"), std::string::npos) << e.what();
  }
  EXPECT_EQ(test::readText(dir.file("newer.db")), newer);
  test::writeText(dir.file("notes.txt"), "not a database at all");
  EXPECT_THROW(Atlas::open(dir.file("notes.txt")), FileError);
  EXPECT_EQ(test::readText(dir.file("notes.txt")), "not a database at all");
  // Truncated: the header is there, the pages are not.
  const std::string whole = test::readText(dir.file("a.db"));
  test::writeText(dir.file("cut.db"), whole.substr(0, 2000));
  EXPECT_THROW(Atlas::open(dir.file("cut.db")), FileError);
  EXPECT_EQ(test::readText(dir.file("cut.db")), whole.substr(0, 2000));
}

}  // namespace
}  // namespace itmnav::atlas
