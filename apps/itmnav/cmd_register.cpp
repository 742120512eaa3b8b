// itmnav register SOURCE TARGET [--init x,y,z,roll,pitch,yaw] [--max-distance M] --out T.json:
// point-to-plane ICP of SOURCE's points onto TARGET (paper §8 Kd-ICP). Each is a scan (in its
// sensor's frame), a point cloud (PLY x, y, z) or an ITM (PLY with faces: point to triangle, or
// its vertices and their normals with --itm-surface vertices).
#include <fmt/core.h>
#include <tbb/info.h>

#include <chrono>
#include <filesystem>

#include "commands.h"
#include "interrupts.h"
#include "itmnav/core/errors.h"
#include "itmnav/core/geometry.h"
#include "itmnav/io/atomic_file.h"
#include "itmnav/io/ply.h"
#include "itmnav/io/scan_io.h"
#include "itmnav/registration/icp.h"

namespace itmnav::cli {
namespace {

struct Cloud {
  std::vector<Point> points;
  std::optional<TriangleMesh> mesh;  ///< an ITM
  std::string kind;
};

Cloud readCloud(const std::string& file) {
  Cloud c;
  std::string ext = std::filesystem::path(file).extension().string();
  for (auto& ch : ext) ch = static_cast<char>(std::tolower(static_cast<unsigned char>(ch)));
  if (ext == ".ply") {
    TriangleMesh m = io::readPly(file);
    // Faces make an ITM, even one that keeps each vertex's azimuth, elevation and range (as
    // `itmnav mesh` writes them); points with those and no faces are a scan, read below.
    if (m.triangles.empty() && (m.vertex_attributes.count("azimuth") || m.vertex_attributes.count("azimuth_rad"))) {
      // a scan stored as PLY
    } else {
      c.points = m.vertices;
      c.kind = m.triangles.empty() ? "cloud" : "itm";
      if (!m.triangles.empty()) c.mesh = std::move(m);
      if (c.points.empty()) throw FileError(file, "no points to register");
      return c;
    }
  }
  const PolarScan scan = io::readScan(file);
  c.kind = "scan";
  c.points.reserve(scan.samples.size());
  for (const auto& s : scan.samples) c.points.push_back(polarToCartesian(s));
  if (c.points.empty()) throw FileError(file, "no points to register");
  return c;
}

nlohmann::json matrixJson(const Eigen::MatrixXd& m) {
  nlohmann::json rows = nlohmann::json::array();
  for (Eigen::Index r = 0; r < m.rows(); ++r) {
    nlohmann::json row = nlohmann::json::array();
    for (Eigen::Index c = 0; c < m.cols(); ++c) row.push_back(m(r, c));
    rows.push_back(row);
  }
  return rows;
}

}  // namespace

void addRegisterCommand(CLI::App& app, const GlobalOptions&) {
  struct Args {
    std::string source, target, init, out;
    double max_distance = 0.5, voxel = 0.1, max_condition = 1e3;
    int max_iterations = 30, neighbours = 12;
    std::string itm_surface = "triangles";
  };
  auto a = std::make_shared<Args>();
  auto* cmd = app.add_subcommand("register", "Point-to-plane ICP: where SOURCE's frame lies in TARGET's, with a covariance and a degeneracy check");
  cmd->add_option("SOURCE", a->source, "Scan, point cloud (PLY) or ITM (PLY with faces), in its own frame")->required()->check(CLI::ExistingFile);
  cmd->add_option("TARGET", a->target, "Scan, point cloud or ITM, in its own frame")->required()->check(CLI::ExistingFile);
  cmd->add_option("--init", a->init, "Initial guess of SOURCE's frame in TARGET's: x,y,z,roll,pitch,yaw (m, degrees); default identity");
  cmd->add_option("--max-distance", a->max_distance, "Correspondences farther apart are never used (m, default 0.5)")->check(finiteIn(0, 1e3, true));
  cmd->add_option("--max-iterations", a->max_iterations, "Iteration cap (default 30)")->check(wholeIn(1, 10000));
  cmd->add_option("--voxel", a->voxel, "Source thinned to one point per voxel of this size (m, default 0.1; 0 keeps all)")->check(finiteIn(0, 100));
  cmd->add_option("--neighbours", a->neighbours, "Points per normal estimate on a point target (default 12)")->check(wholeIn(3, 200));
  cmd->add_option("--max-condition", a->max_condition, "Degenerate above this condition number of the Hessian (default 1000)")->check(finiteIn(1, 1e15));
  cmd->add_option("--itm-surface", a->itm_surface,
                  "An ITM target as: triangles (default: each point to its closest point on the mesh, along that triangle's "
                  "normal) or vertices (its vertices with their normals, point to plane)")
      ->check(CLI::IsMember({"triangles", "vertices"}));
  cmd->add_option("--out", a->out, "T.json")->required();
  cmd->callback([a] {
    refuseOverwritingInputs({{"--out", a->out}}, {a->source, a->target});
    io::requireWritableFile(a->out, "--out");
    const Pose init = a->init.empty() ? Pose::Identity() : parseSixDof(a->init, "--init");
    const auto t0 = std::chrono::steady_clock::now();
    const Cloud source = readCloud(a->source);
    Cloud target = readCloud(a->target);
    registration::IcpOptions o;
    o.max_distance_m = a->max_distance;
    o.max_iterations = a->max_iterations;
    o.max_condition = a->max_condition;
    const std::vector<Point> thinned = registration::voxelDownsample(source.points, a->voxel);
    const bool triangles = target.mesh && a->itm_surface == "triangles";
    registration::IcpResult r;
    std::size_t target_points = target.points.size();
    if (triangles) {
      r = registration::pointToTriangleIcp(thinned, *target.mesh, init, o);
    } else {
      const registration::OrientedCloud oriented =
          target.mesh ? registration::meshCloud(*target.mesh) : registration::withNormals(std::move(target.points), Point::Zero(), a->neighbours);
      target_points = oriented.points.size();
      r = registration::pointToPlaneIcp(thinned, oriented, init, o);
    }
    const double time_ms = elapsedMs(t0);
    nlohmann::json dirs = nlohmann::json::array();
    for (const auto& d : r.degenerate_directions) dirs.push_back({d(0), d(1), d(2), d(3), d(4), d(5)});
    const Vector rpy = rollPitchYaw(r.transform.linear());
    const nlohmann::json j = {{"source", a->source},
                              {"target", a->target},
                              {"source_kind", source.kind},
                              {"target_kind", target.mesh ? "itm" : target.kind},
                              {"transform", matrixJson(r.transform.matrix())},
                              {"xyz", {r.transform.translation().x(), r.transform.translation().y(), r.transform.translation().z()}},
                              {"roll_pitch_yaw_deg", {rpy.x() / kDegree, rpy.y() / kDegree, rpy.z() / kDegree}},
                              {"covariance", matrixJson(r.covariance)},
                              {"covariance_convention", "right perturbation of transform; translation (m) then rotation (rad)"},
                              {"fitness", r.fitness},
                              {"inlier_rmse_m", r.inlier_rmse_m},
                              {"iterations", r.iterations},
                              {"converged", r.converged},
                              {"correspondences", r.correspondences},
                              {"source_points", source.points.size()},
                              {"source_points_used", thinned.size()},
                              {"target_points", target_points},
                              {"target_triangles", target.mesh ? target.mesh->triangles.size() : 0},
                              {"target_model", triangles ? "triangles (point to triangle)" : target.mesh ? "ITM vertices with their normals (point to plane)"
                                                                                                         : "points with PCA normals (point to plane)"},
                              {"degenerate", r.degenerate},
                              {"degenerate_directions", dirs},
                              {"min_eigenvalue", r.min_eigenvalue},
                              {"condition_number", std::isfinite(r.condition_number) ? nlohmann::json(r.condition_number) : nlohmann::json(nullptr)},
                              {"max_distance_m", a->max_distance},
                              {"threads", tbb::info::default_concurrency()},
                              {"time_ms", time_ms}};
    io::AtomicFile f(a->out, false);
    f.stream() << j.dump(2) << "\n";
    f.commit();
    std::printf("%s", fmt::format("{}: ({:.3f}, {:.3f}, {:.3f}) m, yaw {:.2f} deg; fitness {:.3f}, inlier RMSE {:.4f} m, {} iterations{}; {:.0f} ms -> {}\n",
                                  r.degenerate ? "DEGENERATE" : "registered", r.transform.translation().x(), r.transform.translation().y(),
                                  r.transform.translation().z(), rpy.z() / kDegree, r.fitness, r.inlier_rmse_m, r.iterations,
                                  r.degenerate ? fmt::format(" (condition {:.3g})", r.condition_number) : "", time_ms, a->out).c_str());
    if (r.degenerate) throw CLI::RuntimeError(kExitNotSucceeded);  // T.json says why
  });
}

}  // namespace itmnav::cli
