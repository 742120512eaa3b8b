// Helpers shared by the subcommands.
#pragma once

#include <CLI/CLI.hpp>
#include <Eigen/Core>
#include <nlohmann/json.hpp>
#include <chrono>
#include <optional>
#include <string>
#include <vector>

#include "itmnav/core/types.h"

namespace itmnav::cli {

/// Options every subcommand sees.
struct GlobalOptions {
  std::string config_file;
};

/// "X,Y" or "X,Y,Z" style lists of numbers; throws CLI::ValidationError naming the flag.
std::vector<double> parseNumberList(const std::string& text, const std::string& flag, std::size_t min_count,
                                    std::size_t max_count);

/// "X,Y[,Z]" as a point; a missing Z is NaN (the surface under X, Y).
Eigen::Vector3d parsePoint(const std::string& text, const std::string& flag);
/// "x,y,z,roll,pitch,yaw" in metres and degrees (yaw about z, then pitch, then roll).
Pose parseSixDof(const std::string& text, const std::string& flag);

/// A CLI11 check: a finite number in [lo, hi] (an open end when `open_lo` / `open_hi`).
CLI::Validator finiteIn(double lo, double hi, bool open_lo = false, bool open_hi = false);

/// A CLI11 check for --seed: a whole number in [0, 2^64 - 1] (a negative or larger value once
/// wrapped or saturated, so that different seeds gave the same world).
CLI::Validator seedValue();

/// A CLI11 check for an output file: its folder exists and takes new files, and it is not a
/// folder itself (io::requireWritableFile), so a long run does not fail at its very end.
CLI::Validator writableOutputFile();

/// A CLI11 check: a whole number in [lo, hi].
CLI::Validator wholeIn(long long lo, long long hi);

/// Refuses, before any work, an output (flag, path) that is one of the inputs or another output
/// (the same file by any path): CLI::ValidationError naming the flag. Empty paths are skipped.
void refuseOverwritingInputs(const std::vector<std::pair<std::string, std::string>>& outputs, const std::vector<std::string>& inputs);

/// Milliseconds since `start`.
double elapsedMs(std::chrono::steady_clock::time_point start);

/// Progress lines go to stderr so stdout stays machine-readable.
void progress(const std::string& line);

/// Prints an experiment's table and wall time; writes its JSON to `out` unless empty.
void finishExperiment(const std::string& table, const nlohmann::json& result, const std::string& out,
                      std::chrono::steady_clock::time_point start);

}  // namespace itmnav::cli
