// Staged outputs (issue 16): a folder is replaced whole or not at all, never one holding files
// its command does not write; a world's files carry one id that readers check.
#include <gtest/gtest.h>

#include <atomic>
#include <filesystem>
#include <thread>
#include <vector>

#include "itmnav/core/errors.h"
#include "itmnav/io/atomic_file.h"
#include "itmnav/io/ply.h"
#include "itmnav/sim/terrain.h"
#include "itmnav/sim/world_io.h"
#include "test_util.h"

namespace itmnav {
namespace {

namespace fs = std::filesystem;

bool ours(const std::string& name) { return name == "a.txt" || name == "b.txt"; }

TEST(StagedFolder, ReplacesTheOldFolderWholeAndLeavesNoTemporary) {
  test::TempDir dir;
  const fs::path target = dir.path() / "out";
  fs::create_directory(target);
  test::writeText((target / "a.txt").string(), "old a");
  test::writeText((target / "b.txt").string(), "old b");
  {
    io::StagedFolder folder(target, ours);
    test::writeText((folder.path() / "a.txt").string(), "new a");
    EXPECT_EQ(test::readText((target / "a.txt").string()), "old a");  // untouched until commit
    folder.commit();
  }
  EXPECT_EQ(test::readText((target / "a.txt").string()), "new a");
  EXPECT_FALSE(fs::exists(target / "b.txt"));  // the old folder's files go with it: no stale file
  EXPECT_EQ(std::distance(fs::directory_iterator(dir.path()), fs::directory_iterator()), 1);
}

TEST(WritableChecks, ThreadsCheckingOneFolderAtOnceAreAllAnswered) {
  // Missions run side by side write into one --missions-dir: each checks it first. Probed under
  // the process id alone, one of two at once was refused ("File exists").
  test::TempDir dir;
  std::atomic<int> refused{0};
  std::vector<std::thread> threads;
  for (int t = 0; t < 8; ++t)
    threads.emplace_back([&, t] {
      for (int i = 0; i < 200; ++i) {
        try {
          io::requireWritableFile(dir.path() / ("f" + std::to_string(t)), "output");
        } catch (const FileError&) {
          ++refused;
        }
      }
    });
  for (auto& t : threads) t.join();
  EXPECT_EQ(refused.load(), 0);
  EXPECT_EQ(std::distance(fs::directory_iterator(dir.path()), fs::directory_iterator()), 0);  // no probe left behind
}

TEST(StagedFolder, WithoutCommitTheOldFolderStaysAndTheTemporaryGoes) {
  test::TempDir dir;
  const fs::path target = dir.path() / "out";
  fs::create_directory(target);
  test::writeText((target / "a.txt").string(), "old a");
  {
    io::StagedFolder folder(target, ours);
    test::writeText((folder.path() / "a.txt").string(), "half");
  }  // an exception, say
  EXPECT_EQ(test::readText((target / "a.txt").string()), "old a");
  EXPECT_EQ(std::distance(fs::directory_iterator(dir.path()), fs::directory_iterator()), 1);
}

TEST(StagedFolder, AFolderHoldingOtherFilesIsRefusedBeforeAnything) {
  test::TempDir dir;
  const fs::path target = dir.path() / "out";
  fs::create_directory(target);
  test::writeText((target / "thesis.tex").string(), "years of work");
  try {
    io::StagedFolder folder(target, ours);
    FAIL() << "a folder with someone's files was accepted";
  } catch (const FileError& e) {
    EXPECT_NE(std::string(e.what()).find("thesis.tex"), std::string::npos) << e.what();
  }
  EXPECT_EQ(test::readText((target / "thesis.tex").string()), "years of work");
  EXPECT_THROW(io::requireWritableFolder(dir.path() / "out" / "thesis.tex", ours, "--out"), FileError);  // a file, not a folder
}

TEST(WorldFiles, AFolderMixingTwoWorldsIsRefused) {
  test::TempDir dir;
  sim::TerrainOptions small;
  small.width_m = small.depth_m = 10;
  small.cell_m = 0.2;
  const sim::World a = sim::makeMetWorld(1, small), b = sim::makeMetWorld(2, small);
  EXPECT_NE(sim::worldId(a), sim::worldId(b));
  sim::writeWorld(dir.file("a"), a);
  sim::writeWorld(dir.file("b"), b);
  EXPECT_EQ(sim::readWorld(dir.file("a")).mesh.vertices.size(), a.mesh.vertices.size());
  fs::copy_file(dir.file("b/world.ply"), dir.file("a/world.ply"), fs::copy_options::overwrite_existing);
  try {
    sim::readWorld(dir.file("a"));
    FAIL() << "a world.ply of another world was accepted";
  } catch (const ParseError& e) {
    EXPECT_EQ(e.field(), "world_id");
    EXPECT_NE(std::string(e.what()).find("world.ply"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace itmnav
