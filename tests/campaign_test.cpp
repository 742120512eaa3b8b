// itmnav campaign: units run in any split and merge into exactly what one local
// `itmnav experiment ...` gives; failed and killed units; hostile manifests.
#include <gtest/gtest.h>

#include <nlohmann/json.hpp>

#include <filesystem>
#include <fstream>
#include <cctype>
#include <sstream>

#include "test_util.h"

namespace itmnav {
namespace {

namespace fs = std::filesystem;
using test::runCli;

/// The JSON without what may differ between runs: timings.
nlohmann::json withoutTimings(const nlohmann::json& j) {
  if (j.is_object()) {
    nlohmann::json out = nlohmann::json::object();
    for (const auto& [k, v] : j.items())
      if (k.find("time") == std::string::npos) out[k] = withoutTimings(v);
    return out;
  }
  if (j.is_array()) {
    nlohmann::json out = nlohmann::json::array();
    for (const auto& v : j) out.push_back(withoutTimings(v));
    return out;
  }
  return j;
}

nlohmann::json readJson(const std::string& path) { return nlohmann::json::parse(test::readText(path)); }

/// A progress line: "  N/M what, ..." (std::regex is avoided: GCC 12 warns inside it under -O2 -Werror).
bool isProgressLine(const std::string& line) {
  std::size_t i = 2;
  if (line.compare(0, 2, "  ") != 0 || i >= line.size() || !std::isdigit(static_cast<unsigned char>(line[i]))) return false;
  while (i < line.size() && std::isdigit(static_cast<unsigned char>(line[i]))) ++i;
  if (i >= line.size() || line[i] != '/') return false;
  const std::size_t comma = line.find(", ", i);
  return comma != std::string::npos && line.find(' ', i) < comma;
}

/// The table's lines (without progress lines and the lines that are timings).
std::string tableOf(const std::string& out) {
  std::istringstream in(out);
  std::string line, table;
  while (std::getline(in, line)) {
    bool timing = false;
    for (const char* prefix : {"wall time", "merged ", "campaign ", "seed "}) timing = timing || line.rfind(prefix, 0) == 0;
    if (!isProgressLine(line) && !timing) table += line + "\n";
  }
  return table;
}

std::string maskTimings(std::string table) {
  const std::string key = "wall time per mission median ";
  for (std::size_t at = table.find(key); at != std::string::npos; at = table.find(key, at + 1)) {
    const std::size_t from = at + key.size(), to = table.find(" s", from);
    if (to != std::string::npos) table.replace(from, to - from, "T");
  }
  // Every "<number> ms" is a time too (per-scan compute, ICP, merge times).
  for (std::size_t at = table.find(" ms"); at != std::string::npos; at = table.find(" ms", at + 1)) {
    std::size_t from = at;
    while (from > 0 && (std::isdigit(static_cast<unsigned char>(table[from - 1])) || table[from - 1] == '.')) --from;
    if (from < at) {
      table.replace(from, at - from, "T");
      at = from + 1;
    }
  }
  return table;
}

void expectSameAsLocal(const std::string& experiment_args, const std::string& create_args, const std::vector<std::string>& runs,
                       bool compare_table = true) {
  test::TempDir dir;
  std::string local_out, out;
  ASSERT_EQ(runCli("experiment " + experiment_args + " --out " + dir.file("local.json"), &local_out), 0) << local_out;
  ASSERT_EQ(runCli("campaign create " + create_args + " --out " + dir.file("c"), &out), 0) << out;
  for (const std::string& r : runs) {
    ASSERT_EQ(runCli("campaign run " + dir.file("c") + " " + r, &out), 0) << r << "\n" << out;
  }
  ASSERT_EQ(runCli("campaign merge " + dir.file("c") + " --out " + dir.file("merged.json"), &out), 0) << out;
  EXPECT_EQ(withoutTimings(readJson(dir.file("merged.json"))), withoutTimings(readJson(dir.file("local.json"))));
  if (compare_table) {
    EXPECT_GT(tableOf(out).size(), 100u) << out;  // the table is there, not only progress
    EXPECT_EQ(maskTimings(tableOf(out)), maskTimings(tableOf(local_out)));
  }
}

TEST(Campaign, MissionsMergeIntoTheLocalRunWhateverTheSplit) {
  if (test::kSanitizedBuild) GTEST_SKIP() << "release build only: the same merge under ASan/UBSan takes minutes and the other campaign tests cover its memory use";
  expectSameAsLocal("missions --count 3 --seed 4 --min-distance 12", "--experiment missions --count 3 --seed 4 --min-distance 12",
                    {"--task 2", "--shard 0/2", "--shard 1/2"});
}

TEST(Campaign, Table1MergesIntoTheLocalRun) {
  if (test::kSanitizedBuild) GTEST_SKIP() << "release build only: the same merge under ASan/UBSan takes minutes and the other campaign tests cover its memory use";
  expectSameAsLocal("decimation --sick 2 --ilris 1 --seed 2", "--experiment decimation --sick 2 --ilris 1 --seed 2",
                    {"--shard 2/3", ""});
}

TEST(Campaign, Table2MergesIntoTheLocalRun) {
  if (test::kSanitizedBuild) GTEST_SKIP() << "release build only: the same merge under ASan/UBSan takes minutes and the other campaign tests cover its memory use";
  // Its table holds plan times: only the JSON is compared, timings aside.
  expectSameAsLocal("planning --scans 3 --seed 2", "--experiment planning --scans 3 --seed 2", {"--task 1", ""}, false);
}

TEST(Campaign, RegistrationMergesIntoTheLocalRun) {
  if (test::kSanitizedBuild) GTEST_SKIP() << "release build only: the same merge under ASan/UBSan takes minutes and the other campaign tests cover its memory use";
  // Its table holds ICP times: the JSON is compared, timings aside.
  expectSameAsLocal("registration --pairs 3 --seed 2", "--experiment registration --pairs 3 --seed 2", {"--shard 1/2", ""}, false);
}

TEST(Campaign, AFailedUnitIsRecordedReportedAndRetried) {
  test::TempDir dir;
  // A small DEM: the world of the campaign; removed after creation, every unit fails naming it.
  std::string dem = "ncols 40\nnrows 40\nxllcorner 0\nyllcorner 0\ncellsize 1\nNODATA_value -9999\n";
  for (int r = 0; r < 40; ++r) {
    for (int c = 0; c < 40; ++c) dem += std::to_string(0.01 * c) + " ";
    dem += "\n";
  }
  test::writeText(dir.file("site.asc"), dem);
  std::string out;
  // Odometry: this is about the campaign's bookkeeping, and scan matching (tested with the
  // default in MissionsMergeIntoTheLocalRunWhateverTheSplit) doubles its time under the sanitizers.
  ASSERT_EQ(runCli("campaign create --experiment missions --count 2 --seed 1 --min-distance 10 --localization odometry --dem " +
                       dir.file("site.asc") + " --out " + dir.file("c"), &out), 0) << out;
  fs::rename(dir.file("site.asc"), dir.file("moved.asc"));
  EXPECT_EQ(runCli("campaign run " + dir.file("c"), &out), 4) << out;
  EXPECT_NE(out.find("FAILED"), std::string::npos) << out;
  ASSERT_EQ(runCli("campaign status " + dir.file("c") + " --json", &out), 0) << out;
  const auto status = nlohmann::json::parse(out);
  ASSERT_EQ(status["failed"].size(), 2u) << out;
  EXPECT_NE(status["failed"][0]["error"].get<std::string>().find("site.asc"), std::string::npos) << out;
  EXPECT_EQ(runCli("campaign merge " + dir.file("c") + " --out " + dir.file("m.json"), &out), 4);
  EXPECT_NE(out.find("unit 0 failed"), std::string::npos) << out;
  EXPECT_FALSE(fs::exists(dir.file("m.json")));
  fs::rename(dir.file("moved.asc"), dir.file("site.asc"));
  ASSERT_EQ(runCli("campaign run " + dir.file("c"), &out), 0) << out;  // failed units are retried
  ASSERT_EQ(runCli("campaign merge " + dir.file("c") + " --out " + dir.file("m.json"), &out), 0) << out;
  EXPECT_EQ(readJson(dir.file("m.json"))["count"], 2);
}

TEST(Campaign, AKilledRunLeavesNoPartialResult) {
  test::TempDir dir;
  std::string out;
  ASSERT_EQ(runCli("campaign create --experiment decimation --sick 4 --ilris 0 --seed 3 --out " + dir.file("c"), &out), 0) << out;
  // SIGKILL: nothing runs on the way out; whatever was being written must not count as a result.
  for (double after : {0.3, 1.5}) {
    runCli("campaign run " + dir.file("c") + " --threads 1 & p=$!; sleep " + std::to_string(after) + "; kill -9 $p; wait $p", &out);
    ASSERT_EQ(runCli("campaign status " + dir.file("c") + " --json", &out), 0) << out;
    const auto status = nlohmann::json::parse(out);
    EXPECT_EQ(status["failed"].size(), 0u) << out;
    EXPECT_EQ(status["ok"].get<int>() + status["pending"].size(), 4u) << out;
  }
  ASSERT_EQ(runCli("campaign run " + dir.file("c"), &out), 0) << out;
  ASSERT_EQ(runCli("campaign merge " + dir.file("c"), &out), 0) << out;
  ASSERT_EQ(runCli("experiment decimation --sick 4 --ilris 0 --seed 3", &out), 0) << out;
}

TEST(Campaign, RefusesWhatItCannotUseAndTouchesNothing) {
  test::TempDir dir;
  std::string out;
  fs::create_directories(dir.file("full"));
  test::writeText(dir.file("full/notes.txt"), "mine");
  EXPECT_EQ(runCli("campaign create --experiment missions --count 2 --out " + dir.file("full"), &out), 1) << out;
  EXPECT_NE(out.find("not empty"), std::string::npos) << out;
  EXPECT_EQ(test::readText(dir.file("full/notes.txt")), "mine");
  EXPECT_EQ(runCli("campaign create --experiment missions --sick 3 --out " + dir.file("x"), &out), 2) << out;
  EXPECT_NE(out.find("--sick"), std::string::npos) << out;
  EXPECT_FALSE(fs::exists(dir.file("x")));
  EXPECT_EQ(runCli("campaign create --experiment table9 --out " + dir.file("x"), &out), 2) << out;
  EXPECT_EQ(runCli("campaign run " + dir.file("nowhere"), &out), 1) << out;
  EXPECT_NE(out.find("not a campaign folder"), std::string::npos) << out;

  ASSERT_EQ(runCli("campaign create --experiment decimation --sick 1 --ilris 0 --out " + dir.file("c"), &out), 0) << out;
  const std::string manifest = dir.file("c/campaign.json");
  const std::string good = test::readText(manifest);
  auto expectRefused = [&](const std::string& text, const std::string& says) {
    test::writeText(manifest, text);
    EXPECT_EQ(runCli("campaign run " + dir.file("c"), &out), 1) << text << "\n" << out;
    EXPECT_NE(out.find(says), std::string::npos) << text << "\n" << out;
    EXPECT_NE(out.find("campaign.json"), std::string::npos) << out;
  };
  expectRefused("{not json", "valid JSON");
  expectRefused("[]", "format");
  auto j = nlohmann::json::parse(good);
  j["units"] = 7;
  expectRefused(j.dump(), "units");
  j = nlohmann::json::parse(good);
  j["options"]["sick"] = "many";
  expectRefused(j.dump(), "sick");
  j = nlohmann::json::parse(good);
  j["version"] = 99;
  expectRefused(j.dump(), "version");
  test::writeText(manifest, good);
  EXPECT_EQ(runCli("campaign run " + dir.file("c") + " --task 5", &out), 2) << out;
  EXPECT_EQ(runCli("campaign run " + dir.file("c") + " --shard 3/2", &out), 2) << out;
  // A unit file that is not a result counts as failed, saying why; a run replaces it.
  test::writeText(dir.file("c/units/unit_0000000.json"), "{\"unit\": 0, \"status\": \"o");
  ASSERT_EQ(runCli("campaign status " + dir.file("c"), &out), 0) << out;
  EXPECT_NE(out.find("unreadable"), std::string::npos) << out;
  ASSERT_EQ(runCli("campaign run " + dir.file("c"), &out), 0) << out;
  ASSERT_EQ(runCli("campaign merge " + dir.file("c"), &out), 0) << out;
}

TEST(Campaign, SubmitWritesAJobArrayAndADependentMerge) {
  test::TempDir dir;
  std::string out;
  ASSERT_EQ(runCli("campaign create --experiment missions --count 2 --min-distance 10 --localization odometry --out " + dir.file("c"), &out), 0)
      << out;  // odometry: the job array's bookkeeping is what is tested (see AFailedUnitIsRecordedReportedAndRetried)
  ASSERT_EQ(runCli("campaign submit " + dir.file("c") + " --tasks 2 --cpus-per-task 2 --time 00:30:00 --dry-run", &out), 0) << out;
  EXPECT_NE(out.find("--array=0-1"), std::string::npos) << out;
  EXPECT_NE(out.find("--dependency=afterany:ARRAY_JOB_ID"), std::string::npos) << out;
  const std::string array = test::readText(dir.file("c/slurm/array.sh"));
  EXPECT_NE(array.find("#SBATCH --array=0-1"), std::string::npos) << array;
  EXPECT_NE(array.find("#SBATCH --cpus-per-task=2"), std::string::npos) << array;
  EXPECT_NE(array.find("#SBATCH --time=00:30:00"), std::string::npos) << array;
  EXPECT_NE(array.find("--shard \"${SLURM_ARRAY_TASK_ID}/2\" --threads 2"), std::string::npos) << array;
  EXPECT_NE(test::readText(dir.file("c/slurm/merge.sh")).find("campaign merge"), std::string::npos);
  // Run by hand as Slurm would (task ids 0 and 1), then merged.
  for (int task : {0, 1}) {
    ASSERT_EQ(system(("cd " + dir.file("c") + " && SLURM_ARRAY_TASK_ID=" + std::to_string(task) + " sh slurm/array.sh > /dev/null 2>&1").c_str()), 0);
  }
  ASSERT_EQ(system(("sh " + dir.file("c/slurm/merge.sh") + " > /dev/null 2>&1").c_str()), 0);
  EXPECT_EQ(readJson(dir.file("c/result.json"))["count"], 2);
}

}  // namespace
}  // namespace itmnav

namespace itmnav {
namespace {

TEST(Progress, PlainLinesOffATerminalABarOnOneNothingWhenQuiet) {
  std::string out;
  ASSERT_EQ(test::runCli("experiment registration --pairs 2 --seed 4", &out), 0) << out;
  EXPECT_NE(out.find("  2/2 pairs, "), std::string::npos) << out;  // the last line, always printed
  EXPECT_EQ(out.find('\r'), std::string::npos) << out;
  ASSERT_EQ(test::runCli("--quiet experiment registration --pairs 2 --seed 4", &out), 0) << out;
  EXPECT_EQ(out.find("pairs, "), std::string::npos) << out;
  EXPECT_NE(out.find("NEES mean"), std::string::npos) << out;  // the result still prints
  if (std::system("command -v script > /dev/null 2>&1") != 0) GTEST_SKIP() << "script(1) not installed: no terminal to test the bar on";
  const std::string command = "script -qec '" + std::string(ITMNAV_CLI) + " experiment registration --pairs 2 --seed 4' /dev/null 2>&1";
  FILE* p = popen(command.c_str(), "r");
  ASSERT_NE(p, nullptr);
  char buf[4096];
  out.clear();
  while (std::size_t n = std::fread(buf, 1, sizeof buf, p)) out.append(buf, n);
  ASSERT_EQ(pclose(p), 0) << out;
  EXPECT_NE(out.find("\r\033[K  [############"), std::string::npos) << out;  // a bar redrawn in place
  EXPECT_NE(out.find("left"), std::string::npos) << out;
}

}  // namespace
}  // namespace itmnav

namespace itmnav {
namespace {

TEST(ConfigSections, LocalizerAndIcpReachTheRegistrationExperiment) {
  test::TempDir dir;
  test::writeText(dir.file("c.yaml"), "icp:\n  covariance_inflation: 40\nlocalizer:\n  voxel_m: 0.2\n");
  std::string out;
  ASSERT_EQ(test::runCli("--config " + dir.file("c.yaml") + " -q experiment registration --pairs 1 --out " + dir.file("r.json"), &out), 0) << out;
  const auto r = nlohmann::json::parse(test::readText(dir.file("r.json")));
  EXPECT_EQ(r["covariance_inflation"], 40.0);
  EXPECT_EQ(r["voxel_m"], 0.2);
  test::writeText(dir.file("bad.yaml"), "icp:\n  max_iterations: 0\n");
  EXPECT_EQ(test::runCli("--config " + dir.file("bad.yaml") + " experiment registration --pairs 1", &out), 1) << out;
  EXPECT_NE(out.find("icp.max_iterations"), std::string::npos) << out;
  test::writeText(dir.file("bad.yaml"), "localizer:\n  min_fitnes: 0.5\n");
  EXPECT_EQ(test::runCli("--config " + dir.file("bad.yaml") + " experiment registration --pairs 1", &out), 1) << out;
  EXPECT_NE(out.find("localizer.min_fitnes"), std::string::npos) << out;
}

}  // namespace
}  // namespace itmnav
