#include "interrupts.h"

#include <pthread.h>
#include <signal.h>

#include <atomic>
#include <chrono>
#include <cstdio>
#include <thread>

#include "itmnav/io/atomic_file.h"

namespace itmnav::cli {
namespace {

std::atomic<bool> graceful{false};
std::atomic<bool> requested{false};

sigset_t interruptSignals() {
  sigset_t set;
  sigemptyset(&set);
  sigaddset(&set, SIGINT);
  sigaddset(&set, SIGTERM);
  return set;
}

void watch() {
  const sigset_t set = interruptSignals();
  int sig = 0;
  if (sigwait(&set, &sig) != 0) return;
  std::fprintf(stderr, "itmnav: interrupted (%s)%s\n", sig == SIGINT ? "SIGINT" : "SIGTERM",
               graceful ? ": finishing the current leg and writing what was done (again to stop at once)" : "");
  if (graceful) {
    requested = true;
    // A second signal, or the grace period over: stop at once.
    const timespec wait{static_cast<time_t>(kGracefulStopSeconds), 0};
    siginfo_t info;
    sigtimedwait(&set, &info, &wait);
  }
  io::removeTemporariesAndExit(kExitInterrupted);
}

}  // namespace

void startInterruptWatcher() {
  const sigset_t set = interruptSignals();
  pthread_sigmask(SIG_BLOCK, &set, nullptr);  // inherited by every thread started later (TBB's too)
  std::thread(watch).detach();
}

void acceptGracefulStop() { graceful = true; }
bool interruptRequested() { return requested.load(); }

}  // namespace itmnav::cli
