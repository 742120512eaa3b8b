#include "cli_util.h"
#include "progress.h"

#include "itmnav/core/geometry.h"

#include "itmnav/core/errors.h"
#include "itmnav/io/atomic_file.h"

#include <charconv>
#include <cmath>
#include <filesystem>
#include <cstdio>
#include <sstream>

namespace itmnav::cli {

namespace {
/// No site a rover drives is 10,000 km across: a larger coordinate is a typo, and would
/// overflow the single-precision geometry downstream.
constexpr double kMaxCoordinate = 1e7;
}  // namespace

std::vector<double> parseNumberList(const std::string& text, const std::string& flag, std::size_t min_count,
                                    std::size_t max_count) {
  std::vector<double> values;
  std::stringstream in(text);
  std::string item;
  while (std::getline(in, item, ',')) {
    try {
      std::size_t used = 0;
      const double v = std::stod(item, &used);
      if (used != item.size() || !std::isfinite(v)) throw std::invalid_argument(item);
      if (std::abs(v) > kMaxCoordinate) {
        throw CLI::ValidationError(flag, "expected coordinates within +-" + std::to_string(static_cast<long>(kMaxCoordinate)) +
                                             " m, got '" + item + "'");
      }
      values.push_back(v);
    } catch (const CLI::ValidationError&) {
      throw;
    } catch (const std::exception&) {
      throw CLI::ValidationError(flag, "expected numbers separated by commas, got '" + text + "'");
    }
  }
  if (values.size() < min_count || values.size() > max_count) {
    throw CLI::ValidationError(flag, "expected " + std::to_string(min_count) + " to " + std::to_string(max_count) +
                                         " comma-separated numbers, got '" + text + "'");
  }
  return values;
}

Pose parseSixDof(const std::string& text, const std::string& flag) {
  const std::vector<double> v = parseNumberList(text, flag, 6, 6);
  return makePose(Point(v[0], v[1], v[2]), v[5] * kDegree, v[4] * kDegree, v[3] * kDegree);
}

CLI::Validator finiteIn(double lo, double hi, bool open_lo, bool open_hi) {
  std::ostringstream range;
  range << (open_lo ? "(" : "[") << lo << ", " << hi << (open_hi ? ")" : "]");
  const std::string text = range.str();
  return CLI::Validator(
      [=](std::string& value) -> std::string {
        double v = 0;
        std::size_t used = 0;
        try {
          v = std::stod(value, &used);
        } catch (const std::exception&) {
          used = 0;
        }
        const bool ok = used == value.size() && std::isfinite(v) && (open_lo ? v > lo : v >= lo) && (open_hi ? v < hi : v <= hi);
        return ok ? std::string() : "expected a finite number in " + text + ", got '" + value + "'";
      },
      "NUMBER in " + text);
}

CLI::Validator seedValue() {
  return CLI::Validator(
      [](std::string& value) -> std::string {
        std::uint64_t v = 0;
        const char* end = value.data() + value.size();
        const auto [ptr, ec] = std::from_chars(value.data(), end, v);
        if (value.empty() || ec != std::errc() || ptr != end) {
          return "expected a whole number in [0, 18446744073709551615], got '" + value + "'";
        }
        return {};
      },
      "SEED in [0, 2^64-1]");
}

CLI::Validator writableOutputFile() {
  return CLI::Validator(
      [](std::string& value) -> std::string {
        try {
          io::requireWritableFile(value, "output");
        } catch (const Error& e) {
          return e.what();
        }
        return {};
      },
      "FILE (writable)");
}

CLI::Validator wholeIn(long long lo, long long hi) {
  const std::string text = "[" + std::to_string(lo) + ", " + std::to_string(hi) + "]";
  return CLI::Validator(
      [=](std::string& value) -> std::string {
        long long v = 0;
        const char* end = value.data() + value.size();
        const auto [ptr, ec] = std::from_chars(value.data(), end, v);
        if (value.empty() || ec != std::errc() || ptr != end || v < lo || v > hi) {
          return "expected a whole number in " + text + ", got '" + value + "'";
        }
        return {};
      },
      "INT in " + text);
}

namespace {
bool sameFile(const std::string& a, const std::string& b) {
  namespace fs = std::filesystem;
  std::error_code ec;
  if (fs::exists(a, ec) && fs::exists(b, ec)) return fs::equivalent(a, b, ec);
  return fs::weakly_canonical(a, ec) == fs::weakly_canonical(b, ec);
}
}  // namespace

void refuseOverwritingInputs(const std::vector<std::pair<std::string, std::string>>& outputs, const std::vector<std::string>& inputs) {
  for (std::size_t i = 0; i < outputs.size(); ++i) {
    const auto& [flag, path] = outputs[i];
    if (path.empty()) continue;
    for (const std::string& in : inputs)
      if (!in.empty() && sameFile(path, in))
        throw CLI::ValidationError(flag, "'" + path + "' is the input '" + in + "': refusing to overwrite it");
    for (std::size_t j = 0; j < i; ++j)
      if (!outputs[j].second.empty() && sameFile(path, outputs[j].second))
        throw CLI::ValidationError(flag, "'" + path + "' is also " + outputs[j].first + "'s output: refusing to overwrite it");
  }
}

double elapsedMs(std::chrono::steady_clock::time_point start) {
  return std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start).count();
}

void progress(const std::string& line) {
  if (quiet()) return;
  std::fprintf(stderr, "%s\n", line.c_str());
  std::fflush(stderr);
}

}  // namespace itmnav::cli

namespace itmnav::cli {
Eigen::Vector3d parsePoint(const std::string& text, const std::string& flag) {
  const std::vector<double> v = parseNumberList(text, flag, 2, 3);
  return {v[0], v[1], v.size() > 2 ? v[2] : std::nan("")};
}
}  // namespace itmnav::cli

namespace itmnav::cli {
void finishExperiment(const std::string& table, const nlohmann::json& result, const std::string& out,
                      std::chrono::steady_clock::time_point start) {
  std::printf("%s", table.c_str());
  std::printf("wall time %.0f s\n", elapsedMs(start) / 1000);
  if (out.empty()) return;
  io::AtomicFile f(out, false);
  f.stream() << result.dump(2) << "\n";
  f.commit();
}
}  // namespace itmnav::cli
