#include "itmnav/registration/icp.h"

#include <Eigen/Cholesky>
#include <Eigen/Eigenvalues>
#include <nanoflann.hpp>
#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>
#include <map>
#include <memory>
#include <unordered_map>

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
/// with is moved or copied): built once by withNormals, searched again by pointToPlaneIcp. With
/// it, when withNormals made it, each point's k nearest points (itself among them) and the
/// squared distance to the farthest of them: the graph pointToPlaneIcp walks (see nearestByWalk).
struct detail::CloudIndex {
  explicit CloudIndex(std::vector<Point> pts) : points(std::move(pts)), tree(buildTree(adaptor)) {}
  CloudIndex(const CloudIndex&) = delete;
  CloudIndex& operator=(const CloudIndex&) = delete;
  const std::vector<Point> points;
  const CloudAdaptor adaptor{points};
  const std::unique_ptr<KdTree> tree;
  std::size_t k = 0;                   ///< neighbours per point in `neighbours` (0: no graph)
  std::vector<unsigned> neighbours;    ///< point i's are [i k, (i + 1) k)
  std::vector<double> reach2;          ///< squared distance to point i's k-th neighbour (infinite: all points are)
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

struct VoxelKeyHash {
  std::size_t operator()(const VoxelKey& k) const {
    const auto mix = [](std::uint64_t h, long long v) { return (h ^ static_cast<std::uint64_t>(v)) * 0x100000001b3ULL; };
    return static_cast<std::size_t>(mix(mix(mix(0xcbf29ce484222325ULL, std::get<0>(k)), std::get<1>(k)), std::get<2>(k)));
  }
};

/// The squared distance as nanoflann's L2_Simple_Adaptor sums it (the same rounding, so that a
/// nearest point found either way compares equal).
inline double distance2(const Point& p, const Point& q) {
  double d = 0;
  for (int i = 0; i < 3; ++i) {
    const double diff = p[i] - q[i];
    d += diff * diff;
  }
  return d;
}

/// The nearest point to p found by walking the k-nearest-neighbour graph from `start` (to the
/// closest neighbour, while one is closer), or -1 when the walk cannot prove its answer. The
/// proof: the walk ends at j with distance d, none of j's k neighbours closer; any point x closer
/// to p than d lies within d(x, j) <= d(x, p) + d(p, j) < 2 d of j, so when 2 d <= j's reach (the
/// distance to its k-th neighbour) x would be one of them: there is none, and j is the nearest.
/// A walk of a few steps from the last iteration's match replaces a kd-tree search for most
/// points of an ICP near convergence; the rest (no proof) are searched in the tree.
long nearestByWalk(const detail::CloudIndex& index, const Point& p, unsigned start, double& best_d2) {
  unsigned best = start;
  best_d2 = distance2(p, index.points[start]);
  for (int steps = 0; steps < 64; ++steps) {
    const unsigned* n = index.neighbours.data() + static_cast<std::size_t>(best) * index.k;
    unsigned next = best;
    for (std::size_t j = 0; j < index.k; ++j) {
      const double d2 = distance2(p, index.points[n[j]]);
      if (d2 < best_d2) {
        best_d2 = d2;
        next = n[j];
      }
    }
    if (next == best) return 4 * best_d2 <= index.reach2[best] ? static_cast<long>(best) : -1;
    best = next;
  }
  return -1;
}

/// withNormals keeps its k-NN graph for the matches to walk up to this many neighbours.
constexpr std::size_t kMaxWalkNeighbours = 32;

/// A neighbourhood is a plane when its least spread is below this share of the next.
constexpr double kMaxPlaneSpread = 0.1;

/// The median of v (reordered).
double medianOf(std::vector<double>& v) {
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
  auto index = std::make_shared<detail::CloudIndex>(out.points);
  const KdTree* tree = index->tree.get();
  const std::size_t k = std::min<std::size_t>(static_cast<std::size_t>(std::max(3, neighbours)), out.points.size());
  // The graph is kept for the matches to walk unless the neighbourhoods are so large that a
  // walk's step costs more than a search (and the graph more memory than the cloud is worth).
  const bool keep_graph = k <= kMaxWalkNeighbours;
  if (keep_graph) {
    index->k = k;
    index->neighbours.resize(out.points.size() * k);
    index->reach2.resize(out.points.size());
  }
  tbb::parallel_for(tbb::blocked_range<std::size_t>(0, out.points.size(), 1024), [&](const tbb::blocked_range<std::size_t>& range) {
    std::vector<double> d2(k);
    std::vector<unsigned> own(keep_graph ? 0 : k);
    for (std::size_t i = range.begin(); i != range.end(); ++i) {
      unsigned* found_index = keep_graph ? index->neighbours.data() + i * k : own.data();
      const std::size_t found = tree->knnSearch(out.points[i].data(), k, found_index, d2.data());
      if (keep_graph) {
        // Fewer than k (a cloud of fewer points): every point is a neighbour, the reach infinite.
        index->reach2[i] = found == k ? d2[k - 1] : std::numeric_limits<double>::infinity();
        for (std::size_t j = found; j < k; ++j) found_index[j] = static_cast<unsigned>(i);
      }
      if (found < 3) continue;
      Point mean = Point::Zero();
      for (std::size_t j = 0; j < found; ++j) mean += out.points[found_index[j]];
      mean /= static_cast<double>(found);
      Eigen::Matrix3d cov = Eigen::Matrix3d::Zero();
      for (std::size_t j = 0; j < found; ++j) {
        const Vector d = out.points[found_index[j]] - mean;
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
  out.index = std::move(index);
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
  /// In: a target point near the source point to start from (its match in the previous
  /// iteration, or its neighbour's), -1: none; out: the nearest target point found (the one it
  /// is matched to, when matched), a start for the next search. -1 where the target is not a
  /// point cloud.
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
        // From the start point (the last iteration's match, or the previous source point's):
        // the walk of the k-NN graph, where it proves the nearest point (nearestByWalk). Else
        // the tree, its search bounded by the gate and by the nearest point known so far (where
        // the walk ended, or the start): the nearest is no farther, so all but a few leaves are
        // pruned, and the answer is the same. Widened by a margin above the rounding of the
        // tree's own distance bounds (squared coordinates of 1e4 m^2 round at 1e-12): at
        // convergence a point can sit a few nanometres from its match, on a splitting plane, and
        // a bound of exactly its distance pruned it away.
        double bound = gate * gate;
        unsigned j = 0;
        long walked = -1;
        if (c.index >= 0 && index->k > 0) {
          walked = nearestByWalk(*index, p, static_cast<unsigned>(c.index), bound);
          if (walked >= 0) c.index = static_cast<int>(walked);
          if (walked >= 0 && bound > gate * gate) return false;
        } else if (c.index >= 0) {
          bound = std::min(bound, distance2(p, target.points[static_cast<std::size_t>(c.index)]));
        }
        if (walked >= 0) {
          j = static_cast<unsigned>(walked);
        } else {
          bound = std::min(bound, gate * gate);
          NearestWithin nearest(bound * (1 + 1e-9) + 1e-10);
          tree->findNeighbors(nearest, p.data(), nanoflann::SearchParams());
          if (!nearest.found || nearest.worst > gate * gate) return false;
          j = nearest.index;
          bound = nearest.worst;
        }
        c.index = static_cast<int>(j);
        if (target.normals[j].squaredNorm() < 0.5) return false;
        c = {target.points[j], target.normals[j], std::sqrt(bound), static_cast<int>(j)};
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
  // In fixed blocks of source points, each block in order: a point that has no target point to
  // start its search from (the first iteration) starts from the one before it, its neighbour
  // in the cloud, the same way on any number of threads.
  constexpr std::size_t kMatchBlock = 256;
  auto match = [&](const Pose& t) {
    tbb::parallel_for(std::size_t{0}, (source.size() + kMatchBlock - 1) / kMatchBlock, [&](std::size_t block) {
      int previous = -1;
      for (std::size_t i = block * kMatchBlock, end = std::min(source.size(), i + kMatchBlock); i < end; ++i) {
        Match& m = matches[i];
        m.valid = false;
        const Point p = t * source[i];
        Correspondence c;
        c.index = m.target_index >= 0 ? m.target_index : previous;
        const bool found = correspond(p, gate, c);
        m.target_index = previous = c.index;
        if (!found) continue;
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
  std::vector<double> scratch;  // for medians
  auto system = [&]() {
    scratch.clear();
    for (const Match& m : matches)
      if (m.valid) scratch.push_back(std::abs(m.residual));
    System s;
    const double k = s.huber_k = std::max(1e-4, 1.345 * 1.4826 * medianOf(scratch));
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
    scratch.clear();
    for (const Match& m : matches)
      if (m.valid) scratch.push_back(m.distance);
    gate = std::clamp(3 * 1.4826 * medianOf(scratch), o.min_gate_m, o.max_distance_m);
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
    // Each block's gradient summed in a hash map (a few hundred blocks for 20,000 points), the
    // blocks then taken in key order.
    std::unordered_map<VoxelKey, Tangent6, VoxelKeyHash> gradients;
    for (const Match& m : matches) {
      if (!m.valid) continue;
      const double a = std::abs(m.residual), w = a <= s.huber_k ? 1.0 : s.huber_k / a;
      auto [it, added] = gradients.try_emplace(voxelKey(m.at, o.covariance_block_m), Tangent6::Zero());
      it->second += w * m.residual * m.jacobian;
    }
    std::vector<std::pair<VoxelKey, Tangent6>> blocks(gradients.begin(), gradients.end());
    std::sort(blocks.begin(), blocks.end(), [](const auto& x, const auto& y) { return x.first < y.first; });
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
