// Shared by the `itmnav atlas` subcommands (cmd_atlas.cpp, cmd_atlas_merge.cpp).
#pragma once

#include <CLI/CLI.hpp>
#include <nlohmann/json.hpp>

#include <string>

#include "cli_util.h"
#include "itmnav/atlas/atlas.h"
#include "itmnav/core/se3.h"

namespace itmnav::cli {

/// A pose as the atlas commands print it: xyz, roll/pitch/yaw in degrees, the 36 covariance
/// entries and the xy sigma.
nlohmann::json poseJson(const PoseWithCovariance& p);
/// JSON on stdout, indented.
void print(const nlohmann::json& j);
/// --prefer SRC,... and --select fuse|newest.
atlas::RelationPolicy policyOf(const std::string& prefer, const std::string& select);
void addPolicyOptions(CLI::App* cmd, std::string& prefer, std::string& select);
/// `itmnav atlas merge`, under the atlas subcommand.
void addAtlasMergeCommand(CLI::App* atlas_cmd, const GlobalOptions& global);

}  // namespace itmnav::cli
