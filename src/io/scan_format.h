// Internal: per-format scan readers behind readScan().
#pragma once

#include <string>

#include "itmnav/core/types.h"

namespace itmnav::io::detail {

PolarScan readScanCsvText(const std::string& path, const std::string& text);
PolarScan readScanBinaryBytes(const std::string& path, const std::string& bytes);
bool isBinaryScan(const std::string& bytes);
/// Header kind of a CSV scan, or empty.
std::string csvScanKind(const std::string& text);
void requireReturns(const std::string& path, const PolarScan& scan);
std::string poseToText(const Pose& pose);
Pose poseFromValues(const double v[7]);

}  // namespace itmnav::io::detail
