// Plain data shared by every module. Units: metres and radians. Frames are named per field.
#pragma once

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <cstdint>
#include <limits>
#include <map>
#include <string>
#include <vector>

namespace itmnav {

using Point = Eigen::Vector3d;
using Vector = Eigen::Vector3d;
using Triangle = Eigen::Vector3i;
/// Rigid transform; `Pose` of a sensor maps sensor-frame points into the world frame.
using Pose = Eigen::Isometry3d;

/// One LIDAR return in the sensor frame.
/// Azimuth: counter-clockwise about +z from +x, in [0, 2*pi). Elevation: from the xy-plane,
/// positive up, in [-pi/2, pi/2]. Direction = (cos el cos az, cos el sin az, sin el).
struct PolarSample {
  double azimuth = 0;    ///< radians
  double elevation = 0;  ///< radians
  double range = 0;      ///< metres, > 0 (no-returns are not stored)
  float intensity = 0;   ///< sensor units (reflectivity), 0 when unknown
  std::int32_t row = -1; ///< organized scans: row in the sensor's grid, else -1
  std::int32_t col = -1; ///< organized scans: column in the sensor's grid, else -1
};

/// A single-viewpoint scan in native polar form. Only returns are stored; on an organized scan
/// a missing (row, col) is a no-return.
struct PolarScan {
  Pose sensor_pose = Pose::Identity();  ///< sensor frame -> world frame
  std::vector<PolarSample> samples;
  std::int32_t rows = 0;  ///< > 0 when the scan is organized (row/col valid on every sample)
  std::int32_t cols = 0;
  std::string sensor;     ///< free-form sensor name, e.g. "sick360", "OS-0-128"

  bool organized() const { return rows > 0 && cols > 0; }
};

/// A per-vertex or per-face attribute column. `type` is the PLY scalar type it is stored as.
struct Attribute {
  std::string type = "float";
  std::vector<double> values;
};

/// Indexed triangle mesh with optional named attributes (one value per vertex / per face).
struct TriangleMesh {
  std::vector<Point> vertices;
  std::vector<Triangle> triangles;
  std::map<std::string, Attribute> vertex_attributes;
  std::map<std::string, Attribute> face_attributes;
};

/// Axis-aligned bounding box; empty() until a point is added.
struct Bounds {
  Point min = Point::Constant(std::numeric_limits<double>::infinity());
  Point max = Point::Constant(-std::numeric_limits<double>::infinity());
  void add(const Point& p) {
    min = min.cwiseMin(p);
    max = max.cwiseMax(p);
  }
  bool empty() const { return min.x() > max.x(); }
};

}  // namespace itmnav
