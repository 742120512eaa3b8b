// itmnav view DIR [--port P] [--host H] [--seed S] [--rover R] [--web-dir D]
#include <fmt/core.h>

#include <chrono>
#include <cstdio>
#include <filesystem>
#include <thread>

#include "commands.h"
#include "console/console_cli.h"
#include "interrupts.h"
#include "itmnav/core/errors.h"

namespace itmnav::cli {

void addConsoleOptions(CLI::App* cmd, console::ServerOptions& o) {
  cmd->add_option("--host", o.host, "Address to listen on (default 127.0.0.1: this machine only)");
  cmd->add_option("--web-dir", o.web_dir, "The console's built page (default: the one built with itmnav)")->check(CLI::ExistingDirectory);
}

void serveUntilInterrupted(console::ConsoleServer& server, const std::string& what) {
  std::printf("itmnav view: serving %s at %s (Ctrl-C stops)\n", what.c_str(), server.url().c_str());
  std::fflush(stdout);
  while (!interruptRequested()) std::this_thread::sleep_for(std::chrono::milliseconds(100));
  server.stop();
}

void addViewCommand(CLI::App& app, const GlobalOptions& global) {
  struct Args {
    std::string dir;
    console::ServerOptions server;
  };
  auto a = std::make_shared<Args>();
  auto* cmd = app.add_subcommand("view", "The operator's console in a browser: a mission, an experiment's folder of missions, or a world (click a goal, watch the mission)");
  cmd->add_option("DIR", a->dir, "Folder to serve (only it: nothing outside it is served)")->required()->check(CLI::ExistingDirectory);
  cmd->add_option("--port", a->server.port, "Port (0: any free one; the URL printed says which)")->check(CLI::Range(0, 65535));
  cmd->add_option("--seed", a->server.seed, "Rover seed of the missions a world folder runs (a request may name another)");
  cmd->add_option("--rover", a->server.rover_file, "Rover YAML for those missions")->check(CLI::ExistingFile);
  addConsoleOptions(cmd, a->server);
  cmd->callback([a, &global] {
    a->server.config = loadConfig(global.config_file);
    acceptGracefulStop();
    console::ConsoleServer server(a->dir, a->server);
    server.start();
    serveUntilInterrupted(server, a->dir);
  });
}

}  // namespace itmnav::cli
