// The Atlas (issue 17, second part): selection policies, the graph kept up to date in place
// against one rebuilt from scratch, footprints and the exact covering test, the migration of a
// schema-1 database made by the itmnav that shipped it.
#include <gtest/gtest.h>

#include <filesystem>
#include <random>

#include "itmnav/atlas/atlas.h"
#include "itmnav/core/errors.h"
#include "itmnav/core/geometry.h"
#include "test_util.h"

namespace itmnav::atlas {
namespace {

namespace fs = std::filesystem;

PoseWithCovariance relation(double x, double variance) {
  return withDiagonalCovariance(makePose(Point(x, 0, 0), 0.0), Tangent6::Constant(variance));
}


MapRecord box(double x0, double y0, double size = 10) {
  MapRecord m;
  m.kind = "scan";
  m.bounds = SiteBounds{x0, x0 + size, y0, y0 + size};
  return m;
}

TEST(AtlasPolicy, PreferredSourcesAloneThenNewestOrFused) {
  Atlas atlas = Atlas::inMemory();
  const long long a = atlas.addMap(box(0, 0)), b = atlas.addMap(box(5, 0));
  atlas.addRelation(makeRelation(a, b, relation(1, 1), "odometry", 10));
  atlas.addRelation(makeRelation(a, b, relation(3, 3), "icp", 20));
  atlas.addRelation(makeRelation(b, a, relation(-2, 1), "icp", 30));  // stored the other way round, newest
  EXPECT_NEAR(atlas.bestRelation(a, b)->pose.translation().x(), (1 + 1 + 2) / (1 + 1 / 3.0 + 1), 1e-9);  // all fused
  RelationPolicy newest;
  newest.newest = true;
  EXPECT_NEAR(atlas.bestRelation(a, b, newest)->pose.translation().x(), 2, 1e-12);
  RelationPolicy icp_fused{{"icp"}, false};
  EXPECT_NEAR(atlas.bestRelation(a, b, icp_fused)->pose.translation().x(), (1 + 2) / (1 / 3.0 + 1), 1e-9);
  RelationPolicy operator_first{{"operator", "odometry"}, false};  // no operator: odometry alone
  EXPECT_NEAR(atlas.bestRelation(a, b, operator_first)->pose.translation().x(), 1, 1e-12);
  atlas.addRelation(makeRelation(a, b, relation(7, 100), "operator", 5));
  EXPECT_NEAR(atlas.bestRelation(a, b, operator_first)->pose.translation().x(), 7, 1e-12);  // the operator's word, however uncertain
  // Chains and poses follow the policy they are asked under; each policy keeps its own graph.
  EXPECT_NEAR(atlas.pose(b, operator_first)->chain.relation.pose.translation().x(), 7, 1e-12);
  EXPECT_NEAR(atlas.pose(b, newest)->chain.relation.pose.translation().x(), 2, 1e-12);
  EXPECT_EQ(operator_first.name(), "prefer=operator,odometry;fuse");
  EXPECT_EQ(RelationPolicy{}.name(), "fuse");
}

TEST(AtlasPolicy, AReaderSeesWhatAnotherConnectionWroteAfterItsLastChain) {
  // Each chain reads from one snapshot, which ends with it: a reader kept open sees relations
  // and maps another connection commits afterwards, under every policy.
  test::TempDir dir;
  Atlas writer = Atlas::create(dir.file("a.db"));
  const long long a = writer.addMap(box(0, 0)), b = writer.addMap(box(5, 0)), c = writer.addMap(box(10, 0));
  writer.addRelation(makeRelation(a, b, relation(1, 0.1), "odometry", 10));
  const Atlas reader = Atlas::open(dir.file("a.db"), true);
  RelationPolicy newest;
  newest.newest = true;
  for (const RelationPolicy& policy : {RelationPolicy{}, newest}) {
    ASSERT_TRUE(reader.chain(a, b, policy)) << policy.name();
    EXPECT_FALSE(reader.chain(a, c, policy)) << policy.name();
  }
  writer.addRelation(makeRelation(b, c, relation(2, 0.1), "icp", 20));
  for (const RelationPolicy& policy : {RelationPolicy{}, newest}) {
    const auto chain = reader.chain(a, c, policy);
    ASSERT_TRUE(chain) << policy.name();
    EXPECT_NEAR(chain->relation.pose.translation().x(), 3, 1e-12) << policy.name();
  }
  const long long d = writer.addMap(box(15, 0));
  writer.addRelation(makeRelation(c, d, relation(4, 0.1), "icp", 30));
  ASSERT_TRUE(reader.chain(a, d));
  EXPECT_NEAR(reader.chain(a, d)->relation.pose.translation().x(), 7, 1e-12);
}

TEST(AtlasPolicy, TheGraphKeptUpToDateAgreesWithOneBuiltAfresh) {
  test::TempDir dir;
  Atlas atlas = Atlas::create(dir.file("a.db"));
  std::vector<long long> ids;
  for (int k = 0; k < 40; ++k) ids.push_back(atlas.addMap(box(k, 0)));
  std::mt19937 rng(11);
  std::uniform_int_distribution<int> pick(0, 39);
  std::uniform_real_distribution<double> variance(0.001, 1);
  const char* sources[] = {"odometry", "icp", "operator"};
  std::vector<long long> active;
  for (int step = 0; step < 150; ++step) {
    const int a = pick(rng), b = pick(rng), what = pick(rng) % 10;
    if (what == 0 && !active.empty()) {
      const std::size_t k = static_cast<std::size_t>(pick(rng)) % active.size();
      atlas.disableRelation(active[k]);
      active.erase(active.begin() + static_cast<long>(k));
    } else if (a != b) {
      active.push_back(atlas.addRelation(makeRelation(ids[a], ids[b], relation(b - a + variance(rng) - 0.5, variance(rng)), sources[step % 3], step)));
    }
    for (const RelationPolicy& policy : {RelationPolicy{}, RelationPolicy{{"operator"}, true}}) {
      const long long from = ids[pick(rng)], to = ids[pick(rng)];
      const auto kept = atlas.chain(from, to, policy);  // the graph of earlier steps, updated
      const auto fresh = Atlas::open(dir.file("a.db"), true).chain(from, to, policy);
      ASSERT_EQ(kept.has_value(), fresh.has_value()) << "step " << step;
      if (!kept) continue;
      EXPECT_EQ(kept->maps, fresh->maps) << "step " << step;
      EXPECT_NEAR(kept->cost, fresh->cost, 1e-12) << "step " << step;
      EXPECT_NEAR((kept->relation.pose.matrix() - fresh->relation.pose.matrix()).norm(), 0, 1e-9) << "step " << step;
    }
  }
}

TEST(AtlasFootprint, TheRingsOfAMeshCoverWhatItsTrianglesCover) {
  // A 3 x 3 grid of unit squares with the middle one missing: an outline and a hole.
  TriangleMesh mesh;
  for (int y = 0; y <= 3; ++y)
    for (int x = 0; x <= 3; ++x) mesh.vertices.emplace_back(x, y, 0.1 * x);
  for (int y = 0; y < 3; ++y)
    for (int x = 0; x < 3; ++x) {
      if (x == 1 && y == 1) continue;
      const int v = y * 4 + x;
      mesh.triangles.push_back({v, v + 1, v + 5});
      mesh.triangles.push_back({v, v + 5, v + 4});
    }
  const Pose placed = makePose(Point(100, 50, 0), M_PI / 2);
  const Footprint f = meshFootprint(mesh, placed);
  EXPECT_EQ(f.rings.size(), 2u);
  std::mt19937 rng(5);
  std::uniform_real_distribution<double> at(-0.5, 3.5);
  for (int k = 0; k < 2000; ++k) {
    const double x = at(rng), y = at(rng);
    const bool inside = x > 0 && x < 3 && y > 0 && y < 3 && !(x > 1 && x < 2 && y > 1 && y < 2);
    if (std::abs(x - std::round(x)) < 1e-9 || std::abs(y - std::round(y)) < 1e-9) continue;  // on an edge
    const Point p = placed * Point(x, y, 0);
    EXPECT_EQ(f.contains(p.x(), p.y()), inside) << x << ", " << y;
  }
  EXPECT_EQ(Footprint::fromBytes(f.toBytes()).rings, f.rings);
  EXPECT_THROW(Footprint::fromBytes(f.toBytes().substr(0, 20)), InvalidArgument);
}

TEST(AtlasFootprint, CoveringQueriesTestTheFootprintNotOnlyTheBounds) {
  Atlas atlas = Atlas::inMemory();
  // A triangle's footprint inside its box; a map without a footprint stands on its box.
  MapRecord tri = box(0, 0, 10);
  tri.footprint.rings = {{{{0, 0}}, {{10, 0}}, {{0, 10}}}};
  const long long t = atlas.addMap(tri), plain = atlas.addMap(box(0, 0, 10));
  EXPECT_EQ(atlas.mapsCovering(2, 2), (std::vector<long long>{t, plain}));
  EXPECT_EQ(atlas.mapsCovering(8, 8), (std::vector<long long>{plain}));  // in the box, not on the triangle
  EXPECT_EQ(atlas.map(t).footprint.rings, tri.footprint.rings);
  // Moved by a better pose: the R*Tree and the footprint follow.
  atlas.place(t, SiteBounds{20, 30, 0, 10}, Footprint{{{{{20, 0}}, {{30, 0}}, {{20, 10}}}}});
  EXPECT_EQ(atlas.mapsCovering(22, 2), (std::vector<long long>{t}));
  EXPECT_EQ(atlas.mapsCovering(2, 2), (std::vector<long long>{plain}));
  MapRecord bad = box(0, 0);
  bad.footprint.rings = {{{{0, 0}}, {{1, 0}}}};
  EXPECT_THROW(atlas.addMap(bad), InvalidArgument);
}

TEST(AtlasSchema, ADatabaseOfSchemaOneOpensUpgradedWithEverythingInIt) {
  const fs::path fixture = fs::path(ITMNAV_SOURCE_DIR) / "tests/data/atlas_schema1.db";  // made by itmnav 0.1 (schema 1)
  test::TempDir dir;
  const std::string db = dir.file("old.db");
  fs::copy_file(fixture, db);
  try {
    Atlas::open(db, true);
    FAIL() << "an older schema was opened read-only";
  } catch (const FileError& e) {
    EXPECT_NE(std::string(e.what()).find("older schema (version 1)"), std::string::npos) << e.what();
  }
  {
    Atlas atlas = Atlas::open(db);  // upgrades
    EXPECT_EQ(atlas.integrityCheck(), "ok");
    const auto maps = atlas.maps();
    ASSERT_EQ(maps.size(), 2u);
    EXPECT_EQ(maps[0].sensor, "sick360");
    EXPECT_EQ(maps[1].time, 200);
    EXPECT_TRUE(maps[0].footprint.empty());
    EXPECT_EQ(atlas.map(1).payload.substr(0, 10), "# grid 2 2");  // SHA-256 still checks
    const auto relations = atlas.relations(1, 2);
    ASSERT_EQ(relations.size(), 2u);
    EXPECT_EQ(relations[1].source, "icp");
    EXPECT_EQ(relations[1].relative.covariance(3, 3), 0.02);
    const auto pose = atlas.pose(2);
    ASSERT_TRUE(pose);
    EXPECT_NEAR(pose->chain.relation.pose.translation().x(), (2.0 / 0.01 + 2.1 / 0.02) / (1 / 0.01 + 1 / 0.02), 1e-9);
    MapRecord m = box(0, 0);
    m.footprint = boxFootprint(0, 10, 0, 10);
    atlas.addMap(m);  // a schema-2 map in the upgraded file
  }
  const Atlas again = Atlas::open(db, true);
  EXPECT_EQ(again.maps().size(), 3u);
  EXPECT_FALSE(again.maps().back().footprint.empty());
}

}  // namespace
}  // namespace itmnav::atlas
