// itmnav campaign create --experiment missions|decimation|planning|registration|merging [experiment options] --out DIR
// itmnav campaign run DIR [--task I | --shard I/N] [--threads T]
// itmnav campaign status DIR [--json]
// itmnav campaign merge DIR [--out FILE.json]
// itmnav campaign submit DIR [--tasks T] [--cpus-per-task C] [--time LIMIT] [--partition P] [--sbatch-arg A]... [--dry-run]
#include <fmt/core.h>
#include <fmt/ranges.h>
#include <tbb/global_control.h>

#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <memory>

#include "campaign.h"
#include "commands.h"
#include "interrupts.h"
#include "itmnav/core/errors.h"
#include "itmnav/io/atomic_file.h"
#include "slurm_scripts.h"

namespace itmnav::cli {
namespace fs = std::filesystem;

namespace {

std::pair<int, int> parseShard(const std::string& text) {
  const auto slash = text.find('/');
  try {
    if (slash != std::string::npos) {
      std::size_t a = 0, b = 0;
      const int i = std::stoi(text.substr(0, slash), &a), n = std::stoi(text.substr(slash + 1), &b);
      if (a == slash && b == text.size() - slash - 1 && n >= 1 && i >= 0 && i < n) return {i, n};
    }
  } catch (const std::exception&) {
  }
  throw CLI::ValidationError("--shard", "expected I/N with 0 <= I < N (e.g. 3/10), got '" + text + "'");
}

void addCreate(CLI::App* cmd, const GlobalOptions& global) {
  auto args = std::make_shared<SplitExperimentArgs>();
  auto out = std::make_shared<std::string>();
  auto* c = cmd->add_subcommand("create", "Split an experiment into independent units in a new campaign folder");
  c->add_option("--experiment", args->experiment, "missions | decimation (Table 1) | planning (Table 2) | registration | merging")
      ->required()
      ->check(CLI::IsMember(splitExperimentNames()));
  addSplitExperimentOptions(c, *args, "all");
  c->add_option("--out", *out, "The campaign folder (new or empty)")->required();
  c->callback([args, out, c, &global] {
    const auto mine = splitExperimentOptionNames(args->experiment);
    for (const auto* o : c->get_options()) {
      if (o->get_lnames().empty()) continue;
      const std::string name = "--" + o->get_lnames().front();
      if ( name == "--experiment" || name == "--out" || name == "--help" || o->count() == 0) continue;
      if (std::find(mine.begin(), mine.end(), name) == mine.end())
        throw CLI::ValidationError(name, "is not an option of the " + args->experiment + " experiment (its options: " +
                                             fmt::format("{}", fmt::join(mine, " ")) + ")");
    }
    const Campaign campaign = createCampaign(*out, *args, global.config_file);
    std::printf("campaign %s: %d units of the %s experiment\n  run here:   itmnav campaign run %s\n"
                "  or split:   itmnav campaign run %s --shard I/N   (or --task I), or on Slurm: itmnav campaign submit %s\n"
                "  then:       itmnav campaign merge %s --out result.json\n",
                campaign.dir.c_str(), campaign.units, args->experiment.c_str(), out->c_str(), out->c_str(), out->c_str(), out->c_str());
  });
}

void addRun(CLI::App* cmd) {
  struct Args {
    std::string dir, shard;
    int task = -1, threads = 0;
  };
  auto a = std::make_shared<Args>();
  auto* r = cmd->add_subcommand("run", "Run a campaign's units that have no result yet (all, one, or one shard)");
  r->add_option("DIR", a->dir, "The campaign folder")->required();
  auto* task = r->add_option("--task", a->task, "Run unit I only")->check(wholeIn(0, 100000000));
  r->add_option("--shard", a->shard, "Run units I, I+N, I+2N, ... (a job array's task I of N)")->excludes(task);
  r->add_option("--threads", a->threads, "Threads (default: every core this process may use)")->check(wholeIn(0, 4096));
  r->callback([a] {
    const Campaign c = openCampaign(a->dir);
    std::unique_ptr<tbb::global_control> threads;
    if (a->threads > 0) threads = std::make_unique<tbb::global_control>(tbb::global_control::max_allowed_parallelism, a->threads);
    std::vector<int> units;
    int in_selection = c.units;
    if (a->task >= 0) {
      if (a->task >= c.units) throw CLI::ValidationError("--task", fmt::format("is {}; the campaign has units 0 to {}", a->task, c.units - 1));
      in_selection = 1;
      if (readUnit(c, a->task).state != UnitState::ok) units.push_back(a->task);
    } else {
      const auto [i, n] = a->shard.empty() ? std::pair<int, int>{0, 1} : parseShard(a->shard);
      in_selection = (c.units - i + n - 1) / n;
      units = unitsToRun(c, i, n);
    }
    const RunSummary s = runCampaignUnits(c, units, in_selection - static_cast<int>(units.size()));
    std::printf("campaign %s: ran %d unit(s) (%d ok, %d failed); %d already done\n", c.dir.c_str(), s.ran, s.ok, s.failed, s.skipped);
    if (s.failed > 0) throw CLI::RuntimeError(kExitNotSucceeded);
  });
}

void addStatus(CLI::App* cmd) {
  auto dir = std::make_shared<std::string>();
  auto json = std::make_shared<bool>(false);
  auto* st = cmd->add_subcommand("status", "How many units are done, failed or still to run");
  st->add_option("DIR", *dir, "The campaign folder")->required();
  st->add_flag("--json", *json, "Print the status as JSON");
  st->callback([dir, json] {
    const Campaign c = openCampaign(*dir);
    const CampaignStatus s = campaignStatus(c);
    if (*json) {
      nlohmann::json failed = nlohmann::json::array();
      for (const auto& [i, why] : s.failed) failed.push_back({{"unit", i}, {"error", why}});
      std::printf("%s\n", nlohmann::json{{"units", c.units}, {"ok", s.ok}, {"failed", failed}, {"pending", s.pending},
                                         {"unit_wall_time_s", s.unit_wall_time_s}}.dump(1).c_str());
      return;
    }
    std::printf("campaign %s (%s): %d units, %d done, %zu failed, %zu to run; the done units ran %.0f s in all\n", c.dir.c_str(),
                c.args.experiment.c_str(), c.units, s.ok, s.failed.size(), s.pending.size(), s.unit_wall_time_s);
    for (const auto& [i, why] : s.failed) std::printf("  unit %d failed: %s\n", i, why.c_str());
  });
}

void addMerge(CLI::App* cmd) {
  auto dir = std::make_shared<std::string>();
  auto out = std::make_shared<std::string>();
  auto* m = cmd->add_subcommand("merge", "The experiment's table and JSON from every unit's result (as one local run gives)");
  m->add_option("DIR", *dir, "The campaign folder")->required();
  m->add_option("--out", *out, "Write the results as JSON")->check(writableOutputFile());
  m->callback([dir, out] {
    const Campaign c = openCampaign(*dir);
    const CampaignStatus s = campaignStatus(c);
    if (s.ok < c.units) {
      std::fprintf(stderr, "itmnav: campaign %s is not complete: %d of %d units done, %zu failed, %zu not run\n", c.dir.c_str(), s.ok,
                   c.units, s.failed.size(), s.pending.size());
      for (const auto& [i, why] : s.failed) std::fprintf(stderr, "  unit %d failed: %s\n", i, why.c_str());
      if (!s.pending.empty()) {
        std::fprintf(stderr, "  not run:");
        for (std::size_t k = 0; k < s.pending.size() && k < 20; ++k) std::fprintf(stderr, " %d", s.pending[k]);
        std::fprintf(stderr, "%s\n", s.pending.size() > 20 ? " ..." : "");
      }
      std::fprintf(stderr, "  (itmnav campaign run %s runs what is missing; nothing was written)\n", dir->c_str());
      throw CLI::RuntimeError(kExitNotSucceeded);
    }
    const auto experiment = makeSplitExperiment(c.args, loadConfig(c.config_file));
    std::vector<nlohmann::json> results;
    results.reserve(static_cast<std::size_t>(c.units));
    for (int i = 0; i < c.units; ++i) results.push_back(readUnit(c, i).result);
    const nlohmann::json r = experiment->merge(results);
    std::printf("%s", experiment->format(r).c_str());
    std::printf("merged %d units; they ran for %.0f s in all (%.1f s per unit)\n", c.units, s.unit_wall_time_s,
                s.unit_wall_time_s / std::max(1, c.units));
    if (out->empty()) return;
    io::AtomicFile f(*out, false);
    f.stream() << r.dump(2) << "\n";
    f.commit();
  });
}

}  // namespace

void addCampaignCommand(CLI::App& app, const GlobalOptions& global) {
  auto* cmd = app.add_subcommand("campaign", "Experiments split into units that run anywhere (here, a Slurm job array) and merge exactly");
  cmd->require_subcommand(1);
  addCreate(cmd, global);
  addRun(cmd);
  addStatus(cmd);
  addMerge(cmd);
  addSubmitCommand(cmd);
}

}  // namespace itmnav::cli
