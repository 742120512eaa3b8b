// itmnav: over-the-horizon rover navigation on irregular triangular meshes.
#include <CLI/CLI.hpp>
#include <malloc.h>
#include <sys/mman.h>
#include <unistd.h>

#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <string_view>
#include <utility>

#include "commands.h"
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

/// The heap in one region of 64 MB advised for transparent huge pages: allocations of the size a
/// scan, a mesh or a plan needs come from it (not from a mapping of their own each), are reused
/// when freed (not returned to the system), and fault in 2 MB at a time instead of 4 KB. A scan
/// to ITM otherwise spends a tenth of its time in page faults and in unmapping. Without huge
/// pages (THP "never") the advice is ignored and the rest still holds.
/// Two more things keep allocations out of 4 KB pages: one arena for every thread (a TBB
/// worker's blocks otherwise come from an arena of its own, in 4 KB faults: 135 of an OS1-32
/// mesh run's 630), and a block that is never used padding the heap to the first 2 MB boundary
/// (the stretch below it is made of 4 KB pages: another 100 faults).
void* volatile heap_pad;  // see tuneHeap

void tuneHeap() {
  constexpr std::size_t kRegion = std::size_t{64} << 20, kHugePage = std::size_t{2} << 20;
  mallopt(M_MMAP_THRESHOLD, 32 << 20);  // glibc's largest
  mallopt(M_TRIM_THRESHOLD, 256 << 20);
  mallopt(M_TOP_PAD, static_cast<int>(kRegion));
  mallopt(M_ARENA_MAX, 1);
  const auto page = static_cast<std::uintptr_t>(sysconf(_SC_PAGESIZE));
  const auto before = reinterpret_cast<std::uintptr_t>(sbrk(0));
  // A block that ends just below a 2 MB boundary beyond the heap's free top: allocating it grows
  // the heap by it and the pad, and the headers malloc writes (this block's, the new top's) stay
  // in 4 KB pages below the boundary (a huge page range touched before the advice would stay in
  // 4 KB pages). The top chunk ends at the break; mallinfo2's keepcost is its size. The block
  // stays allocated and untouched: no memory.
  const std::uintptr_t top_start = before - mallinfo2().keepcost;
  const std::uintptr_t boundary = (before + page + kHugePage - 1) / kHugePage * kHugePage;
  heap_pad = std::malloc(boundary - top_start - 2048);
  const auto top = reinterpret_cast<std::uintptr_t>(sbrk(0));
  const std::uintptr_t from = (before + page - 1) / page * page;
  if (top > from) madvise(reinterpret_cast<void*>(from), top - from, MADV_HUGEPAGE);
}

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
  tuneHeap();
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
