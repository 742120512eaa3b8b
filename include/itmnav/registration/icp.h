// Scan matching (paper §8, Kd-ICP): point-to-plane ICP of a source cloud onto a target cloud
// with normals, over a nanoflann kd-tree (or onto a triangle mesh, point to triangle), with a robust (Huber) kernel and a correspondence gate
// that follows the residuals. Reports what a caller needs to trust or reject the answer: the
// transform, a covariance, fitness, inlier RMSE, and whether the geometry constrains all six
// degrees of freedom (degeneracy: a plane or a corridor is flagged in the directions it leaves
// free, never silently accepted).
#pragma once

#include <memory>
#include <tuple>
#include <vector>

#include "itmnav/core/se3.h"
#include "itmnav/core/types.h"

namespace itmnav::registration {

namespace detail {
struct CloudIndex;  // icp.cpp: a kd-tree over its own copy of a cloud's points
}

/// A target: points with unit normals (zero normals are skipped).
struct OrientedCloud {
  std::vector<Point> points;
  std::vector<Vector> normals;
  /// The kd-tree withNormals built over `points` (with its own copy of them), and for up to 32
  /// neighbours their k-NN graph (k indices a point): pointToPlaneIcp walks the graph and
  /// searches the tree while `points` still equal that copy, and builds a tree of its own
  /// otherwise (points changed, or a cloud assembled by hand). Nothing a caller needs to set.
  std::shared_ptr<const detail::CloudIndex> index = nullptr;
};

/// Normals from the `neighbours` nearest points (PCA: the direction of least spread), oriented
/// towards `viewpoint` (the sensor); zero where the neighbourhood is no plane (its least spread
/// above a tenth of the next: an edge, a corner). TBB-parallel, deterministic.
OrientedCloud withNormals(std::vector<Point> points, const Point& viewpoint, int neighbours = 12);

/// Vertex normals of a mesh (area-weighted face normals), its vertices as the points.
OrientedCloud meshCloud(const TriangleMesh& mesh);

/// The voxel of `size` metres (cubes on the frame's lattice) that holds p.
using VoxelKey = std::tuple<long long, long long, long long>;
VoxelKey voxelKey(const Point& p, double size);

/// One point per occupied voxel of `size` metres (the centroid of its points); 0 keeps them all.
std::vector<Point> voxelDownsample(const std::vector<Point>& points, double size);

struct IcpOptions {
  double max_distance_m = 0.5;       ///< correspondences farther than this are never used
  double min_gate_m = 0.05;          ///< the adaptive gate never closes below this
  int max_iterations = 30;
  double convergence_m = 1e-5;       ///< stop when a step moves points less than this
  /// Degenerate when the Hessian's condition number (rotation scaled by the cloud's radius, so
  /// that both blocks are in metres) exceeds this.
  double max_condition = 1e3;
  /// The covariance (icp.cpp): cluster-robust, H^-1 M H^-1 with M summing the outer products of
  /// each block's gradient over cubes of `covariance_block_m` (neighbouring points' errors are
  /// correlated: the plain inverse Hessian is over-confident, most of all where little overlap
  /// holds the pair), times `covariance_inflation`, plus a floor of `covariance_floor_m` (sigma,
  /// each axis) on the translation for what no residual shows: two viewpoints sample the same
  /// ground differently. covariance_block_m = 0: the plain form instead, inflation times the
  /// residual variance times the inverse Hessian. The defaults were set by measuring NEES over
  /// `itmnav experiment registration --pairs 200` on MET seeds 1 and 2 (README).
  double covariance_block_m = 2;
  double covariance_inflation = 4;
  double covariance_floor_m = 0.003;
};

struct IcpResult {
  Pose transform = Pose::Identity();  ///< source frame -> target frame
  Matrix6 covariance = Matrix6::Zero();  ///< core's convention: right perturbation of `transform`
  double fitness = 0;                 ///< share of source points with a correspondence at the end
  double inlier_rmse_m = 0;           ///< point-to-plane RMSE of those correspondences
  int iterations = 0;
  int correspondences = 0;
  bool converged = false;
  bool degenerate = false;
  double min_eigenvalue = 0;          ///< of the normalised, scaled Hessian
  double condition_number = 0;
  /// Unit tangent directions (translation, rotation) the geometry does not constrain.
  std::vector<Tangent6> degenerate_directions;
};

/// Registers `source` (points in its own frame) onto `target`, starting from `initial` (source
/// frame -> target frame). Deterministic for a given input.
IcpResult pointToPlaneIcp(const std::vector<Point>& source, const OrientedCloud& target, const Pose& initial = Pose::Identity(),
                          const IcpOptions& options = {});

/// The same against a triangle mesh (an ITM) as the surface it is: each source point is matched
/// to its closest point on the mesh (Embree point queries) and the residual is taken along that
/// triangle's normal. Exact for the mesh's surface, where the vertices' normals of a coarse
/// decimated ITM are not: between its vertices the surface is its triangles. The vertices and
/// their normals (pointToPlaneIcp on meshCloud) bring it close first; `iterations` counts both.
IcpResult pointToTriangleIcp(const std::vector<Point>& source, const TriangleMesh& target, const Pose& initial = Pose::Identity(),
                             const IcpOptions& options = {});

}  // namespace itmnav::registration
