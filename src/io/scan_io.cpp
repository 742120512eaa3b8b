#include "itmnav/io/scan_io.h"

#include <filesystem>
#include <sstream>

#include "itmnav/core/errors.h"
#include "itmnav/core/geometry.h"
#include "itmnav/io/ply.h"
#include "itmnav/io/text_parsing.h"
#include "scan_format.h"

namespace itmnav::io {
namespace detail {

void requireReturns(const std::string& path, const PolarScan& scan) {
  if (scan.samples.empty()) {
    throw ParseError({path, std::nullopt, std::nullopt}, "range", "at least one return (range > 0)",
                     "an empty scan");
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

Pose poseFromValues(const double v[7]) {
  Pose pose = Pose::Identity();
  pose.translation() = Point(v[0], v[1], v[2]);
  pose.linear() = Eigen::Quaterniond(v[3], v[4], v[5], v[6]).normalized().toRotationMatrix();
  return pose;
}

}  // namespace detail

namespace {

bool startsWith(const std::string& s, const char* prefix) { return s.rfind(prefix, 0) == 0; }

PolarScan scanFromPly(const std::string& path, const ScanReadOptions& options) {
  std::vector<std::string> comments;
  const TriangleMesh cloud = readPly(path, &comments);
  const auto& va = cloud.vertex_attributes;
  if (!(va.count("azimuth") && va.count("elevation") && va.count("range"))) {
    PolarScan scan = scanFromPointCloud(cloud, options.ply_origin);
    detail::requireReturns(path, scan);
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
    s.azimuth = wrapTwoPi(az[i]);
    s.elevation = el[i];
    s.range = rg[i];
    if (in) s.intensity = static_cast<float>((*in)[i]);
    if (row) s.row = static_cast<std::int32_t>((*row)[i]);
    if (col) s.col = static_cast<std::int32_t>((*col)[i]);
    scan.samples.push_back(s);
  }
  for (const auto& c : comments) {
    std::istringstream words(c);
    std::string key;
    words >> key;
    if (key == "sensor_pose") {
      double v[7];
      for (double& x : v) words >> x;
      if (words) scan.sensor_pose = detail::poseFromValues(v);
    } else if (key == "grid") {
      words >> scan.rows >> scan.cols;
      if (!words) scan.rows = scan.cols = 0;
    } else if (key == "sensor") {
      words >> scan.sensor;
    }
  }
  detail::requireReturns(path, scan);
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
  const std::string bytes = readWholeFile(path);
  if (detail::isBinaryScan(bytes)) return detail::readScanBinaryBytes(path, bytes);
  if (startsWith(bytes, "ply")) return scanFromPly(path, options);
  return detail::readScanCsvText(path, bytes);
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
  scan.samples.reserve(cloud.vertices.size());
  for (std::size_t i = 0; i < cloud.vertices.size(); ++i) {
    PolarSample s = cartesianToPolar(cloud.vertices[i] - origin);
    if (!(s.range > 0)) continue;
    if (in) s.intensity = static_cast<float>((*in)[i]);
    scan.samples.push_back(s);
  }
  return scan;
}

}  // namespace itmnav::io
