// The Atlas under stress (issue 17): a writer killed mid-batch loses nothing it committed, and
// readers keep working (never "database is locked", never half a map) while a writer inserts.
#include <gtest/gtest.h>
#include <sqlite3.h>
#include <sys/wait.h>
#include <unistd.h>

#include <atomic>
#include <mutex>
#include <csignal>
#include <random>
#include <set>
#include <thread>

#include "itmnav/atlas/atlas.h"
#include "itmnav/core/errors.h"
#include "itmnav/core/geometry.h"
#include "test_util.h"

namespace itmnav::atlas {
namespace {

MapRecord numberedMap(int k) {
  MapRecord m;
  m.kind = "scan";
  m.bounds = SiteBounds{double(k), k + 10.0, 0, 10};
  m.payload = std::string(2000 + k % 100, static_cast<char>('a' + k % 26));
  return m;
}

std::string integrity(const std::string& path) {
  sqlite3* db = nullptr;
  if (sqlite3_open_v2(path.c_str(), &db, SQLITE_OPEN_READONLY, nullptr) != SQLITE_OK) return "cannot open";
  std::string verdict;
  sqlite3_exec(
      db, "PRAGMA integrity_check",
      [](void* out, int, char** values, char**) {
        *static_cast<std::string*>(out) += values[0] ? values[0] : "";
        return 0;
      },
      &verdict, nullptr);
  sqlite3_close(db);
  return verdict;
}

TEST(AtlasReliability, AWriterKilledMidBatchLosesNoCommittedMapOrRelation) {
  test::TempDir dir;
  const std::string path = dir.file("site.db");
  Atlas::create(path);
  std::mt19937 rng(5);
  for (int round = 0; round < 20; ++round) {
    int pipe_fd[2];
    ASSERT_EQ(pipe(pipe_fd), 0);
    const pid_t child = fork();
    ASSERT_GE(child, 0);
    if (child == 0) {  // the writer: a map and a relation per transaction, each id reported once committed
      close(pipe_fd[0]);
      try {
        Atlas db = Atlas::open(path);
        const auto existing = db.maps();
        long long previous = existing.empty() ? db.addMap(numberedMap(0)) : existing.back().id;
        for (int k = 1;; ++k) {
          const long long id = db.addMap(numberedMap(k));
          Relation r;
          r.from = previous;
          r.to = id;
          r.relative = withDiagonalCovariance(makePose(Point(1, 0, 0), 0), Tangent6::Constant(0.01));
          r.source = "odometry";
          const long long rel = db.addRelation(r);
          const long long report[2] = {id, rel};
          if (write(pipe_fd[1], report, sizeof report) != sizeof report) _exit(2);
          previous = id;
        }
      } catch (...) {
        _exit(3);
      }
    }
    close(pipe_fd[1]);
    usleep(std::uniform_int_distribution<int>(20000, 300000)(rng));
    ::kill(child, SIGKILL);
    int status = 0;
    waitpid(child, &status, 0);
    ASSERT_TRUE(WIFSIGNALED(status)) << "the writer ended by itself (status " << status << ")";
    std::set<long long> maps_committed, relations_committed;
    long long report[2];
    while (read(pipe_fd[0], report, sizeof report) == sizeof report) {
      maps_committed.insert(report[0]);
      relations_committed.insert(report[1]);
    }
    close(pipe_fd[0]);
    ASSERT_EQ(integrity(path), "ok") << "after kill " << round;
    const Atlas db = Atlas::open(path, true);
    std::set<long long> maps_stored, relations_stored;
    for (const auto& m : db.maps()) maps_stored.insert(m.id);
    for (const auto& r : db.allRelations()) relations_stored.insert(r.id);
    for (long long id : maps_committed) EXPECT_TRUE(maps_stored.count(id)) << "map " << id << " lost at kill " << round;
    for (long long id : relations_committed) EXPECT_TRUE(relations_stored.count(id)) << "relation " << id << " lost at kill " << round;
    for (long long id : maps_committed) EXPECT_FALSE(db.map(id).payload.empty()) << "map " << id;  // SHA-256 checked too
  }
}

TEST(AtlasReliability, ReadersNeverSeeHalfAMapNorALockWhileAWriterInserts) {
  test::TempDir dir;
  const std::string path = dir.file("site.db");
  Atlas::create(path).addMap(numberedMap(0));
  std::atomic<bool> writing{true};
  std::atomic<int> reads{0}, failures{0};
  std::string first_failure;
  std::mutex failure_mutex;
  auto reader = [&] {
    try {
      const Atlas db = Atlas::open(path, true);
      while (writing) {
        for (long long id : db.mapsCovering(5, 5)) {
          const MapRecord m = db.map(id);  // payload checked against its SHA-256
          if (m.payload.empty() || !m.bounds) throw Error("map " + std::to_string(id) + " without its payload or bounds");
        }
        ++reads;
      }
    } catch (const std::exception& e) {
      std::lock_guard<std::mutex> lock(failure_mutex);
      if (failures++ == 0) first_failure = e.what();
    }
  };
  std::thread r1(reader), r2(reader);
  {
    Atlas db = Atlas::open(path);
    for (int k = 1; k <= 1000; ++k) db.addMap(numberedMap(k % 5));
  }
  writing = false;
  r1.join();
  r2.join();
  EXPECT_EQ(failures.load(), 0) << first_failure;
  EXPECT_GT(reads.load(), 10);
  EXPECT_EQ(Atlas::open(path, true).maps().size(), 1001u);
}

}  // namespace
}  // namespace itmnav::atlas
