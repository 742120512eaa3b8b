// Internal: per-format scan readers behind readScan().
#pragma once

#include <string>

#include "itmnav/core/errors.h"
#include "itmnav/core/types.h"
#include "itmnav/io/text_parsing.h"

namespace itmnav::io::detail {

PolarScan readScanCsvText(const std::string& path, std::string_view text);
PolarScan readScanBinaryBytes(const std::string& path, std::string_view bytes);
bool isBinaryScan(std::string_view bytes);
/// Header kind of a CSV scan, or empty.
std::string csvScanKind(const std::string& text);
/// The rules every scan obeys whatever its format, checked after reading: at least one return;
/// finite values; azimuth within +-2 pi (then wrapped to [0, 2 pi)), elevation within +-pi/2,
/// range in (0, kMaxRange]; a grid of non-negative size (both or neither), rows below kMaxRows,
/// columns below kMaxCols, and every row/col inside it when it is organized. Throws ParseError
/// naming the file and the sample.
void validateScan(const std::string& path, PolarScan& scan);
/// Row or column index check for readers that see them one line at a time.
void requireGridIndex(const FileLocation& where, const char* field, std::int64_t value, std::int64_t limit);
/// The same at a reader's current line, its location built only for an error (the check runs
/// twice per row of a scan).
inline void requireGridIndex(const LineReader& where, const char* field, std::int64_t value, std::int64_t limit) {
  if (value < -1 || value >= limit) requireGridIndex(where.location(), field, value, limit);
}
std::string poseToText(const Pose& pose);
/// A pose from t (x, y, z) and q (w, x, y, z): finite, |t| within 1e8 m, |q| not zero.
Pose poseFromValues(const double v[7], const FileLocation& where);

/// No LIDAR measures 100 km: a larger range is a unit error (or no range at all).
constexpr double kMaxRange = 1e5;
constexpr std::int64_t kMaxRows = 1000000;
constexpr std::int64_t kMaxCols = 10000000;

}  // namespace itmnav::io::detail
