// Polar scans on disk.
//
// Formats (detected from content, not from the file name, when reading):
//  * itmnav CSV  — '#' comment lines, then the header `azimuth_rad,elevation_rad,range_m,intensity,row,col`.
//    Comments carry metadata: `# itmnav-scan 1`, `# sensor NAME`, `# grid ROWS COLS`,
//    `# sensor_pose TX TY TZ QW QX QY QZ` (sensor frame -> world frame). row/col are -1 when the
//    scan is unorganized. Range 0 is a no-return and is skipped.
//  * Ouster CSV  — header `row,col,azimuth_deg,elevation_deg,range_m,reflectivity,...`
//    (azimuth counter-clockwise from +x, as ours); `rows=R cols=C` in a comment gives the grid.
//  * Velodyne CSV — header `packet,block,firing_seq,laser_id,elevation_deg,azimuth_deg,range_m,...`
//    (azimuth clockwise from +y: converted to ours); rows are lasers sorted top-down, columns firings.
//  * itmnav binary (`.pscan`) — little-endian: "ITMSCAN1", u32 version, u32 reserved,
//    f64[7] pose (t, q wxyz), i32 rows, i32 cols, u32 name length + name bytes, u64 count, then
//    count x {f32 azimuth, f32 elevation, f32 range, f32 intensity, i32 row, i32 col}.
//  * PLY — a point cloud; vertex properties azimuth/elevation/range are used when present
//    (our own scan PLYs), else x,y,z are converted to polar about `ScanReadOptions::ply_origin`.
#pragma once

#include <string>
#include <string_view>

#include "itmnav/core/types.h"

namespace itmnav::io {

struct ScanReadOptions {
  /// Origin (in the PLY's frame) about which a plain point cloud is converted to polar.
  Point ply_origin = Point::Zero();
};

/// Reads any supported scan. Throws FileError, ParseError (bad number, NaN or negative range,
/// truncated binary, unknown header) and ParseError for a scan without a single return.
PolarScan readScan(const std::string& path, const ScanReadOptions& options = {});
/// The scan held in `bytes`, itmnav binary or CSV (an Atlas payload); `path` names it in errors.
PolarScan scanFromBytes(std::string_view bytes, const std::string& path = "scan");

/// Writes by extension: `.csv` -> itmnav CSV, `.ply` -> PLY (xyz in the sensor frame plus
/// azimuth, elevation, range, intensity, row, col), anything else -> binary. Atomic.
void writeScan(const std::string& path, const PolarScan& scan);

void writeScanCsv(const std::string& path, const PolarScan& scan);
void writeScanBinary(const std::string& path, const PolarScan& scan);
/// The bytes writeScanBinary() writes.
std::string scanBinaryBytes(const PolarScan& scan);
void writeScanPly(const std::string& path, const PolarScan& scan);

/// A point cloud (mesh vertices) converted to an unorganized polar scan about `origin`;
/// the scan's pose is a pure translation to `origin`. Points at the origin are dropped.
PolarScan scanFromPointCloud(const TriangleMesh& cloud, const Point& origin);

/// Name of the detected on-disk format ("itmnav-csv", "ouster-csv", "velodyne-csv",
/// "itmnav-binary", "ply"), or empty when the file is not a scan.
std::string detectScanFormat(const std::string& path);

}  // namespace itmnav::io
