// The console's command-line pieces shared by `itmnav view` and `itmnav mission --serve`.
#pragma once

#include <CLI/CLI.hpp>

#include <string>

#include "console_server.h"

namespace itmnav::cli {

/// --host and --web-dir.
void addConsoleOptions(CLI::App* cmd, console::ServerOptions& options);
/// Prints the URL and serves until SIGINT/SIGTERM (the command must have called acceptGracefulStop()).
void serveUntilInterrupted(console::ConsoleServer& server, const std::string& what);

}  // namespace itmnav::cli
