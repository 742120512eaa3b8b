#include "itmnav/io/scan_io.h"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <sstream>

#include "itmnav/core/errors.h"
#include "itmnav/core/geometry.h"
#include "itmnav/io/ply.h"
#include "itmnav/io/text_parsing.h"
#include "plain_threads.h"
#include "scan_format.h"

namespace itmnav::io {
namespace detail {

namespace {
std::string number(double v) {
  std::ostringstream s;
  s.precision(9);
  s << v;
  return s.str();
}
}  // namespace

void requireGridIndex(const FileLocation& where, const char* field, std::int64_t value, std::int64_t limit) {
  if (value < -1 || value >= limit) {
    throw ParseError(where, field, "an index in [0, " + std::to_string(limit) + ") (or -1: not organized)", std::to_string(value));
  }
}

void validateScan(const std::string& path, PolarScan& scan) {
  const FileLocation file{path, std::nullopt, std::nullopt};
  if (scan.samples.empty()) throw ParseError(file, "range", "at least one return (range > 0)", "an empty scan");
  if (scan.rows < 0 || scan.cols < 0 || (scan.rows == 0) != (scan.cols == 0) || scan.rows >= kMaxRows || scan.cols >= kMaxCols) {
    throw ParseError(file, "grid rows/cols",
                     "both 0 (unorganized) or rows in [1, " + std::to_string(kMaxRows) + ") and cols in [1, " + std::to_string(kMaxCols) + ")",
                     std::to_string(scan.rows) + " x " + std::to_string(scan.cols));
  }
  for (std::size_t i = 0; i < scan.samples.size(); ++i) {
    PolarSample& s = scan.samples[i];
    const auto at = [i] { return " (sample " + std::to_string(i) + ")"; };  // built only for an error
    if (!(std::abs(s.azimuth) <= 2 * M_PI + 1e-6)) {
      throw ParseError(file, "azimuth", "a finite angle within +-2 pi radians (degrees in a radians field?)" + at(), number(s.azimuth));
    }
    if (!(std::abs(s.elevation) <= M_PI / 2 + 1e-6)) {
      throw ParseError(file, "elevation", "a finite angle within +-pi/2 radians" + at(), number(s.elevation));
    }
    if (!(s.range > 0 && s.range <= kMaxRange)) {
      throw ParseError(file, "range", "a range in (0, " + number(kMaxRange) + "] m" + at(), number(s.range));
    }
    if (!std::isfinite(s.intensity)) throw ParseError(file, "intensity", "a finite number" + at(), number(s.intensity));
    if (scan.organized() && (s.row < 0 || s.row >= scan.rows || s.col < 0 || s.col >= scan.cols)) {
      throw ParseError(file, "row/col", "indices inside the " + std::to_string(scan.rows) + "x" + std::to_string(scan.cols) + " grid" + at(),
                       std::to_string(s.row) + "," + std::to_string(s.col));
    }
    s.azimuth = wrapTwoPi(s.azimuth);
    s.elevation = std::clamp(s.elevation, -M_PI / 2, M_PI / 2);
  }
}

std::string poseToText(const Pose& pose) {
  const Eigen::Quaterniond q(pose.rotation());
  std::ostringstream s;
  s.precision(17);
  const auto& t = pose.translation();
  s << t.x() << ' ' << t.y() << ' ' << t.z() << ' ' << q.w() << ' ' << q.x() << ' ' << q.y() << ' ' << q.z();
  return s.str();
}

Pose poseFromValues(const double v[7], const FileLocation& where) {
  for (int k = 0; k < 7; ++k) {
    if (!std::isfinite(v[k]) || (k < 3 && std::abs(v[k]) > 1e8)) {
      throw ParseError(where, "sensor_pose", "finite values (x, y, z within +-1e8 m; quaternion w, x, y, z)", number(v[k]));
    }
  }
  if (std::sqrt(v[3] * v[3] + v[4] * v[4] + v[5] * v[5] + v[6] * v[6]) < 1e-6) {
    throw ParseError(where, "sensor_pose", "a rotation quaternion of non-zero length", "0 0 0 0");
  }
  Pose pose = Pose::Identity();
  pose.translation() = Point(v[0], v[1], v[2]);
  pose.linear() = Eigen::Quaterniond(v[3], v[4], v[5], v[6]).normalized().toRotationMatrix();
  return pose;
}

}  // namespace detail

namespace {

bool startsWith(std::string_view s, std::string_view prefix) { return s.substr(0, prefix.size()) == prefix; }

/// Text scans hold printable ASCII (and UTF-8 in comments): a NUL or other control byte in the
/// first 4 KB means binary data of some other kind.
bool looksBinary(std::string_view bytes) {
  const std::size_t n = std::min<std::size_t>(bytes.size(), 4096);
  for (std::size_t i = 0; i < n; ++i) {
    const auto c = static_cast<unsigned char>(bytes[i]);
    if (c < 0x20 && c != '\n' && c != '\r' && c != '\t') return true;
  }
  return false;
}

PolarScan scanFromPly(const std::string& path, std::string_view bytes, const ScanReadOptions& options) {
  std::vector<std::string> comments;
  const TriangleMesh cloud = plyFromBytes(bytes, path, &comments);
  const auto& va = cloud.vertex_attributes;
  if (!(va.count("azimuth") && va.count("elevation") && va.count("range"))) {
    PolarScan scan = scanFromPointCloud(cloud, options.ply_origin);
    detail::validateScan(path, scan);
    return scan;
  }
  PolarScan scan;
  const auto& az = va.at("azimuth").values;
  const auto& el = va.at("elevation").values;
  const auto& rg = va.at("range").values;
  const auto* in = va.count("intensity") ? &va.at("intensity").values : nullptr;
  const auto* row = va.count("row") ? &va.at("row").values : nullptr;
  const auto* col = va.count("col") ? &va.at("col").values : nullptr;
  for (std::size_t i = 0; i < cloud.vertices.size(); ++i) {
    if (!(rg[i] >= 0)) {
      throw ParseError({path, std::nullopt, std::nullopt}, "range",
                       "a non-negative range at vertex " + std::to_string(i), std::to_string(rg[i]));
    }
    if (rg[i] == 0) continue;
    PolarSample s;
    s.azimuth = az[i];
    s.elevation = el[i];
    s.range = rg[i];
    if (in) s.intensity = static_cast<float>((*in)[i]);
    if (row) s.row = static_cast<std::int32_t>(std::clamp<double>((*row)[i], -1, detail::kMaxRows));
    if (col) s.col = static_cast<std::int32_t>(std::clamp<double>((*col)[i], -1, detail::kMaxCols));
    scan.samples.push_back(s);
  }
  for (const auto& c : comments) {
    std::istringstream words(c);
    std::string key;
    words >> key;
    const FileLocation where{path, std::nullopt, std::nullopt};
    if (key == "sensor_pose") {
      double v[7];
      for (double& x : v) {
        std::string token;
        words >> token;
        x = parseDouble(token, where, "comment sensor_pose");
      }
      scan.sensor_pose = detail::poseFromValues(v, where);
    } else if (key == "grid") {
      std::string r, c;
      words >> r >> c;
      scan.rows = static_cast<std::int32_t>(std::clamp<std::int64_t>(parseInt(r, where, "comment grid rows"), -1, detail::kMaxRows));
      scan.cols = static_cast<std::int32_t>(std::clamp<std::int64_t>(parseInt(c, where, "comment grid cols"), -1, detail::kMaxCols));
    } else if (key == "sensor") {
      words >> scan.sensor;
    }
  }
  detail::validateScan(path, scan);
  return scan;
}

}  // namespace

std::string detectScanFormat(const std::string& path) {
  const std::string text = readWholeFile(path);
  if (detail::isBinaryScan(text)) return "itmnav-binary";
  if (startsWith(text, "ply")) return "ply";
  return detail::csvScanKind(text);
}

PolarScan readScan(const std::string& path, const ScanReadOptions& options) {
  const FileBytes file(path);
  if (startsWith(file.view(), "ply")) return scanFromPly(path, file.view(), options);
  return scanFromBytes(file.view(), path);
}

PolarScan scanFromBytes(std::string_view bytes, const std::string& path) {
  if (!detail::isBinaryScan(bytes) && looksBinary(bytes)) {
    throw ParseError({path, std::nullopt, 0}, "content", "a polar scan (itmnav CSV or binary, Ouster or Velodyne CSV, PLY)",
                     "not a scan: binary data beginning " + std::string(bytes.substr(0, 8)));
  }
  PolarScan scan = detail::isBinaryScan(bytes) ? detail::readScanBinaryBytes(path, bytes) : detail::readScanCsvText(path, bytes);
  detail::validateScan(path, scan);
  return scan;
}

void writeScan(const std::string& path, const PolarScan& scan) {
  const std::string ext = std::filesystem::path(path).extension().string();
  if (ext == ".csv") writeScanCsv(path, scan);
  else if (ext == ".ply") writeScanPly(path, scan);
  else writeScanBinary(path, scan);
}

void writeScanPly(const std::string& path, const PolarScan& scan) {
  TriangleMesh cloud;
  cloud.vertices.reserve(scan.samples.size());
  auto& az = cloud.vertex_attributes["azimuth"];
  auto& el = cloud.vertex_attributes["elevation"];
  auto& rg = cloud.vertex_attributes["range"];
  auto& in = cloud.vertex_attributes["intensity"];
  auto& row = cloud.vertex_attributes["row"];
  auto& col = cloud.vertex_attributes["col"];
  row.type = col.type = "int";
  for (const auto& s : scan.samples) {
    cloud.vertices.push_back(polarToCartesian(s));
    az.values.push_back(s.azimuth);
    el.values.push_back(s.elevation);
    rg.values.push_back(s.range);
    in.values.push_back(s.intensity);
    row.values.push_back(s.row);
    col.values.push_back(s.col);
  }
  PlyWriteOptions options;
  options.comments = {"itmnav-scan 1", "sensor_pose " + detail::poseToText(scan.sensor_pose),
                      "grid " + std::to_string(scan.rows) + " " + std::to_string(scan.cols)};
  if (!scan.sensor.empty()) options.comments.push_back("sensor " + scan.sensor);
  writePly(path, cloud, options);
}

PolarScan scanFromPointCloud(const TriangleMesh& cloud, const Point& origin) {
  PolarScan scan;
  scan.sensor_pose = Pose::Identity();
  scan.sensor_pose.translation() = origin;
  const auto* in = cloud.vertex_attributes.count("intensity") ? &cloud.vertex_attributes.at("intensity").values : nullptr;
  // Every point's direction (an arc tangent and an arc sine each: most of reading a large
  // cloud) in stretches on several threads, then the points with a range kept in order.
  const std::size_t n = cloud.vertices.size();
  std::vector<PolarSample>& all = scan.samples;
  all.resize(n);
  constexpr std::size_t kStretch = 1 << 16;
  forEachOnPlainThreads((n + kStretch - 1) / kStretch, [&](std::size_t k) {
    for (std::size_t i = k * kStretch; i < std::min(n, (k + 1) * kStretch); ++i) {
      all[i] = cartesianToPolar(cloud.vertices[i] - origin);
      if (in) all[i].intensity = static_cast<float>((*in)[i]);
    }
  });
  all.erase(std::remove_if(all.begin(), all.end(), [](const PolarSample& s) { return !(s.range > 0); }), all.end());
  return scan;
}

}  // namespace itmnav::io
