// itmnav from Python: scans and ITMs as NumPy views, planning and simulated missions with the
// GIL released, library errors as itmnav.Error with the library's message.
#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>

#include <cstddef>
#include <memory>

#include "config.h"
#include "convert.h"
#include "itmnav/core/errors.h"
#include "itmnav/experiments/sim_mission.h"
#include "itmnav/io/dem_io.h"
#include "itmnav/io/scan_io.h"
#include "itmnav/planning/planner.h"
#include "itmnav/report/json.h"
#include "itmnav/sim/world_io.h"
#include "itmnav/spatial/ray_caster.h"
#include "itmnav/terrain/dem_mesh.h"
#include "itmnav/terrain/itm.h"
#include "itmnav/terrain/scan_to_itm.h"

namespace itmnav::python {
namespace {

struct Scan {
  std::shared_ptr<const PolarScan> scan;
  std::string path;
};

struct ItmObject {
  std::shared_ptr<const terrain::Itm> itm;
  nlohmann::json report;
  std::string frame;
};

/// A read-only NumPy view of `count` records of `T` starting at `first`, `stride` bytes apart,
/// `width` values per record (0: a 1-D array); `owner` (the Python object) is kept alive by it.
template <class T>
py::array view(const py::object& owner, const void* first, std::size_t count, std::size_t stride, std::size_t width = 0) {
  std::vector<py::ssize_t> shape{static_cast<py::ssize_t>(count)}, strides{static_cast<py::ssize_t>(stride)};
  if (width > 0) {
    shape.push_back(static_cast<py::ssize_t>(width));
    strides.push_back(static_cast<py::ssize_t>(sizeof(T)));
  }
  static const T empty{};
  py::array a(py::dtype::of<T>(), shape, strides, count ? first : &empty, owner);
  py::detail::array_proxy(a.ptr())->flags &= ~py::detail::npy_api::NPY_ARRAY_WRITEABLE_;
  return a;
}

template <class Field>
py::array sampleColumn(const py::object& self, std::size_t offset) {
  const Scan& s = self.cast<const Scan&>();
  const auto* base = reinterpret_cast<const char*>(s.scan->samples.data());
  return view<Field>(self, base + offset, s.scan->samples.size(), sizeof(PolarSample));
}

py::array pointsView(const py::object& self, const std::vector<Point>& points) {
  static_assert(sizeof(Point) == 3 * sizeof(double), "Point is three packed doubles");
  return view<double>(self, points.data(), points.size(), sizeof(Point), 3);
}

Scan readScan(const std::string& path) {
  py::gil_scoped_release release;
  return {std::make_shared<const PolarScan>(io::readScan(path)), path};
}

/// Keyword arguments over `sections` plus a --config file below them.
cli::PipelineConfig configFrom(const py::kwargs& kwargs, const std::vector<std::string>& sections, const std::string& function,
                               const std::vector<std::string>& skip, const std::string& config_file = "") {
  YAML::Node root = config_file.empty() ? YAML::Node(YAML::NodeType::Map) : YAML::LoadFile(config_file);
  const YAML::Node extra = kwargsToConfig(kwargs, sections, function, skip);
  for (const auto& section : extra)
    for (const auto& field : section.second) root[section.first.as<std::string>()][field.first.as<std::string>()] = field.second;
  return cli::configFromYaml(root, function + "() keyword arguments" + (config_file.empty() ? "" : " over " + config_file));
}

planning::RoverModel roverFrom(const py::object& rover, const planning::RoverModel& base) {
  if (rover.is_none()) return base;
  if (py::isinstance<py::str>(rover)) return cli::loadRover(rover.cast<std::string>(), base);
  if (!py::isinstance<py::dict>(rover)) throw py::type_error("rover: expected None, a rover YAML path or a dict of rover fields");
  YAML::Node node(YAML::NodeType::Map);
  for (const auto& [k, v] : rover.cast<py::dict>()) node[std::string(py::str(k))] = toYaml(v, "rover." + std::string(py::str(k)));
  return cli::roverFromYaml(node, base, "rover=");
}

ItmObject mesh(const py::object& scan_or_path, const py::kwargs& kwargs) {
  if (!py::isinstance<py::str>(scan_or_path) && !py::isinstance<Scan>(scan_or_path))
    throw py::type_error("mesh(): scan must be an itmnav.Scan or a scan file's path, got " +
                         std::string(py::str(scan_or_path.get_type().attr("__name__"))));
  const std::string frame = kwargs.contains("frame") ? kwargs["frame"].cast<std::string>() : "sensor";
  if (frame != "sensor" && frame != "world") throw py::value_error("mesh(): frame must be 'sensor' or 'world', got '" + frame + "'");
  const cli::PipelineConfig config = configFrom(kwargs, {"triangulation", "filters", "decimation"}, "itmnav.mesh", {"frame", "bound"});
  terrain::ItmPipelineOptions options = config.itm;
  if (kwargs.contains("bound")) {
    const std::string bound = kwargs["bound"].cast<std::string>();
    if (!terrain::parseDecimationBound(bound, options.decimation.bound))
      throw py::value_error("mesh(): bound must be 'both', 'line-of-sight' or 'points', got '" + bound + "'");
  }
  const Scan scan = py::isinstance<py::str>(scan_or_path) ? readScan(scan_or_path.cast<std::string>()) : scan_or_path.cast<Scan>();
  py::gil_scoped_release release;
  const terrain::ItmPipelineResult r = terrain::buildItmFromScan(*scan.scan, options);
  ItmObject out;
  out.itm = std::make_shared<const terrain::Itm>(terrain::buildItm(frame == "world" ? terrain::worldFrameMesh(r.decimated) : r.decimated.mesh));
  out.report = report::toJson(r.report);
  out.report["frame"] = frame;
  if (!scan.path.empty()) out.report["scan"] = scan.path;
  out.frame = frame;
  return out;
}

ItmObject demItm(const std::string& path) {
  py::gil_scoped_release release;
  const Dem dem = io::readDem(path);
  ItmObject out;
  out.itm = std::make_shared<const terrain::Itm>(terrain::buildItm(terrain::demToMesh(dem)));
  out.report = {{"dem", path}, {"cells", out.itm->cellCount()}, {"cell_size_m", {dem.cell_x, dem.cell_y}}};
  out.frame = "dem";
  return out;
}

py::dict plan(const ItmObject& itm, const py::object& start, const py::object& goal, const std::string& cost, const py::object& rover,
              const py::kwargs& kwargs) {
  const Point from = toPoint(start, "start"), to = toPoint(goal, "goal");
  py::kwargs all = kwargs;
  all["cost"] = cost;
  const cli::PipelineConfig config = configFrom(all, {"planner"}, "itmnav.plan", {});
  planning::PlannerOptions options = config.mission.local;
  options.rover = roverFrom(rover, config.rover);
  nlohmann::json j;
  {
    py::gil_scoped_release release;
    j = report::planToJson(planning::plan(*itm.itm, from, to, options), *itm.itm);
  }
  py::dict d = toPython(j);
  py::module_ np = py::module_::import("numpy");
  d["cells"] = np.attr("asarray")(d["cells"], "int64");
  for (const char* key : {"waypoints", "spline"})
    if (d.contains(key)) d[key] = np.attr("asarray")(d[key], "float64").attr("reshape")(-1, 3);
  return d;
}

py::dict runMission(const std::string& world_dir, const py::object& start, const py::object& goal, std::uint64_t seed,
                    const py::object& rover, const std::string& localization, int max_legs, const std::string& config_file,
                    const py::kwargs& kwargs) {
  const Point from = toPoint(start, "start"), to = toPoint(goal, "goal");
  const cli::PipelineConfig config =
      configFrom(kwargs, {"mission", "segmentation", "controller", "odometry", "odometry_noise", "rover_sim", "planner", "global_planner",
                          "triangulation", "filters", "decimation", "lidar"},
                 "itmnav.run_mission", {}, config_file);
  experiments::SimMissionOptions o = cli::simMissionOptions(config, roverFrom(rover, config.rover), seed);
  o.mission.max_legs = max_legs;
  o.mission.localization = navigation::parseLocalization(localization);
  nlohmann::json j;
  {
    py::gil_scoped_release release;
    const sim::World world = sim::readWorld(world_dir);
    const spatial::RayCaster caster(world.mesh);
    j = experiments::missionJson(experiments::runSimulatedMission(world, caster, from, to, o));
  }
  return toPython(j);
}

}  // namespace

PYBIND11_MODULE(_itmnav, m) {
  m.doc() = "itmnav: LIDAR scans to irregular triangular meshes, rover path planning and over-the-horizon navigation";
  m.attr("__version__") = ITMNAV_VERSION;
  py::register_exception<itmnav::Error>(m, "Error", PyExc_RuntimeError);

  py::class_<Scan>(m, "Scan", "A single-viewpoint scan in native polar form; its columns are read-only NumPy views")
      .def_property_readonly("azimuth", [](py::object s) { return sampleColumn<double>(s, offsetof(PolarSample, azimuth)); }, "radians")
      .def_property_readonly("elevation", [](py::object s) { return sampleColumn<double>(s, offsetof(PolarSample, elevation)); }, "radians")
      .def_property_readonly("range", [](py::object s) { return sampleColumn<double>(s, offsetof(PolarSample, range)); }, "metres")
      .def_property_readonly("intensity", [](py::object s) { return sampleColumn<float>(s, offsetof(PolarSample, intensity)); })
      .def_property_readonly("row", [](py::object s) { return sampleColumn<std::int32_t>(s, offsetof(PolarSample, row)); }, "-1 when unorganized")
      .def_property_readonly("col", [](py::object s) { return sampleColumn<std::int32_t>(s, offsetof(PolarSample, col)); }, "-1 when unorganized")
      .def_property_readonly("rows", [](const Scan& s) { return s.scan->rows; })
      .def_property_readonly("cols", [](const Scan& s) { return s.scan->cols; })
      .def_property_readonly("organized", [](const Scan& s) { return s.scan->organized(); })
      .def_property_readonly("sensor", [](const Scan& s) { return s.scan->sensor; })
      .def_property_readonly("path", [](const Scan& s) { return s.path; })
      .def_property_readonly("sensor_pose", [](const Scan& s) {
        py::array_t<double> a({4, 4});
        const Eigen::Matrix4d t = s.scan->sensor_pose.matrix();
        for (int r = 0; r < 4; ++r)
          for (int c = 0; c < 4; ++c) a.mutable_at(r, c) = t(r, c);
        return a;
      }, "4x4 sensor frame -> world frame (a copy)")
      .def("__len__", [](const Scan& s) { return s.scan->samples.size(); })
      .def("__repr__", [](const Scan& s) {
        return "<itmnav.Scan " + std::to_string(s.scan->samples.size()) + " returns" +
               (s.scan->organized() ? ", " + std::to_string(s.scan->rows) + "x" + std::to_string(s.scan->cols) : std::string()) +
               (s.path.empty() ? "" : ", " + s.path) + ">";
      });

  py::class_<ItmObject>(m, "Itm", "An irregular triangular mesh with its per-cell attributes as read-only NumPy views")
      .def_property_readonly("vertices", [](py::object o) { return pointsView(o, o.cast<const ItmObject&>().itm->mesh.vertices); }, "(n, 3) metres")
      .def_property_readonly("faces", [](py::object o) {
        const auto& t = o.cast<const ItmObject&>().itm->mesh.triangles;
        return view<std::int32_t>(o, t.data(), t.size(), sizeof(Triangle), 3);
      }, "(m, 3) vertex indices")
      .def_property_readonly("centroids", [](py::object o) { return pointsView(o, o.cast<const ItmObject&>().itm->centroid); }, "(m, 3)")
      .def_property_readonly("normals", [](py::object o) { return pointsView(o, o.cast<const ItmObject&>().itm->normal); }, "(m, 3), unit, up")
      .def_property_readonly("slopes", [](py::object o) {
        const auto& v = o.cast<const ItmObject&>().itm->slope;
        return view<double>(o, v.data(), v.size(), sizeof(double));
      }, "(m,) radians from the vertical")
      .def_property_readonly("areas", [](py::object o) {
        const auto& v = o.cast<const ItmObject&>().itm->area;
        return view<double>(o, v.data(), v.size(), sizeof(double));
      }, "(m,) square metres")
      .def_property_readonly("report", [](const ItmObject& o) { return toPython(o.report); }, "itmnav mesh's report, as a dict")
      .def_property_readonly("frame", [](const ItmObject& o) { return o.frame; })
      .def("__len__", [](const ItmObject& o) { return o.itm->cellCount(); })
      .def("__repr__", [](const ItmObject& o) {
        return "<itmnav.Itm " + std::to_string(o.itm->mesh.vertices.size()) + " vertices, " + std::to_string(o.itm->cellCount()) +
               " triangles, " + o.frame + " frame>";
      });

  m.def("read_scan", &readScan, py::arg("path"), "Reads a scan in any format itmnav reads (CSV, PLY, PCD, LAS, Ouster, ...)");
  m.def("mesh", &mesh, py::arg("scan"),
        "Scan (or a scan's path) -> ITM: polar Delaunay, shadow/frontier filters, bounded decimation. Keyword arguments: every field "
        "of the triangulation, filters and decimation options (max_error=0.015, target_ratio=0.95, ...), frame='sensor'|'world', "
        "bound='both'|'line-of-sight'|'points'");
  m.def("dem_itm", &demItm, py::arg("path"),
        "A DEM (GeoTIFF, ESRI ASCII, PDS) as an ITM of two triangles per cell, in the DEM's frame: the global map a mission plans on");
  m.def("plan", &plan, py::arg("itm"), py::arg("start"), py::arg("goal"), py::arg("cost") = "footprint", py::arg("rover") = py::none(),
        "A* over the ITM's cells; a dict with status, cells, waypoints, spline and the plan's statistics. Keyword arguments: the "
        "planner options (algorithm, smoothing, start_snap_radius_m, ...); rover: a dict of rover fields or a rover YAML path");
  m.def("run_mission", &runMission, py::arg("world"), py::arg("start"), py::arg("goal"), py::arg("seed") = 1,
        py::arg("rover") = py::none(), py::arg("localization") = "scans", py::arg("max_legs") = 60, py::arg("config") = "",
        "An over-the-horizon mission in simulation on a world folder (itmnav terrain --out); the content of mission.json as a dict");
}

}  // namespace itmnav::python
