// itmnav: over-the-horizon rover navigation on irregular triangular meshes.
#include <CLI/CLI.hpp>
#include <cstdio>

#include "commands.h"
#include "itmnav/core/errors.h"

int main(int argc, char** argv) {
  using namespace itmnav::cli;
  CLI::App app{"itmnav: LIDAR scans to irregular triangular meshes, rover path planning and over-the-horizon navigation"};
  app.require_subcommand(1);
  app.fallthrough();
  app.set_version_flag("--version", std::string("itmnav ") + ITMNAV_VERSION);
  GlobalOptions global;
  app.add_option("--config", global.config_file, "YAML file whose sections/keys map onto the Options structs")
      ->check(CLI::ExistingFile);
  addDemoCommand(app, global);
  addTerrainCommand(app, global);
  addScanCommand(app, global);
  addInfoCommand(app, global);
  addMeshCommand(app, global);
  addPlanCommand(app, global);
  addMissionCommand(app, global);
  addExperimentCommand(app, global);
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    return app.exit(e);
  } catch (const itmnav::Error& e) {
    std::fprintf(stderr, "itmnav: error: %s\n", e.what());
    return 1;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "itmnav: internal error: %s\n", e.what());
    return 3;
  }
  return 0;
}
