// Decimation: which vertex to try next, in which sector and thread, and when to stop. The
// greedy removal of vertices by half-edge collapses follows Hoppe ("Progressive meshes",
// SIGGRAPH 1996); the order, the retries and the sectors are this project's (DESIGN.md,
// "Decimation order", "Decimation in parallel"). The topology of a collapse is in collapse_topology.h, its error in
// collapse_error.h; a CollapsePlan carries one from the evaluation to the collapse.
#include "itmnav/terrain/decimation.h"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>
#include <memory>
#include <queue>

#include <tbb/parallel_for.h>

#include "azimuth_order.h"
#include "collapse_error.h"
#include "collapse_topology.h"
#include "itmnav/core/errors.h"
#include "segment_walk.h"

namespace itmnav::terrain {
namespace {

using detail::kNone;

/// A vertex's place in the order vertices are tried: a fixed scramble of its index in the input
/// (Fibonacci hashing), so that any prefix of the order is spread evenly over the scan.
std::uint32_t tryOrder(int v) { return static_cast<std::uint32_t>(v) * 2654435761u; }

/// The outcome of evaluating a vertex: the neighbour to collapse into (kNone: refused) and
/// the error (refused: the least error a candidate was refused by).
struct Candidate {
  int w = kNone;
  double error = std::numeric_limits<double>::infinity();
  bool skipped_unfree = false;  ///< a neighbour that is not free in the sector was not tried
};

/// Per-thread working storage.
struct Scratch {
  detail::CollapsePlan plan;
  detail::MeasureScratch measure;
  detail::Star star;  ///< for the sectors' neighbour test
  std::vector<std::pair<double, int>> order;
  std::vector<int> live, touched, retries;
};

/// What one greedy run achieved.
struct Progress {
  std::size_t removed = 0;  ///< triangles
  double max_assigned = 0;
};

class Decimator {
 public:
  /// Works on `input` in azimuth order (see azimuth_order.h); the result is in the input's numbering.
  Decimator(const detail::AzimuthOrder& ordered, const PolarMesh& input, const DecimationOptions& o)
      : m_(ordered.mesh), input_(input), ordered_(ordered), to_input_(ordered.to_input), o_(o), corners_(ordered.mesh),
        topology_(ordered.mesh, corners_), walk_(ordered.mesh, corners_, topology_.originalTwins()),
        error_(ordered.mesh, topology_, walk_, o, outside_) {
    const std::size_t nv = m_.vertexCount(), nt = m_.triangleCount();
    head_.assign(nt, kNone);
    next_point_.assign(nv, kNone);
    removed_.assign(nv, 0);
    queued_.assign(nv, 0);
    outside_.assign(nv, 0);
    failures_.assign(nv, 0);
    refused_by_.assign(nv, 0);
  }

  PolarMesh run(DecimationStats& st) {
    const std::size_t nt = m_.triangleCount(), nv = m_.vertexCount();
    const auto target = static_cast<std::size_t>(std::ceil((1.0 - o_.target_ratio) * static_cast<double>(nt)));
    const std::size_t to_remove = nt - std::min(nt, target);
    // Two rounds of azimuth sectors in parallel. A vertex is free in a round when it and all its
    // neighbours lie in its sector; only free vertices are removed, and only into free
    // neighbours. No edge ever joins two sectors' free vertices: a collapse v -> w only adds
    // edges from w to v's neighbours, which are free in the sector or not free at all. So every
    // triangle a sector's collapse reads or writes (the stars of v and w, and the triangles
    // across their edges) has a free corner of that sector, no two sectors share one, and the
    // sectors share the mesh without locks; the result does not depend on the threads (the
    // sectors are fixed). The second round's sectors are shifted by half a sector, so that the
    // vertices the first left along its sector edges are free; what is left then goes in one
    // greedy run.
    const int sectors = static_cast<int>(std::clamp<std::size_t>(nt / kMinTrianglesPerSector, 1, kSectors));
    std::vector<int> rest;
    for (std::size_t v = 0; v < nv; ++v) rest.push_back(static_cast<int>(v));
    Progress total;
    for (int round = 0; round < 2 && sectors > 1 && total.removed < to_remove && !rest.empty(); ++round) {
      assignSectors(sectors, 0.5 * round, round == 0);
      deferred_.assign(nv, 0);
      std::vector<std::vector<int>> seeds(sectors);
      for (int v : rest) {
        if (free_[v]) seeds[sector_of_[v]].push_back(v);
        else if (topology_.hasTriangles(v)) deferred_[v] = 1;
      }
      std::vector<Progress> done(sectors);
      const std::size_t quota = to_remove - total.removed;
      tbb::parallel_for(0, sectors, [&](int k) {
        Scratch s;
        greedy(seeds[k], k, quota * seeds[k].size() / std::max<std::size_t>(1, rest.size()), s, done[k]);
      });
      for (const Progress& p : done) total.removed += p.removed, total.max_assigned = std::max(total.max_assigned, p.max_assigned);
      rest.clear();
      for (std::size_t v = 0; v < nv; ++v)
        if (deferred_[v] && !removed_[v]) rest.push_back(static_cast<int>(v));
      // A sector's collapse leaves the half-edge of a vertex that is not free alone (another
      // sector may be writing it), so it may point into a removed triangle: each such vertex
      // gets one of its live triangles' corners back (else nothing reads them again).
      if (!rest.empty()) topology_.restoreVertexHalfEdges(round == 0, [&](int x) { return !free_[x]; });
    }
    Progress last;
    assignSectors(1, 0);
    if (total.removed < to_remove) greedy(rest, -1, to_remove - total.removed, scratch_, last);
    max_assigned_ = std::max(total.max_assigned, last.max_assigned);
    st.reached_target = total.removed + last.removed >= to_remove;
    return output(st);
  }

 private:
  /// Sectors of a large scan: more of them share the work between the threads more evenly,
  /// fewer leave fewer vertices on their edges for the second round (measurements: DESIGN.md,
  /// "Decimation in parallel"). A smaller scan gets one sector per kMinTrianglesPerSector triangles (one:
  /// the greedy runs alone).
  static constexpr std::size_t kSectors = 32;
  static constexpr std::size_t kMinTrianglesPerSector = 2500;

  /// Sectors of equal azimuth span over the scan's azimuths, starting `shift` sectors in (the
  /// sector straddling the start and end is one), and which vertices are free in them. One
  /// sector: none, every vertex is free. `from_original`: no collapse has run yet.
  void assignSectors(int sectors, double shift, bool from_original = false) {
    const std::size_t nv = m_.vertexCount();
    sector_of_.assign(nv, -1);
    free_.assign(nv, 1);
    if (sectors <= 1) return;
    tbb::parallel_for(tbb::blocked_range<std::size_t>(0, nv), [&](const tbb::blocked_range<std::size_t>& r) {
      for (std::size_t v = r.begin(); v < r.end(); ++v)
        if (topology_.hasTriangles(static_cast<int>(v)))
          sector_of_[v] = static_cast<int>(std::floor(ordered_.position(static_cast<int>(v)) * sectors + shift)) % sectors;
    });
    // Before any collapse a vertex's neighbours are its corners' (contiguous), after, its ring.
    tbb::parallel_for(tbb::blocked_range<std::size_t>(0, nv), [&](const tbb::blocked_range<std::size_t>& r) {
      detail::Star star;
      for (std::size_t v = r.begin(); v < r.end(); ++v) {
        if (!topology_.hasTriangles(static_cast<int>(v))) {
          free_[v] = 0;
          continue;
        }
        auto other = [&](int x) { return sector_of_[x] != sector_of_[v]; };
        if (from_original) {
          for (int c = corners_.first[v]; c < corners_.first[v + 1]; ++c)
            if (other(corners_.around[c].next) || other(corners_.around[c].prev)) free_[v] = 0;
          continue;
        }
        topology_.star(static_cast<int>(v), star);
        for (int x : star.ring)
          if (other(x)) free_[v] = 0;
      }
    });
  }

  /// Vertices are tried in a fixed scrambled order (tryOrder), each by the exact bound check.
  /// Nearly coplanar first (the distance of a vertex to the plane of its ring, the order this
  /// replaced) left 5-7 % more triangles and took more time: see DESIGN.md. A vertex refused
  /// once is tried once more, after the queue has run dry, if one of its neighbours changed
  /// since and its refusal was near the bound (see kRetryWithin). Stops once `quota`
  /// triangles are removed; as the order is spread evenly, a target reached early still thins
  /// the whole sector evenly. In a sector, a vertex it may not change (or left in the queue at
  /// the end) is deferred to phase 2.
  void greedy(const std::vector<int>& seeds, int sector, std::size_t quota, Scratch& s, Progress& progress) {
    // A vertex has at most one entry in the queue: one integer, its place in the order above
    // the vertex. A queued vertex whose star changes keeps its entry.
    std::priority_queue<std::uint64_t, std::vector<std::uint64_t>, std::greater<>> queue;
    auto push = [&](int x) {
      if (queued_[x]) return;
      queued_[x] = 1;
      queue.push(std::uint64_t(tryOrder(to_input_[x])) << 32 | std::uint32_t(x));
    };
    for (int v : seeds) {
      if (!topology_.hasTriangles(v) || !tried(v) || removed_[v] || !free_[v]) continue;
      push(v);
    }
    // Refused vertices whose stars changed, for their second try. Tried at the first change,
    // few succeed; tried once the queue is dry, after all the changes around them, more do.
    std::vector<int>& retries = s.retries;
    retries.clear();
    bool retrying = false;
    for (;;) {
      if (queue.empty() && !retrying) {
        retrying = true;
        std::sort(retries.begin(), retries.end());
        retries.erase(std::unique(retries.begin(), retries.end()), retries.end());
        for (int x : retries)
          if (!removed_[x] && tried(x) && refused_by_[x] <= kRetryWithin * o_.max_error_m) push(x);
      }
      if (progress.removed >= quota || queue.empty()) break;
      const int v = static_cast<int>(queue.top() & 0xffffffffu);
      queue.pop();
      if (removed_[v]) continue;
      queued_[v] = 0;
      const Candidate c = evaluate(v, s.plan, s);
      if (c.error > o_.max_error_m) {
        if (c.skipped_unfree) {  // it may still go into a neighbour outside the sector, later
          deferred_[v] = 1;
          continue;
        }
        // A vertex refused this often rarely succeeds later: stop trying (bounds the work).
        ++failures_[v];
        refused_by_[v] = static_cast<float>(c.error);
        continue;
      }
      collapse(s.plan, s, progress);
      for (int x : s.touched) {
        if (!free_[x] || removed_[x] || !tried(x)) continue;
        if (failures_[x] > 0 && !retrying) retries.push_back(x);
        else push(x);
      }
    }
    for (; !queue.empty(); queue.pop()) {
      const int v = static_cast<int>(queue.top() & 0xffffffffu);
      if (sector >= 0 && !removed_[v]) deferred_[v] = 1;
      queued_[v] = 0;
    }
  }

  /// Whether v is still worth trying to remove. A vertex given up stays a target for its
  /// neighbours' collapses; a locked one does not.
  bool tried(int v) const { return !topology_.locked(v) && failures_[v] < kMaxFailures; }

  /// The nearest admissible neighbours of v, by their collapse error; the first within the
  /// bound is taken and left in `plan` (its w, fan and point assignment).
  Candidate evaluate(int v, detail::CollapsePlan& plan, Scratch& s) {
    plan.v = v;
    plan.w = kNone;
    if (!topology_.star(v, plan.star)) return {};
    const bool boundary = plan.star.boundary;
    gatherPoints(v, plan);
    const double sign = error_.meshSign(plan.star.half_edges[0] / 3);
    std::vector<std::pair<double, int>>& order = s.order;
    order.clear();
    auto offer = [&](int w) { order.emplace_back((m_.mesh.vertices[w] - m_.mesh.vertices[v]).squaredNorm(), w); };
    if (boundary) {
      offer(plan.star.ring.front());
      offer(plan.star.ring.back());
    } else {
      for (int w : plan.star.ring) offer(w);
    }
    std::sort(order.begin(), order.end());
    if (order.size() > kCandidates) order.resize(kCandidates);
    Candidate none;
    for (const auto& [d2, w] : order) {
      if (!free_[w]) {
        none.skipped_unfree = true;
        continue;
      }
      const double e = error_.measure(plan, w, sign, o_.max_error_m, s.measure);
      if (e <= o_.max_error_m) {
        plan.w = w;
        plan.error = e;
        return {w, e};
      }
      none.error = std::min(none.error, e);
    }
    return none;
  }

  /// v itself and the original points assigned to its star's triangles.
  void gatherPoints(int v, detail::CollapsePlan& plan) const {
    plan.points.clear();
    plan.points.push_back(v);
    for (int h : plan.star.half_edges)
      for (int p = head_[h / 3]; p != kNone; p = next_point_[p]) plan.points.push_back(p);
  }

  /// Applies `plan` (an accepted evaluation): the topology's collapse, then the star's points
  /// reassigned to the fan's triangles as measured.
  void collapse(const detail::CollapsePlan& plan, Scratch& s, Progress& progress) {
    std::vector<int>& live = s.live;
    for (int h : plan.star.half_edges) head_[h / 3] = kNone;
    progress.removed += static_cast<std::size_t>(topology_.collapse(plan.v, plan.w, plan.star.half_edges, live,
                                                                    [&](int x) { return free_[x] != 0; }));  // else restored after the round
    removed_[plan.v] = 1;
    s.touched.clear();
    for (int t : live)
      for (int k = 0; k < 3; ++k) s.touched.push_back(topology_.vertex(3 * t + k));
    std::sort(s.touched.begin(), s.touched.end());
    s.touched.erase(std::unique(s.touched.begin(), s.touched.end()), s.touched.end());
    // The fan's triangles are the star's surviving ones, in the same order.
    for (std::size_t i = 0; i < plan.points.size(); ++i) {
      const int p = plan.points[i];
      int which = plan.point_fan[i];
      progress.max_assigned = std::max(progress.max_assigned, plan.point_error[i]);
      if (which < 0) {
        which = -1 - which;
        outside_[p] = 1;  // in the sliver a boundary collapse gave up
      }
      const int t = live[static_cast<std::size_t>(which)];
      next_point_[p] = head_[t];
      head_[t] = p;
    }
  }

  PolarMesh output(DecimationStats& st) {
    std::vector<Triangle> triangles = topology_.liveTriangles();
    for (Triangle& t : triangles)
      for (int k = 0; k < 3; ++k) t[k] = to_input_[t[k]];
    PolarMesh out = withTriangles(input_, std::move(triangles));
    st.vertices_out = out.vertexCount();
    st.triangles_out = out.triangleCount();
    st.max_assigned_error_m = max_assigned_;
    return out;
  }

  const PolarMesh& m_;
  const PolarMesh& input_;
  const detail::AzimuthOrder& ordered_;
  const std::vector<int>& to_input_;  ///< ordered_.to_input
  const DecimationOptions& o_;
  detail::VertexCorners corners_;  ///< of the original mesh
  detail::CollapseTopology topology_;
  detail::SegmentWalk walk_;
  std::vector<char> outside_;      ///< the point was cut off by a boundary collapse (declared before error_, which reads it)
  detail::CollapseError error_;
  std::vector<int> head_, next_point_;  ///< per triangle, its first assigned point; per point, the next
  std::vector<char> removed_;
  static constexpr unsigned char kMaxFailures = 2;
  std::vector<unsigned char> failures_;
  std::vector<float> refused_by_;  ///< after a refusal: the least error a candidate was refused by (a lower bound of the best one's)
  /// A refused vertex is tried again only if its refusal was within this many bounds
  /// (measurements: DESIGN.md, "Decimation order").
  static constexpr double kRetryWithin = 1.6;
  /// Only the nearest neighbours are candidates (DESIGN.md, "Decimation order").
  static constexpr std::size_t kCandidates = 4;
  std::vector<char> queued_;    ///< the vertex has an entry in its greedy run's queue
  std::vector<int> sector_of_;  ///< the azimuth sector of each vertex (phase 1)
  std::vector<char> free_;      ///< the vertex and all its neighbours lie in its sector
  std::vector<char> deferred_;  ///< left for phase 2
  double max_assigned_ = 0;
  Scratch scratch_;  ///< the sequential parts'
};

}  // namespace

const char* decimationBoundName(DecimationBound bound) {
  switch (bound) {
    case DecimationBound::both: return "both";
    case DecimationBound::line_of_sight: return "line-of-sight";
    case DecimationBound::points: return "points";
  }
  return "?";
}

bool parseDecimationBound(const std::string& name, DecimationBound& out) {
  for (DecimationBound b : {DecimationBound::both, DecimationBound::line_of_sight, DecimationBound::points}) {
    if (name == decimationBoundName(b)) return out = b, true;
  }
  if (name == "line_of_sight") return out = DecimationBound::line_of_sight, true;
  return false;
}

PolarMesh decimate(const PolarMesh& in, const DecimationOptions& o, DecimationStats* stats) {
  if (!(o.max_error_m > 0 && std::isfinite(o.max_error_m))) {
    throw InvalidArgument("decimation.max_error_m must be a finite number > 0, got " + std::to_string(o.max_error_m));
  }
  if (!(o.target_ratio >= 0 && o.target_ratio < 1)) throw InvalidArgument("decimation.target_ratio must be in [0, 1)");
  DecimationStats local;
  DecimationStats& st = stats ? *stats : local;
  st = {};
  st.vertices_in = in.vertexCount();
  st.triangles_in = in.triangleCount();
  if (in.triangleCount() == 0) {
    st.reached_target = true;
    return in;
  }
  const detail::AzimuthOrder ordered = detail::azimuthOrder(in);
  Decimator d(ordered, in, o);
  return d.run(st);
}

}  // namespace itmnav::terrain
