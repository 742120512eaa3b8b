#include "itmnav/registration/icp.h"

#include <Eigen/Cholesky>
#include <Eigen/Eigenvalues>
#include <nanoflann.hpp>
#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <map>
#include <memory>

#include "itmnav/core/errors.h"
#include "itmnav/spatial/mesh_distance.h"

namespace itmnav::registration {

namespace {

struct CloudAdaptor {
  const std::vector<Point>& points;
  std::size_t kdtree_get_point_count() const { return points.size(); }
  double kdtree_get_pt(std::size_t i, std::size_t d) const { return points[i][static_cast<Eigen::Index>(d)]; }
  template <class Box>
  bool kdtree_get_bbox(Box&) const { return false; }
};
using KdTree = nanoflann::KDTreeSingleIndexAdaptor<nanoflann::L2_Simple_Adaptor<double, CloudAdaptor>, CloudAdaptor, 3>;

std::unique_ptr<KdTree> buildTree(const CloudAdaptor& cloud) {
  auto tree = std::make_unique<KdTree>(3, cloud, nanoflann::KDTreeSingleIndexAdaptorParams(16));
  tree->buildIndex();
  return tree;
}

}  // namespace

/// A kd-tree over its own copy of the points (so that it stays valid however the cloud it came
/// with is moved or copied): built once by withNormals, searched again by pointToPlaneIcp.
struct detail::CloudIndex {
  explicit CloudIndex(std::vector<Point> pts) : points(std::move(pts)), tree(buildTree(adaptor)) {}
  CloudIndex(const CloudIndex&) = delete;
  CloudIndex& operator=(const CloudIndex&) = delete;
  const std::vector<Point> points;
  const CloudAdaptor adaptor{points};
  const std::unique_ptr<KdTree> tree;
};

namespace {

/// The nearest point strictly within a squared distance (nanoflann's result-set interface): the
/// search prunes every branch beyond that distance from the start, where an unbounded 1-NN
/// search first descends to the query's leaf and only then knows how far to look.
struct NearestWithin {
  explicit NearestWithin(double max_d2) : worst(max_d2) {}
  double worst;
  unsigned index = 0;
  bool found = false;
  bool addPoint(double d2, unsigned i) {
    if (d2 < worst) {
      worst = d2;
      index = i;
      found = true;
    }
    return true;  // go on searching
  }
  double worstDist() const { return worst; }
  bool full() const { return found; }
};

/// A neighbourhood is a plane when its least spread is below this share of the next.
constexpr double kMaxPlaneSpread = 0.1;

double medianOf(std::vector<double> v) {
  if (v.empty()) return 0;
  const auto mid = v.begin() + static_cast<long>(v.size() / 2);
  std::nth_element(v.begin(), mid, v.end());
  return *mid;
}

struct Match {
  bool valid = false;
  double residual = 0, distance = 0;
  Tangent6 jacobian = Tangent6::Zero();
  Point at = Point::Zero();  ///< the source point, in the target frame
  int target_index = -1;     ///< the target point matched (point clouds), a hint for the next search
};

}  // namespace

OrientedCloud withNormals(std::vector<Point> points, const Point& viewpoint, int neighbours) {
  OrientedCloud out;
  out.points = std::move(points);
  out.normals.assign(out.points.size(), Vector::Zero());
  if (out.points.size() < 3) return out;
  auto index = std::make_shared<const detail::CloudIndex>(out.points);
  const KdTree* tree = index->tree.get();
  out.index = index;
  const std::size_t k = std::min<std::size_t>(static_cast<std::size_t>(std::max(3, neighbours)), out.points.size());
  tbb::parallel_for(tbb::blocked_range<std::size_t>(0, out.points.size(), 1024), [&](const tbb::blocked_range<std::size_t>& range) {
    std::vector<unsigned> index(k);
    std::vector<double> d2(k);
    for (std::size_t i = range.begin(); i != range.end(); ++i) {
      const std::size_t found = tree->knnSearch(out.points[i].data(), k, index.data(), d2.data());
      if (found < 3) continue;
      Point mean = Point::Zero();
      for (std::size_t j = 0; j < found; ++j) mean += out.points[index[j]];
      mean /= static_cast<double>(found);
      Eigen::Matrix3d cov = Eigen::Matrix3d::Zero();
      for (std::size_t j = 0; j < found; ++j) {
        const Vector d = out.points[index[j]] - mean;
        cov += d * d.transpose();
      }
      Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> eig;
      eig.computeDirect(cov);  // closed form for 3 x 3: several times faster than the iterative solver
      // A line, a point, or no plane at all (an edge or a corner mixing two faces): no normal,
      // so that a corner's blend of two faces never constrains a direction the faces do not.
      if (!(eig.eigenvalues()(1) > 0) || eig.eigenvalues()(0) > kMaxPlaneSpread * eig.eigenvalues()(1)) continue;
      Vector n = eig.eigenvectors().col(0);
      if (n.dot(viewpoint - out.points[i]) < 0) n = -n;
      out.normals[i] = n;
    }
  });
  return out;
}

OrientedCloud meshCloud(const TriangleMesh& mesh) {
  OrientedCloud out;
  out.points = mesh.vertices;
  out.normals.assign(mesh.vertices.size(), Vector::Zero());
  for (const Triangle& t : mesh.triangles) {
    const Vector n = (mesh.vertices[t[1]] - mesh.vertices[t[0]]).cross(mesh.vertices[t[2]] - mesh.vertices[t[0]]);  // twice the area
    for (int k = 0; k < 3; ++k) out.normals[static_cast<std::size_t>(t[k])] += n;
  }
  for (auto& n : out.normals) {
    const double norm = n.norm();
    n = norm > 0 ? Vector(n / norm) : Vector::Zero();
  }
  return out;
}

VoxelKey voxelKey(const Point& p, double size) {
  return {static_cast<long long>(std::floor(p.x() / size)), static_cast<long long>(std::floor(p.y() / size)),
          static_cast<long long>(std::floor(p.z() / size))};
}

std::vector<Point> voxelDownsample(const std::vector<Point>& points, double size) {
  if (!(size > 0)) return points;
  std::map<VoxelKey, std::pair<Point, int>> cells;  // ordered: deterministic output
  for (const Point& p : points) {
    auto [it, added] = cells.try_emplace(voxelKey(p, size), Point::Zero(), 0);  // Eigen leaves a default Point uninitialised
    auto& cell = it->second;
    cell.first += p;
    ++cell.second;
  }
  std::vector<Point> out;
  out.reserve(cells.size());
  for (const auto& [key, cell] : cells) out.push_back(cell.first / cell.second);
  return out;
}

namespace {

/// A target's answer for one source point (in the target's frame): the point it is matched to
/// and the unit normal of the plane there; false when none within `gate`.
struct Correspondence {
  Point point;
  Vector normal;
  double distance;
  /// In: the target point the source point was matched to in the previous iteration (-1: none);
  /// out: the one it is matched to now (-1 where the target is not a point cloud).
  int index = -1;
};
/// `correspond(p, gate, c)`: the target's answer for the source point p (in the target frame),
/// false when none within the gate. A template parameter, called for every source point in every
/// iteration: inlined, not through a std::function.
template <class Correspond>
IcpResult runIcp(const std::vector<Point>& source, const Correspond& correspond, const Pose& initial, const IcpOptions& o);

}  // namespace

IcpResult pointToPlaneIcp(const std::vector<Point>& source, const OrientedCloud& target, const Pose& initial, const IcpOptions& o) {
  if (target.points.size() != target.normals.size()) throw InvalidArgument("icp: the target needs one normal per point");
  if (target.points.size() < 6) {
    IcpResult r;
    r.transform = initial;
    r.degenerate = true;
    return r;
  }
  // The tree withNormals built, while the points are still the ones it was built over.
  std::shared_ptr<const detail::CloudIndex> index = target.index;
  if (!index || index->points != target.points) index = std::make_shared<const detail::CloudIndex>(target.points);
  const KdTree* tree = index->tree.get();
  return runIcp(
      source,
      [&](const Point& p, double gate, Correspondence& c) {
        // Within the gate; and the last iteration's match bounds the search further: the nearest
        // point is no farther than that one (the source point moved little), so all but a few
        // leaves are pruned, and the answer is the same nearest point. Widened by a margin above
        // the rounding of the tree's own distance bounds (squared coordinates of 1e4 m^2 round
        // at 1e-12): at convergence a point can sit a few nanometres from its match, on a
        // splitting plane, and a bound of exactly its distance pruned it away.
        double bound = gate * gate;
        if (c.index >= 0) bound = std::min(bound, (target.points[static_cast<std::size_t>(c.index)] - p).squaredNorm());
        NearestWithin nearest(bound * (1 + 1e-9) + 1e-10);
        tree->findNeighbors(nearest, p.data(), nanoflann::SearchParams());
        if (!nearest.found || nearest.worst > gate * gate) return false;
        const unsigned j = nearest.index;
        if (target.normals[j].squaredNorm() < 0.5) return false;
        c = {target.points[j], target.normals[j], std::sqrt(nearest.worst), static_cast<int>(j)};
        return true;
      },
      initial, o);
}

IcpResult pointToTriangleIcp(const std::vector<Point>& source, const TriangleMesh& target, const Pose& initial, const IcpOptions& o) {
  if (target.triangles.size() < 2) {
    IcpResult r;
    r.transform = initial;
    r.degenerate = true;
    return r;
  }
  std::vector<Vector> normals(target.triangles.size());
  for (std::size_t f = 0; f < normals.size(); ++f) {
    const Triangle& t = target.triangles[f];
    const Vector n = (target.vertices[t[1]] - target.vertices[t[0]]).cross(target.vertices[t[2]] - target.vertices[t[0]]);
    normals[f] = n.norm() > 0 ? Vector(n.normalized()) : Vector::Zero();
  }
  // Coarse, then fine: closest points on the triangles slide along gently rolling ground more
  // slowly than nearest vertices do (from 0.4 m and 4 degrees off, MET seed 1: 51 iterations
  // against 15), so the vertices and their normals bring it close first.
  const IcpResult coarse = pointToPlaneIcp(source, meshCloud(target), initial, o);
  const spatial::MeshDistance mesh(target);
  IcpResult fine = runIcp(
      source,
      [&](const Point& p, double gate, Correspondence& c) {
        const spatial::MeshDistance::Closest q = mesh.closest(p, gate);
        if (q.triangle < 0 || normals[static_cast<std::size_t>(q.triangle)].squaredNorm() < 0.5) return false;
        c = {q.point, normals[static_cast<std::size_t>(q.triangle)], q.distance};
        return true;
      },
      coarse.transform, o);
  fine.iterations += coarse.iterations;
  return fine;
}

namespace {

template <class Correspond>
IcpResult runIcp(const std::vector<Point>& source, const Correspond& correspond, const Pose& initial, const IcpOptions& o) {
  if (!(o.max_distance_m > 0) || !(o.min_gate_m > 0) || o.max_iterations < 1) throw InvalidArgument("icp: bad options");
  IcpResult r;
  r.transform = initial;
  if (source.size() < 6) {
    r.degenerate = true;
    return r;
  }
  // The source's radius about its centroid: rotation in the Hessian scaled by it is in metres.
  Point centroid = Point::Zero();
  for (const Point& p : source) centroid += p;
  centroid /= static_cast<double>(source.size());
  double radius2 = 0;
  for (const Point& p : source) radius2 += (p - centroid).squaredNorm();
  const double radius = std::max(1e-3, std::sqrt(radius2 / static_cast<double>(source.size())));

  std::vector<Match> matches(source.size());
  double gate = o.max_distance_m;
  auto match = [&](const Pose& t) {
    tbb::parallel_for(tbb::blocked_range<std::size_t>(0, source.size(), 2048), [&](const tbb::blocked_range<std::size_t>& range) {
      for (std::size_t i = range.begin(); i != range.end(); ++i) {
        Match& m = matches[i];
        m.valid = false;
        const Point p = t * source[i];
        Correspondence c;
        c.index = m.target_index;
        m.target_index = -1;
        if (!correspond(p, gate, c)) continue;
        m.target_index = c.index;
        m.valid = true;
        m.distance = c.distance;
        m.residual = c.normal.dot(p - c.point);
        m.jacobian << c.normal, p.cross(c.normal);
        m.at = p;
      }
    });
  };
  // Normal equations with Huber weights (k = 1.345 robust sigmas of the residuals), summed in
  // index order (deterministic).
  struct System {
    Matrix6 h = Matrix6::Zero();
    Tangent6 g = Tangent6::Zero();
    double weight = 0, weighted_r2 = 0, r2 = 0;
    double huber_k = 0;  ///< the Huber kernel's k the weights were taken with
    int count = 0;
  };
  auto system = [&]() {
    std::vector<double> abs_r;
    for (const Match& m : matches)
      if (m.valid) abs_r.push_back(std::abs(m.residual));
    System s;
    const double k = s.huber_k = std::max(1e-4, 1.345 * 1.4826 * medianOf(abs_r));
    for (const Match& m : matches) {
      if (!m.valid) continue;
      const double a = std::abs(m.residual), w = a <= k ? 1.0 : k / a;
      s.h += w * m.jacobian * m.jacobian.transpose();
      s.g += w * m.jacobian * m.residual;
      s.weight += w;
      s.weighted_r2 += w * m.residual * m.residual;
      s.r2 += m.residual * m.residual;
      ++s.count;
    }
    return s;
  };
  for (r.iterations = 0; r.iterations < o.max_iterations;) {
    match(r.transform);
    const System s = system();
    ++r.iterations;
    if (s.count < 6) break;
    const Eigen::LDLT<Matrix6> ldlt(s.h + Matrix6::Identity() * 1e-9 * s.h.trace());
    const Tangent6 step = -ldlt.solve(s.g);
    if (!step.allFinite()) break;
    r.transform = se3Exp(step) * r.transform;  // a left perturbation: the Jacobian is in the target frame
    // The gate follows the matches: three robust sigmas of their distances, within [min, max].
    std::vector<double> d;
    for (const Match& m : matches)
      if (m.valid) d.push_back(m.distance);
    gate = std::clamp(3 * 1.4826 * medianOf(d), o.min_gate_m, o.max_distance_m);
    if (step.head<3>().norm() + step.tail<3>().norm() * radius < o.convergence_m) {
      r.converged = true;
      break;
    }
  }
  // The answer's own correspondences: fitness, RMSE, Hessian.
  match(r.transform);
  const System s = system();
  r.correspondences = s.count;
  r.fitness = static_cast<double>(s.count) / static_cast<double>(source.size());
  r.inlier_rmse_m = s.count ? std::sqrt(s.r2 / s.count) : 0;
  if (s.count < 6) {
    r.degenerate = true;
    return r;
  }
  Tangent6 scale;
  scale << 1, 1, 1, 1 / radius, 1 / radius, 1 / radius;
  const Matrix6 scaled = scale.asDiagonal() * s.h * scale.asDiagonal() / s.weight;
  const Eigen::SelfAdjointEigenSolver<Matrix6> eig(scaled);
  const double lo = eig.eigenvalues()(0), hi = eig.eigenvalues()(5);
  r.min_eigenvalue = lo;
  r.condition_number = lo > 0 ? hi / lo : std::numeric_limits<double>::infinity();
  r.degenerate = !(r.condition_number <= o.max_condition);
  for (int k = 0; k < 6; ++k) {
    if (!(eig.eigenvalues()(k) * o.max_condition < hi)) continue;
    Tangent6 dir = scale.asDiagonal() * eig.eigenvectors().col(k);  // back to (m, rad)
    r.degenerate_directions.push_back(dir.normalized());
  }
  // Covariance on the left perturbation (cluster-robust by default, see below; or inflation *
  // sigma^2 * H^-1), where H is singular in a degenerate direction a variance of 1e6 stands for
  // "unconstrained"; then moved to core's right perturbation: exp(xi) T = T exp(Ad(T^-1) xi).
  Tangent6 inverse_values;
  for (int k = 0; k < 6; ++k) {
    const double v = eig.eigenvalues()(k) * s.weight;
    inverse_values(k) = v * o.max_condition * 1e3 > hi * s.weight ? 1 / v : 1e6;
  }
  Matrix6 left;
  if (o.covariance_block_m > 0) {
    // Cluster-robust ("sandwich") covariance, H^-1 M H^-1 with M the sum over blocks of space
    // of each block's gradient g g^T: residuals within a block may be correlated (the same
    // stone, the same voxelization bias), residuals of different blocks are taken as
    // independent. A pair held by little overlap, or by a pattern of residuals that pulls
    // one way, gets the larger covariance it deserves. Blocks in index order: deterministic.
    std::map<VoxelKey, Tangent6> blocks;
    for (const Match& m : matches) {
      if (!m.valid) continue;
      const double a = std::abs(m.residual), w = a <= s.huber_k ? 1.0 : s.huber_k / a;
      auto [it, added] = blocks.try_emplace(voxelKey(m.at, o.covariance_block_m), Tangent6::Zero());
      it->second += w * m.residual * m.jacobian;
    }
    Matrix6 meat = Matrix6::Zero();
    for (const auto& [key, g] : blocks) meat += g * g.transpose();
    const double groups = static_cast<double>(blocks.size());
    if (groups > 1) meat *= groups / (groups - 1);
    // H's pseudo-inverse (nothing in a free direction), and a free direction's variance apart.
    Tangent6 held = inverse_values;
    for (int j = 0; j < 6; ++j) held(j) = inverse_values(j) < 1e6 ? inverse_values(j) : 0;
    const Matrix6 h_pinv = scale.asDiagonal() * (eig.eigenvectors() * held.asDiagonal() * eig.eigenvectors().transpose()) * scale.asDiagonal();
    left = o.covariance_inflation * (h_pinv * meat * h_pinv);
    for (int j = 0; j < 6; ++j) {
      if (held(j) > 0) continue;
      const Tangent6 dir = scale.asDiagonal() * eig.eigenvectors().col(j);
      left += 1e6 * dir * dir.transpose();
    }
  } else {
    const double sigma2 = s.weighted_r2 / std::max(1.0, s.weight - 6);
    const Matrix6 h_inverse_scaled = eig.eigenvectors() * inverse_values.asDiagonal() * eig.eigenvectors().transpose();
    left = o.covariance_inflation * sigma2 * (scale.asDiagonal() * h_inverse_scaled * scale.asDiagonal());
  }
  const Matrix6 ad = adjoint(r.transform.inverse());
  r.covariance = ad * left * ad.transpose();
  r.covariance = 0.5 * (r.covariance + r.covariance.transpose());
  r.covariance.topLeftCorner<3, 3>() += Eigen::Matrix3d::Identity() * (o.covariance_floor_m * o.covariance_floor_m);
  return r;
}

}  // namespace

}  // namespace itmnav::registration
