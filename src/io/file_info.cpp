#include "itmnav/io/file_info.h"

#include <algorithm>
#include <fstream>

#include "itmnav/core/dem.h"
#include "itmnav/core/errors.h"
#include "itmnav/core/geometry.h"
#include "itmnav/io/dem_io.h"
#include "itmnav/io/ply.h"
#include "itmnav/io/text_parsing.h"
#include "itmnav/io/scan_io.h"

namespace itmnav::io {
namespace {

using nlohmann::json;

std::string firstBytes(const std::string& path, std::size_t n) {
  requireReadableFile(path);
  std::ifstream in(path, std::ios::binary);
  if (!in) throw FileError(path, "cannot open file (missing or unreadable)");
  std::string s(n, '\0');
  in.read(s.data(), static_cast<std::streamsize>(n));
  s.resize(static_cast<std::size_t>(in.gcount()));
  return s;
}

json describeScan(const std::string& path, const std::string& format) {
  const PolarScan scan = readScan(path);
  double rmin = scan.samples.front().range, rmax = rmin;
  for (const auto& s : scan.samples) {
    rmin = std::min(rmin, s.range);
    rmax = std::max(rmax, s.range);
  }
  const auto& t = scan.sensor_pose.translation();
  const Eigen::Quaterniond q(scan.sensor_pose.rotation());
  return {{"kind", "scan"},
          {"format", format},
          {"returns", scan.samples.size()},
          {"organized", scan.organized()},
          {"rows", scan.rows},
          {"cols", scan.cols},
          {"sensor", scan.sensor},
          {"sensor_pose", {{"translation", {t.x(), t.y(), t.z()}}, {"quaternion_wxyz", {q.w(), q.x(), q.y(), q.z()}}}},
          {"range_min_m", rmin},
          {"range_max_m", rmax},
          {"bounds", boundsToJson(scanBounds(scan))}};
}

json describeMesh(const std::string& path) {
  const PlyHeaderInfo header = readPlyHeader(path);
  const TriangleMesh mesh = readPly(path);
  const auto& va = mesh.vertex_attributes;
  if (mesh.triangles.empty() && va.count("azimuth") && va.count("elevation") && va.count("range")) {
    return describeScan(path, "ply");
  }
  json vertex_attrs = json::array(), face_attrs = json::array();
  for (const auto& [name, a] : mesh.vertex_attributes) vertex_attrs.push_back(name);
  for (const auto& [name, a] : mesh.face_attributes) face_attrs.push_back(name);
  return {{"kind", mesh.triangles.empty() ? "point_cloud" : "mesh"},
          {"format", "ply-" + header.format},
          {"vertices", mesh.vertices.size()},
          {"triangles", mesh.triangles.size()},
          {"vertex_attributes", vertex_attrs},
          {"face_attributes", face_attrs},
          {"bounds", boundsToJson(meshBounds(mesh))}};
}

json describeDem(const std::string& path, const std::string& driver) {
  const Dem dem = readDem(path);
  Bounds b;
  std::size_t missing = 0;
  for (int r = 0; r < dem.rows; ++r) {
    for (int c = 0; c < dem.cols; ++c) {
      if (dem.missing(r, c)) {
        ++missing;
        continue;
      }
      b.add(Point(dem.centerX(c), dem.centerY(r), dem.at(r, c)));
    }
  }
  json bounds = boundsToJson(b);
  bounds["min"][0] = dem.origin_x;
  bounds["max"][0] = dem.origin_x + dem.width();
  bounds["min"][1] = dem.origin_y - dem.height();
  bounds["max"][1] = dem.origin_y;
  return {{"kind", "dem"},       {"format", driver},     {"cols", dem.cols},
          {"rows", dem.rows},    {"cell_size", {dem.cell_x, dem.cell_y}},
          {"cells", dem.z.size()}, {"missing", missing}, {"bounds", bounds}};
}

}  // namespace

json boundsToJson(const Bounds& bounds) {
  if (bounds.empty()) return nullptr;
  return {{"min", {bounds.min.x(), bounds.min.y(), bounds.min.z()}},
          {"max", {bounds.max.x(), bounds.max.y(), bounds.max.z()}}};
}

json describeFile(const std::string& path) {
  const std::string head = firstBytes(path, 4096);
  json out;
  if (head.rfind("ply", 0) == 0) {
    out = describeMesh(path);
  } else if (const std::string scan_format = detectScanFormat(path); !scan_format.empty()) {
    out = describeScan(path, scan_format);
  } else if (const std::string driver = demDriverName(path); !driver.empty()) {
    out = describeDem(path, driver);
  } else {
    throw ParseError({path, std::nullopt, 0}, "content",
                     "a polar scan (CSV/binary/PLY), a PLY mesh or a DEM GDAL can read", "none of these");
  }
  out["file"] = path;
  return out;
}

}  // namespace itmnav::io
