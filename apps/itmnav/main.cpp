// itmnav: over-the-horizon rover navigation on irregular triangular meshes.
#include <CLI/CLI.hpp>

#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <string_view>
#include <utility>

#include "commands.h"
#include "heap.h"
#include "interrupts.h"
#include "progress.h"
#include "itmnav/core/errors.h"

// Under AddressSanitizer the process ends normally, so that its leak check runs at exit.
#if defined(__SANITIZE_ADDRESS__)
#define ITMNAV_FAST_EXIT 0
#elif defined(__has_feature)
#if __has_feature(address_sanitizer)
#define ITMNAV_FAST_EXIT 0
#endif
#endif
#ifndef ITMNAV_FAST_EXIT
#define ITMNAV_FAST_EXIT 1
#endif

namespace {

/// The command is over and every file it wrote is committed (closed and renamed): flush the
/// standard streams and end without running static destructors and library teardown (TBB
/// joining its workers, freeing what the OS reclaims anyway), a few ms of a short command's
/// wall time.
[[noreturn]] void finish(int rc) {
  std::fflush(nullptr);
  if (ITMNAV_FAST_EXIT) std::_Exit(rc);
  std::exit(rc);
}

int run(int argc, char** argv);

/// The first argument that names a command (after the global options: --config takes a value),
/// or nullptr when there is none before a --help or --version.
template <class Adder, std::size_t N>
Adder namedCommand(int argc, char** argv, const std::pair<const char*, Adder> (&commands)[N]) {
  for (int i = 1; i < argc; ++i) {
    const std::string_view a = argv[i];
    if (a == "--config") {
      ++i;
      continue;
    }
    if (a.rfind("-", 0) == 0) {
      if (a == "--help" || a == "-h" || a == "--version") return nullptr;
      continue;
    }
    for (const auto& [name, add] : commands)
      if (a == name) return add;
    return nullptr;  // not a command: CLI11 says so, listing them
  }
  return nullptr;
}

}  // namespace

int main(int argc, char** argv) {
  itmnav::cli::tuneHeap();
  // TBB is not started here but on the first parallel work. Started early (from this thread or
  // one of its own), its worker spins waiting for work and takes a core from the scan reader's
  // threads: on 2 cores `itmnav mesh` of the OS1-32 frame was slower, not faster.
  finish(run(argc, argv));
}

namespace {

int run(int argc, char** argv) {
  using namespace itmnav::cli;
  CLI::App app{"itmnav: LIDAR scans to irregular triangular meshes, rover path planning and over-the-horizon navigation"};
  app.require_subcommand(1);
  app.fallthrough();
  app.set_version_flag("--version", std::string("itmnav ") + ITMNAV_VERSION);
  GlobalOptions global;
  app.add_option("--config", global.config_file, "YAML file whose sections/keys map onto the Options structs")
      ->check(CLI::ExistingFile);
  app.add_flag_callback("--quiet,-q", [] { setQuiet(true); }, "No progress output (bars, per-leg and per-unit lines); results and errors still print");
  using Adder = void (*)(CLI::App&, const GlobalOptions&);
  static const std::pair<const char*, Adder> kCommands[] = {
      {"demo", addDemoCommand},         {"terrain", addTerrainCommand},       {"scan", addScanCommand},
      {"info", addInfoCommand},         {"mesh", addMeshCommand},             {"plan", addPlanCommand},
      {"mission", addMissionCommand},   {"experiment", addExperimentCommand}, {"atlas", addAtlasCommand},
      {"register", addRegisterCommand}, {"campaign", addCampaignCommand},     {"view", addViewCommand}};
  // Only the command named is built (building all of them, with every option, is most of a short
  // command's start-up); all of them when none is named (help, --version, a typo: CLI11's own
  // listing and messages need them).
  const Adder named = namedCommand(argc, argv, kCommands);
  for (const auto& [name, add] : kCommands)
    if (!named || add == named) add(app, global);
  // Exit codes (README): 0 success, 1 bad input, 2 bad command line, 3 a bug (please report),
  // 4 a plan or mission that did not succeed, 130 interrupted (SIGINT or SIGTERM).
  startInterruptWatcher();
  try {
    app.parse(argc, argv);
  } catch (const CLI::RuntimeError& e) {  // a command's own outcome code (4, 130)
    return e.get_exit_code();
  } catch (const CLI::ParseError& e) {
    const int rc = app.exit(e);
    return rc == 0 ? 0 : kExitBadCommandLine;  // --help and --version print and succeed
  } catch (const itmnav::Error& e) {
    std::fprintf(stderr, "itmnav: error: %s\n", e.what());
    return kExitBadInput;
  } catch (const std::bad_alloc&) {
    std::fprintf(stderr, "itmnav: error: out of memory (the input asks for more than this machine has)\n");
    return kExitBadInput;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "itmnav: internal error (a bug: please report it with the command line): %s\n", e.what());
    return 3;
  }
  return 0;
}

}  // namespace
