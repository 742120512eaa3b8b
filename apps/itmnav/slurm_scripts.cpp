#include "slurm_scripts.h"

#include <fmt/core.h>
#include <sys/wait.h>

#include <array>
#include <cstdio>
#include <filesystem>

#include "cli_util.h"
#include "itmnav/core/errors.h"
#include "itmnav/io/atomic_file.h"

namespace itmnav::cli {
namespace fs = std::filesystem;

namespace {

/// A word for /bin/sh: single-quoted, with embedded single quotes closed and escaped.
std::string shellQuote(const std::string& s) {
  std::string out = "'";
  for (char ch : s) out += ch == '\'' ? std::string("'\\''") : std::string(1, ch);
  return out + "'";
}

std::string commonDirectives(const SlurmOptions& o) {
  std::string s;
  if (!o.time_limit.empty()) s += "#SBATCH --time=" + o.time_limit + "\n";
  if (!o.partition.empty()) s += "#SBATCH --partition=" + o.partition + "\n";
  return s;
}

/// Runs `command` under /bin/sh; its stdout, or FileError with what it printed and its status.
std::string runCapture(const std::string& command) {
  FILE* p = popen((command + " 2>&1").c_str(), "r");
  if (!p) throw Error("cannot run: " + command);
  std::string out;
  std::array<char, 4096> buf{};
  while (std::size_t n = std::fread(buf.data(), 1, buf.size(), p)) out.append(buf.data(), n);
  const int status = pclose(p);
  if (status != 0) {
    const int code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
    throw Error(fmt::format("'{}' failed (exit status {}){}", command, code,
                            code == 127 ? ": sbatch is not on PATH (is this a Slurm login node?)" : ": " + out));
  }
  return out;
}

std::string jobId(const std::string& parsable) {
  const std::string id = parsable.substr(0, parsable.find_first_of(";\n"));
  if (id.empty() || id.find_first_not_of("0123456789") != std::string::npos) throw Error("sbatch printed no job id: '" + parsable + "'");
  return id;
}

void writeScript(const fs::path& path, const std::string& text) {
  io::AtomicFile f(path, false);
  f.stream() << text;
  f.commit();
  fs::permissions(path, fs::perms::owner_exec | fs::perms::group_exec | fs::perms::others_exec, fs::perm_options::add);
}

}  // namespace

std::string arrayScript(const Campaign& c, const SlurmOptions& o, int tasks, const std::string& exe) {
  const std::string dir = c.dir.string();
  return fmt::format(
      "#!/bin/sh\n"
      "# itmnav campaign {0}: array task I runs units I, I+{1}, I+{2}, ... (written by itmnav campaign submit)\n"
      "#   sbatch --array=0-{3} {4}\n"
      "#SBATCH --job-name=itmnav-{5}\n"
      "#SBATCH --array=0-{3}\n"
      "#SBATCH --cpus-per-task={6}\n"
      "#SBATCH --output={7}/logs/task_%a.log\n"
      "{8}"
      "exec {9} campaign run {10} --shard \"${{SLURM_ARRAY_TASK_ID}}/{1}\" --threads {6}\n",
      dir, tasks, 2 * tasks, tasks - 1, shellQuote((c.dir / "slurm" / "array.sh").string()), c.args.experiment, o.cpus_per_task, dir,
      commonDirectives(o), shellQuote(exe), shellQuote(dir));
}

std::string mergeScript(const Campaign& c, const SlurmOptions& o, const std::string& exe) {
  const std::string dir = c.dir.string();
  return fmt::format(
      "#!/bin/sh\n"
      "# itmnav campaign {0}: the merge, after the array (written by itmnav campaign submit)\n"
      "#SBATCH --job-name=itmnav-{1}-merge\n"
      "#SBATCH --cpus-per-task=1\n"
      "#SBATCH --output={0}/logs/merge.log\n"
      "{2}"
      "exec {3} campaign merge {4} --out {5}\n",
      dir, c.args.experiment, commonDirectives(o), shellQuote(exe), shellQuote(dir), shellQuote((c.dir / "result.json").string()));
}

void addSubmitCommand(CLI::App* cmd) {
  struct Args {
    std::string dir;
    SlurmOptions slurm;
    bool dry_run = false;
  };
  auto a = std::make_shared<Args>();
  auto* s = cmd->add_subcommand("submit", "Write the campaign's Slurm job-array and merge scripts and submit them with sbatch");
  s->add_option("DIR", a->dir, "The campaign folder")->required();
  s->add_option("--tasks", a->slurm.tasks, "Array tasks, each a shard of the units (default: one per unit, at most 1000)")
      ->check(wholeIn(1, 1000000));
  s->add_option("--cpus-per-task", a->slurm.cpus_per_task, "CPUs per array task; its units run on that many threads (default 1)")
      ->check(wholeIn(1, 4096));
  s->add_option("--time", a->slurm.time_limit, "Time limit per task (sbatch --time), e.g. 02:00:00");
  s->add_option("--partition", a->slurm.partition, "Slurm partition");
  s->add_option("--sbatch-arg", a->slurm.sbatch_args, "An extra sbatch argument, passed as given (repeatable), e.g. --sbatch-arg=--account=rover");
  s->add_flag("--dry-run", a->dry_run, "Write the scripts and print the sbatch commands without running them");
  s->callback([a] {
    const Campaign c = openCampaign(a->dir);
    const int tasks = a->slurm.tasks > 0 ? std::min(a->slurm.tasks, c.units) : std::min(c.units, 1000);
    const std::string exe = fs::read_symlink("/proc/self/exe").string();
    fs::create_directories(c.dir / "slurm");
    fs::create_directories(c.dir / "logs");
    const fs::path array = c.dir / "slurm" / "array.sh", merge = c.dir / "slurm" / "merge.sh";
    writeScript(array, arrayScript(c, a->slurm, tasks, exe));
    writeScript(merge, mergeScript(c, a->slurm, exe));
    std::string extra;
    for (const auto& arg : a->slurm.sbatch_args) extra += " " + shellQuote(arg);
    const std::string submit_array = "sbatch --parsable" + extra + " --array=0-" + std::to_string(tasks - 1) + " " + shellQuote(array.string());
    auto submit_merge = [&](const std::string& id) {
      return "sbatch --parsable" + extra + " --dependency=afterany:" + id + " --kill-on-invalid-dep=yes " + shellQuote(merge.string());
    };
    if (a->dry_run) {
      std::printf("%s\n%s\n", submit_array.c_str(), submit_merge("ARRAY_JOB_ID").c_str());
      return;
    }
    const std::string array_id = jobId(runCapture(submit_array));
    const std::string merge_id = jobId(runCapture(submit_merge(array_id)));
    io::AtomicFile f(c.dir / "slurm" / "jobs.json", false);
    f.stream() << nlohmann::json{{"array_job", array_id}, {"tasks", tasks}, {"merge_job", merge_id}}.dump(1) << "\n";
    f.commit();
    std::printf("campaign %s: array job %s (%d tasks over %d units), merge job %s after it\n"
                "  follow with: squeue -j %s,%s   or   itmnav campaign status %s\n  result: %s (table in %s)\n",
                c.dir.c_str(), array_id.c_str(), tasks, c.units, merge_id.c_str(), array_id.c_str(), merge_id.c_str(), c.dir.c_str(),
                (c.dir / "result.json").c_str(), (c.dir / "logs" / "merge.log").c_str());
  });
}

}  // namespace itmnav::cli
