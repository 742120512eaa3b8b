// SIGINT / SIGTERM for the CLI: temporaries removed, exit code 130.
#pragma once

namespace itmnav::cli {

constexpr int kExitBadInput = 1;
constexpr int kExitBadCommandLine = 2;
constexpr int kExitNotSucceeded = 4;
constexpr int kExitInterrupted = 130;

/// Blocks SIGINT and SIGTERM in every thread (call first in main, before any thread starts) and
/// starts a thread that waits for them. On the first one: if a command has said it stops
/// cleanly (acceptGracefulStop), interruptRequested() turns true and the command gets
/// kGracefulStopSeconds to finish and exit 130 itself; otherwise, or on a second signal or
/// after that time, every registered temporary is removed and the process exits with 130.
void startInterruptWatcher();

/// Called by a command that polls interruptRequested() (a mission, between legs).
void acceptGracefulStop();
bool interruptRequested();

constexpr double kGracefulStopSeconds = 30;

}  // namespace itmnav::cli
