#include "campaign.h"

#include <tbb/parallel_for.h>
#include <unistd.h>

#include <chrono>
#include <cstdio>
#include <ctime>
#include <mutex>

#include "cli_util.h"
#include "progress.h"
#include "itmnav/core/errors.h"
#include "itmnav/io/atomic_file.h"
#include "itmnav/io/text_parsing.h"

namespace itmnav::cli {
namespace fs = std::filesystem;

namespace {

constexpr const char* kManifest = "campaign.json";
constexpr const char* kFormat = "itmnav-campaign";
constexpr int kVersion = 1;

std::string hostName() {
  char name[256] = {};
  return gethostname(name, sizeof name - 1) == 0 ? std::string(name) : std::string("unknown");
}

void writeJson(const fs::path& path, const nlohmann::json& j) {
  io::AtomicFile f(path, false);
  f.stream() << j.dump(1) << "\n";
  f.commit();
}

Campaign fillCampaign(const fs::path& dir, SplitExperimentArgs args, const std::string& config_file, int units);

}  // namespace

Campaign createCampaign(const fs::path& dir, SplitExperimentArgs args, const std::string& config_file) {
  std::error_code ec;
  const bool made_here = !fs::exists(dir, ec);
  if (!made_here) {
    if (!fs::is_directory(dir)) throw FileError(dir.string(), "exists and is not a folder; a campaign needs a new or empty folder");
    if (!fs::is_empty(dir)) throw FileError(dir.string(), "is not empty; a campaign needs a new or empty folder (nothing in it was touched)");
  }
  const auto experiment = makeSplitExperiment(args, loadConfig(config_file));  // refuses bad options before the folder exists
  fs::create_directories(dir / "units");
  try {
    return fillCampaign(dir, std::move(args), config_file, experiment->unitCount());
  } catch (...) {  // leaves no half-made campaign: the folder was new or empty
    if (made_here) fs::remove_all(dir, ec);
    else for (const auto& e : fs::directory_iterator(dir, ec)) fs::remove_all(e.path(), ec);
    throw;
  }
}

namespace {
Campaign fillCampaign(const fs::path& dir, SplitExperimentArgs args, const std::string& config_file, int units) {
  Campaign c;
  c.dir = fs::absolute(dir);
  if (!args.dem.empty()) args.dem = fs::absolute(args.dem).string();
  if (!args.missions_dir.empty()) args.missions_dir = fs::absolute(args.missions_dir).string();
  for (auto& r : args.real) r = fs::absolute(r).string();
  if (!args.rover.empty()) {
    fs::copy_file(args.rover, c.dir / "rover.yaml");
    args.rover = "rover.yaml";
  }
  if (!config_file.empty()) {
    fs::copy_file(config_file, c.dir / "config.yaml");
    c.config_file = (c.dir / "config.yaml").string();
  }
  c.units = units;
  char created[32];
  const std::time_t now = std::time(nullptr);
  std::strftime(created, sizeof created, "%Y-%m-%dT%H:%M:%SZ", std::gmtime(&now));
  writeJson(c.dir / kManifest, {{"format", kFormat}, {"version", kVersion}, {"itmnav", ITMNAV_VERSION}, {"created_utc", created},
                                {"experiment", args.experiment}, {"units", c.units}, {"options", toJson(args)},
                                {"config", config_file.empty() ? nlohmann::json(nullptr) : nlohmann::json("config.yaml")}});
  c.args = args;
  if (!c.args.rover.empty()) c.args.rover = (c.dir / c.args.rover).string();
  return c;
}
}  // namespace

Campaign openCampaign(const fs::path& dir) {
  const fs::path manifest = dir / kManifest;
  if (!fs::is_directory(dir)) throw FileError(dir.string(), "not a campaign folder (make one with 'itmnav campaign create')");
  if (!fs::exists(manifest)) throw FileError(manifest.string(), "missing: not a campaign folder (make one with 'itmnav campaign create')");
  const std::string path = manifest.string();
  nlohmann::json j;
  try {
    j = nlohmann::json::parse(io::readWholeFile(path));
  } catch (const nlohmann::json::parse_error& e) {
    throw ParseError({path, std::nullopt, static_cast<std::int64_t>(e.byte)}, "json", "valid JSON", e.what());
  }
  auto need = [&](const char* key) -> const nlohmann::json& {
    if (!j.is_object() || !j.contains(key)) throw ParseError({path, std::nullopt, std::nullopt}, key, "present", "missing");
    return j.at(key);
  };
  if (need("format") != kFormat) throw ParseError({path, std::nullopt, std::nullopt}, "format", std::string("'") + kFormat + "'", need("format").dump());
  if (!need("version").is_number_integer() || need("version").get<int>() > kVersion)
    throw ParseError({path, std::nullopt, std::nullopt}, "version", "1 (this itmnav's campaign format)", need("version").dump());
  Campaign c;
  c.dir = fs::absolute(dir);
  try {
    c.args = splitExperimentArgsFromJson(need("options"), path + ": options");
  } catch (const InvalidArgument& e) {
    throw ParseError({path, std::nullopt, std::nullopt}, "options", "the experiment's options", e.what());
  }
  if (!c.args.rover.empty()) c.args.rover = (c.dir / c.args.rover).string();
  if (!need("config").is_null()) c.config_file = (c.dir / need("config").get<std::string>()).string();
  // The count is the experiment's own (from the options), so a hand-edited "units" cannot skip any.
  c.units = makeSplitExperiment(c.args, loadConfig(c.config_file))->unitCount();
  if (!need("units").is_number_integer() || need("units").get<int>() != c.units)
    throw ParseError({path, std::nullopt, std::nullopt}, "units", std::to_string(c.units) + " (what the options give)", need("units").dump());
  return c;
}

fs::path unitPath(const Campaign& c, int unit) {
  char name[32];
  std::snprintf(name, sizeof name, "unit_%07d.json", unit);
  return c.dir / "units" / name;
}

UnitRecord readUnit(const Campaign& c, int unit) {
  UnitRecord r;
  const fs::path p = unitPath(c, unit);
  if (!fs::exists(p)) return r;
  r.state = UnitState::failed;
  try {
    const nlohmann::json j = nlohmann::json::parse(io::readWholeFile(p.string()));
    if (j.value("unit", -1) != unit) {
      r.error = p.string() + ": field 'unit' is " + (j.contains("unit") ? j["unit"].dump() : "missing") + ", expected " + std::to_string(unit);
    } else if (j.value("status", "") == "ok" && j.contains("result")) {
      r.state = UnitState::ok;
      r.result = j.at("result");
      r.wall_time_s = j.value("wall_time_s", 0.0);
    } else {
      r.error = j.value("error", p.string() + ": neither an ok result nor an error");
    }
  } catch (const std::exception& e) {
    r.error = p.string() + ": unreadable (" + e.what() + ")";
  }
  return r;
}

std::vector<int> unitsToRun(const Campaign& c, int shard, int shard_count) {
  std::vector<int> out;
  for (int i = shard; i < c.units; i += shard_count)
    if (readUnit(c, i).state != UnitState::ok) out.push_back(i);
  return out;
}

RunSummary runCampaignUnits(const Campaign& c, const std::vector<int>& units, int already_done) {
  const auto experiment = makeSplitExperiment(c.args, loadConfig(c.config_file));
  RunSummary s;
  s.skipped = already_done;
  std::mutex m;
  const std::string host = hostName();
  ProgressBar bar(unitName(c.args.experiment), static_cast<int>(units.size()));
  tbb::parallel_for(std::size_t{0}, units.size(), [&](std::size_t k) {
    const int i = units[k];
    const auto start = std::chrono::steady_clock::now();
    nlohmann::json record = {{"unit", i}, {"host", host}};
    std::string line;
    try {
      record["result"] = experiment->runUnit(i);
      record["status"] = "ok";
      line = experiment->describeUnit(record["result"]);
    } catch (const std::exception& e) {  // recorded, and the other units go on
      record["status"] = "failed";
      record["error"] = e.what();
      line = std::string("FAILED: ") + e.what();
    }
    record["wall_time_s"] = elapsedMs(start) / 1000;
    writeJson(unitPath(c, i), record);
    const bool ok = record["status"] == "ok";
    {
      std::lock_guard<std::mutex> lock(m);
      ++s.ran;
      (ok ? s.ok : s.failed)++;
    }
    bar.step("unit " + std::to_string(i) + (line.empty() ? std::string() : ": " + line), !ok);
  });
  return s;
}

CampaignStatus campaignStatus(const Campaign& c) {
  CampaignStatus s;
  for (int i = 0; i < c.units; ++i) {
    const UnitRecord r = readUnit(c, i);
    if (r.state == UnitState::ok) {
      ++s.ok;
      s.unit_wall_time_s += r.wall_time_s;
    } else if (r.state == UnitState::failed) {
      s.failed.emplace_back(i, r.error);
    } else {
      s.pending.push_back(i);
    }
  }
  return s;
}

}  // namespace itmnav::cli
