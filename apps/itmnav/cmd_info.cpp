// itmnav info FILE: a JSON summary of a scan, mesh or DEM.
#include <cstdio>

#include "commands.h"
#include "itmnav/io/file_info.h"

namespace itmnav::cli {

void addInfoCommand(CLI::App& app, const GlobalOptions&) {
  auto file = std::make_shared<std::string>();
  auto* cmd = app.add_subcommand("info", "Print a JSON summary (kind, format, counts, bounds) of a scan, mesh or DEM");
  cmd->add_option("FILE", *file, "Scan (CSV, binary, PLY), mesh (PLY) or DEM (GeoTIFF, ESRI ASCII, PDS)")->required();
  cmd->callback([file] { std::printf("%s\n", io::describeFile(*file).dump(2).c_str()); });
}

}  // namespace itmnav::cli
