#include "itmnav/terrain/delaunay_2d.h"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstdlib>
#include <limits>
#include <numeric>
#include <type_traits>
#include <utility>

#include "half_edge.h"
#include "radix_sort.h"
#include "itmnav/core/errors.h"

namespace itmnav::terrain {
namespace {

using i64 = std::int64_t;
__extension__ typedef __int128 i128;  // GCC/Clang extension, exact in-circle tests

/// A lattice node: coordinates below 2^29 (delaunay2d checks), so 32 bits hold them and the
/// points' array, read at every predicate, is half the size it would be in 64 bits.
struct P {
  std::int32_t x, y;
};

/// > 0 when a, b, c turn counter-clockwise (exact: differences below 2^30, products below 2^61).
i64 orient(const P& a, const P& b, const P& c) {
  return (i64(b.x) - a.x) * (i64(c.y) - a.y) - (i64(b.y) - a.y) * (i64(c.x) - a.x);
}

/// True when d lies inside the circle through the counter-clockwise triangle a, b, c. Exact ties
/// (co-circular points) are broken by simulation of simplicity: each point's lift x^2 + y^2 is
/// raised by an infinitesimal that is larger for a smaller rank, so the lowest-ranked point with
/// a non-zero coefficient decides. Only the lift is perturbed, so collinear points stay
/// collinear (no slivers on straight boundaries) and a point and its translate with the same
/// rank are treated alike; the ranks (`rank`, indexed by the point numbers ia..id) are read only
/// for such a tie. All in integers, with no floating-point filter: on the lattice every
/// difference is at most 2^29 in magnitude (delaunay2d checks the span), so the 2 x 2 minors and
/// the lifts fit 64 bits (below 2^60) and each of the three products 128 (below 2^119): fifteen
/// integer multiplications, no branch, cheaper than a filter (Shewchuk's bound) with an exact
/// fallback.
bool inCircle(const P& a, const P& b, const P& c, const P& d, const int* rank, int ia, int ib, int ic, int id) {
  const i64 adx = i64(a.x) - d.x, ady = i64(a.y) - d.y, bdx = i64(b.x) - d.x, bdy = i64(b.y) - d.y, cdx = i64(c.x) - d.x,
            cdy = i64(c.y) - d.y;
  const i64 ka = bdx * cdy - bdy * cdx, kb = cdx * ady - cdy * adx, kc = adx * bdy - ady * bdx;
  const i64 al = adx * adx + ady * ady, bl = bdx * bdx + bdy * bdy, cl = cdx * cdx + cdy * cdy;
  const i128 det = i128(al) * ka + i128(bl) * kb + i128(cl) * kc;
  if (det != 0) return det > 0;
  // The lowest-ranked point with a non-zero coefficient decides.
  const std::pair<int, i64> terms[4] = {{rank[ia], ka}, {rank[ib], kb}, {rank[ic], kc}, {rank[id], -(ka + kb + kc)}};
  int best = -1;
  for (int k = 0; k < 4; ++k)
    if (terms[k].second != 0 && (best < 0 || terms[k].first < terms[best].first)) best = k;
  return best >= 0 && terms[best].second > 0;
}

using detail::kNone;
using detail::nextHalf;
using detail::prevHalf;

class Triangulator {
 public:
  Triangulator(std::vector<P> pts, std::vector<int> rank) : p_(std::move(pts)), rank_(std::move(rank)) {}

  /// Triangulates the points `ids` (in increasing order); points at the same lattice node as a
  /// lower-numbered one are recorded in `duplicate_of` and left out.
  std::vector<Triangle> run(const std::vector<int>& ids, std::vector<int>& duplicate_of) {
    if (ids.size() < 3 || !seed(ids, duplicate_of)) {
      markDuplicates(ids, duplicate_of);  // no triangles, but the duplicates are still reported
      return {};
    }
    std::vector<int> late;  // points that fell inside the hull (can only happen near the seed)
    for (int id : order_) {
      if (id == s0_ || id == s1_ || id == s2_) continue;
      if (!addOutside(id)) late.push_back(id);
    }
    for (int id : late) addInside(id);
    std::vector<Triangle> out;
    out.reserve(v_.size() / 3);
    for (std::size_t t = 0; t < v_.size(); t += 3) out.emplace_back(original_[v_[t]], original_[v_[t + 1]], original_[v_[t + 2]]);
    return out;
  }

 private:
  /// The duplicates by sorting on position (only where the sweep never ran).
  void markDuplicates(std::vector<int> ids, std::vector<int>& duplicate_of) const {
    std::sort(ids.begin(), ids.end(), [this](int a, int b) {
      return p_[a].x != p_[b].x ? p_[a].x < p_[b].x : p_[a].y != p_[b].y ? p_[a].y < p_[b].y : a < b;
    });
    for (std::size_t k = 1; k < ids.size(); ++k) {
      const int prev = duplicate_of[ids[k - 1]] >= 0 ? duplicate_of[ids[k - 1]] : ids[k - 1];
      if (p_[ids[k]].x == p_[prev].x && p_[ids[k]].y == p_[prev].y) duplicate_of[ids[k]] = prev;
    }
  }

  bool seed(const std::vector<int>& ids, std::vector<int>& duplicate_of) {
    i64 minx = std::numeric_limits<i64>::max(), miny = minx, maxx = std::numeric_limits<i64>::min(), maxy = maxx;
    for (int i : ids) {
      minx = std::min(minx, i64(p_[i].x));
      maxx = std::max(maxx, i64(p_[i].x));
      miny = std::min(miny, i64(p_[i].y));
      maxy = std::max(maxy, i64(p_[i].y));
    }
    const double cx = 0.5 * (double(minx) + double(maxx)), cy = 0.5 * (double(miny) + double(maxy));
    auto d2 = [](double ax, double ay, double bx, double by) { return (ax - bx) * (ax - bx) + (ay - by) * (ay - by); };
    double best = std::numeric_limits<double>::infinity();
    for (int i : ids) {
      const double d = d2(double(p_[i].x), double(p_[i].y), cx, cy);
      if (d < best) best = d, s0_ = i;
    }
    best = std::numeric_limits<double>::infinity();
    for (int i : ids) {
      const double d = d2(double(p_[i].x), double(p_[i].y), double(p_[s0_].x), double(p_[s0_].y));
      if (d > 0 && d < best) best = d, s1_ = i;  // d = 0: s0 itself or a duplicate of it
    }
    if (s1_ < 0) return false;  // a single distinct point
    best = std::numeric_limits<double>::infinity();
    double ccx = 0, ccy = 0;
    for (int i : ids) {
      if (i == s0_ || i == s1_ || orient(p_[s0_], p_[s1_], p_[i]) == 0) continue;
      double ux, uy;
      const double r = circumradius2(s0_, s1_, i, ux, uy);
      if (r < best) best = r, s2_ = i, ccx = ux, ccy = uy;
    }
    if (s2_ < 0) return false;  // all collinear
    if (orient(p_[s0_], p_[s1_], p_[s2_]) < 0) std::swap(s1_, s2_);
    // Exact squared distances from an integer centre: every later point is then outside the
    // hull of the points before it, except possibly points inside the seed's circumcircle.
    centre_ = {static_cast<i64>(std::llround(ccx)), static_cast<i64>(std::llround(ccy))};
    // Squared distances fit 64 bits unless the centre lies far outside the lattice's span
    // (a nearly collinear seed): then 128. Both sort the same way.
    i64 reach = 0;
    for (int i : ids) reach = std::max({reach, std::abs(p_[i].x - centre_.x), std::abs(p_[i].y - centre_.y)});
    const std::vector<int> swept =
        reach < (i64{1} << 31) ? sweepOrder<std::uint64_t>(ids, duplicate_of) : sweepOrder<i128>(ids, duplicate_of);
    auto kept = [&duplicate_of](int i) { return duplicate_of[i] >= 0 ? duplicate_of[i] : i; };
    s0_ = kept(s0_), s1_ = kept(s1_), s2_ = kept(s2_);
    // Renumber the points in sweep order: the arrays below are then read nearly in sequence
    // (a shuffled export would make every access a cache miss). Triangles are mapped back at the end.
    original_.clear();
    original_.reserve(swept.size());
    std::vector<P> p;
    std::vector<int> rank;
    p.reserve(swept.size());
    rank.reserve(swept.size());
    int n0 = kNone, n1 = kNone, n2 = kNone;
    for (const int old : swept) {
      if (duplicate_of[old] >= 0) continue;
      const int now = static_cast<int>(original_.size());
      original_.push_back(old);
      p.push_back(p_[static_cast<std::size_t>(old)]);
      rank.push_back(rank_[static_cast<std::size_t>(old)]);
      if (old == s0_) n0 = now;
      if (old == s1_) n1 = now;
      if (old == s2_) n2 = now;
    }
    p_ = std::move(p);
    rank_ = std::move(rank);
    s0_ = n0, s1_ = n1, s2_ = n2;
    order_.resize(original_.size());
    std::iota(order_.begin(), order_.end(), 0);

    const std::size_t n = p_.size();
    hull_next_.assign(n, kNone);
    hull_prev_.assign(n, kNone);
    hull_tri_.assign(n, kNone);
    hash_size_ = static_cast<int>(std::ceil(std::sqrt(double(ids.size())))) + 1;
    hash_.assign(hash_size_, kNone);
    hull_start_ = s0_;
    hull_next_[s0_] = s1_, hull_next_[s1_] = s2_, hull_next_[s2_] = s0_;
    hull_prev_[s2_] = s1_, hull_prev_[s0_] = s2_, hull_prev_[s1_] = s0_;
    hull_tri_[s0_] = 0, hull_tri_[s1_] = 1, hull_tri_[s2_] = 2;
    hashInsert(s0_);
    hashInsert(s1_);
    hashInsert(s2_);
    v_.reserve(6 * ids.size());
    opp_.reserve(6 * ids.size());
    addTriangle(s0_, s1_, s2_, kNone, kNone, kNone);
    return true;
  }

  /// The points `ids` by exact squared distance from centre_ (then by number), duplicates
  /// marked: they lie at the same distance, so within each run of equal distances the points
  /// are sorted by position then number, and the first of each position is kept (the
  /// lowest-numbered).
  template <class Key>
  std::vector<int> sweepOrder(const std::vector<int>& ids, std::vector<int>& duplicate_of) const {
    struct Keyed {
      Key key;
      int id;
      bool operator<(const Keyed& o) const { return key != o.key ? key < o.key : id < o.id; }
    };
    std::vector<Keyed> keyed;
    keyed.reserve(ids.size());
    for (int i : ids) {
      const Key dx = static_cast<Key>(p_[i].x - centre_.x), dy = static_cast<Key>(p_[i].y - centre_.y);
      keyed.push_back({dx * dx + dy * dy, i});  // unsigned: the wrapped square of a negative difference is still its square
    }
    // Ordered by key, then number: the ids come in increasing order, which the stable radix
    // sort keeps.
    if constexpr (std::is_same_v<Key, std::uint64_t>) detail::radixSort(keyed, [](const Keyed& k) { return k.key; });
    else std::sort(keyed.begin(), keyed.end());
    auto samePlace = [this](int a, int b) { return p_[a].x == p_[b].x && p_[a].y == p_[b].y; };
    for (std::size_t a = 0; a < keyed.size();) {
      std::size_t b = a + 1;
      while (b < keyed.size() && keyed[b].key == keyed[a].key) ++b;
      if (b - a > 1) {
        std::sort(keyed.begin() + static_cast<long>(a), keyed.begin() + static_cast<long>(b), [this](const Keyed& u, const Keyed& v) {
          const P &pu = p_[u.id], &pv = p_[v.id];
          return pu.x != pv.x ? pu.x < pv.x : pu.y != pv.y ? pu.y < pv.y : u.id < v.id;
        });
        for (std::size_t k = a + 1; k < b; ++k) {
          const int keep = duplicate_of[keyed[k - 1].id] >= 0 ? duplicate_of[keyed[k - 1].id] : keyed[k - 1].id;
          if (samePlace(keyed[k].id, keep)) duplicate_of[keyed[k].id] = keep;
        }
      }
      a = b;
    }
    std::vector<int> out(keyed.size());
    for (std::size_t k = 0; k < keyed.size(); ++k) out[k] = keyed[k].id;
    return out;
  }

  double circumradius2(int a, int b, int c, double& ux, double& uy) const {
    const double ax = double(p_[a].x), ay = double(p_[a].y);
    const double bx = double(p_[b].x) - ax, by = double(p_[b].y) - ay;
    const double cx = double(p_[c].x) - ax, cy = double(p_[c].y) - ay;
    const double bl = bx * bx + by * by, cl = cx * cx + cy * cy, d = 0.5 / (bx * cy - by * cx);
    const double x = (cy * bl - by * cl) * d, y = (bx * cl - cx * bl) * d;
    ux = ax + x;
    uy = ay + y;
    return x * x + y * y;
  }

  int hashKey(int i) const {
    const double dx = double(p_[i].x - centre_.x), dy = double(p_[i].y - centre_.y);
    const double s = std::abs(dx) + std::abs(dy);
    const double pa = s == 0 ? 0 : (dy > 0 ? 3 - dx / s : 1 + dx / s) / 4;  // pseudo-angle in [0, 1]
    return static_cast<int>(std::floor(pa * hash_size_)) % hash_size_;
  }
  void hashInsert(int i) { hash_[hashKey(i)] = i; }

  int addTriangle(int a, int b, int c, int oa, int ob, int oc) {
    const int t = static_cast<int>(v_.size());
    v_.push_back(a);
    v_.push_back(b);
    v_.push_back(c);
    opp_.push_back(kNone);
    opp_.push_back(kNone);
    opp_.push_back(kNone);
    link(t, oa);
    link(t + 1, ob);
    link(t + 2, oc);
    return t;
  }

  void link(int a, int b) {
    opp_[a] = b;
    if (b != kNone) opp_[b] = a;
  }

  bool visible(int e, int p) const { return orient(p_[e], p_[hull_next_[e]], p_[p]) < 0; }
  /// Point p strictly inside segment ab.
  bool onSegment(int a, int b, int p) const {
    if (orient(p_[a], p_[b], p_[p]) != 0) return false;
    const i64 ax = p_[a].x, ay = p_[a].y, bx = i64(p_[b].x) - ax, by = i64(p_[b].y) - ay;
    const i64 dot = (p_[p].x - ax) * bx + (p_[p].y - ay) * by;
    const i64 len = bx * bx + by * by;
    return dot > 0 && dot < len;
  }

  /// The first hull edge, from `start` on, that `id` sees (kNone: none). The edges a point
  /// outside the (convex) hull sees are one run; when `start` is not in it, the run is searched
  /// for both ways at once, and found from its far end walked back to its first edge. The
  /// answer is the forward walk's, in fewer steps where the run lies just behind `start` (on
  /// grids, whose collinear hull points the hash lands beyond: a forward walk of 14 edges a
  /// point on average at 1 M points, thousands at times).
  int firstVisible(int start, int id) const {
    if (visible(start, id)) return start;
    for (int f = hull_next_[start], b = hull_prev_[start]; f != start; f = hull_next_[f], b = hull_prev_[b]) {
      if (visible(f, id)) return f;
      if (visible(b, id)) {
        while (visible(hull_prev_[b], id)) b = hull_prev_[b];
        return b;
      }
    }
    return kNone;
  }

  /// Sweep step: `id` outside the current hull. Hull half-edges are kept in hull_tri_ before
  /// every legalize(), so flips can move them (see flip()).
  bool addOutside(int id) {
    int start = kNone;
    const int key = hashKey(id);
    for (int j = 0; j < hash_size_; ++j) {
      start = hash_[(key + j) % hash_size_];
      if (start != kNone && hull_next_[start] != kNone) break;
      start = kNone;
    }
    if (start == kNone) start = hull_start_;
    start = hull_prev_[start];
    int e = firstVisible(start, id);
    if (e == kNone) {
      // Seen by no hull edge: on one (lattice points collinear with a long hull edge are
      // common on grids) or inside. An edge it lies on is split where it stands.
      e = start;
      do {
        if (onSegment(e, hull_next_[e], id)) {
          splitEdge(hull_tri_[e], id);
          hashInsert(id);
          return true;
        }
        e = hull_next_[e];
      } while (e != start);
      return false;  // inside the hull
    }
    int t = addTriangle(e, id, hull_next_[e], kNone, kNone, hull_tri_[e]);
    hull_tri_[id] = t + 1;
    hull_tri_[e] = t;
    legalize(t + 2);
    int n = hull_next_[e];
    while (visible(n, id)) {  // walk forward over visible edges
      const int q = hull_next_[n];
      t = addTriangle(n, id, q, hull_tri_[id], kNone, hull_tri_[n]);
      hull_tri_[id] = t + 1;
      legalize(t + 2);
      hull_next_[n] = kNone;  // n leaves the hull
      n = q;
    }
    if (e == start) {  // walk backward
      while (true) {
        const int q = hull_prev_[e];
        if (!visible(q, id)) break;
        t = addTriangle(q, id, e, kNone, hull_tri_[e], hull_tri_[q]);
        hull_tri_[q] = t;
        legalize(t + 2);
        hull_next_[e] = kNone;
        e = q;
      }
    }
    hull_start_ = e;
    hull_prev_[id] = e;
    hull_next_[e] = id;
    hull_prev_[n] = id;
    hull_next_[id] = n;
    hashInsert(id);
    hashInsert(e);
    return true;
  }

  /// Records h as its start vertex's hull half-edge when it lies on the boundary.
  void noteBoundary(int h) {
    if (opp_[h] == kNone) hull_tri_[v_[h]] = h;
  }

  void setTriangle(int t, int a, int b, int c) {
    v_[t] = a;
    v_[t + 1] = b;
    v_[t + 2] = c;
  }

  /// Fallback for a point inside the triangulation (only near the seed, where the distance
  /// order does not guarantee it is outside): split its triangle or edge, then legalize.
  void addInside(int id) {
    const P& q = p_[id];
    for (std::size_t t0 = 0; t0 < v_.size(); t0 += 3) {
      const int t = static_cast<int>(t0);
      const int a = v_[t], b = v_[t + 1], c = v_[t + 2];
      const i64 o0 = orient(p_[a], p_[b], q), o1 = orient(p_[b], p_[c], q), o2 = orient(p_[c], p_[a], q);
      if (o0 < 0 || o1 < 0 || o2 < 0) continue;
      if (o0 == 0) return splitEdge(t, id);
      if (o1 == 0) return splitEdge(t + 1, id);
      if (o2 == 0) return splitEdge(t + 2, id);
      const int ob = opp_[t + 1], oc = opp_[t + 2];
      v_[t + 2] = id;  // (a, b, c) -> (a, b, id), (b, c, id), (c, a, id)
      const int t1 = addTriangle(b, c, id, ob, kNone, t + 1);
      const int t2 = addTriangle(c, a, id, oc, t + 2, t1 + 1);
      noteBoundary(t1);
      noteBoundary(t2);
      legalize(t);
      legalize(t1);
      legalize(t2);
      return;
    }
  }

  /// Splits the edge of half-edge h (a -> b, in triangle (a, b, c)) at point id.
  void splitEdge(int h, int id) {
    const int t = h - h % 3;
    const int a = v_[h], b = v_[nextHalf(h)], c = v_[prevHalf(h)];
    const int oh = opp_[h], obc = opp_[nextHalf(h)], oca = opp_[prevHalf(h)];
    setTriangle(t, c, a, id);  // (c, a, id) and (b, c, id)
    link(t, oca);
    opp_[t + 1] = kNone;
    opp_[t + 2] = kNone;
    const int tb = addTriangle(b, c, id, obc, t + 2, kNone);
    noteBoundary(t);
    noteBoundary(tb);
    if (oh == kNone) {  // a hull edge: the hull gains id between a and b
      hull_next_[a] = id, hull_prev_[id] = a, hull_next_[id] = b, hull_prev_[b] = id;
      hull_tri_[a] = t + 1;
      hull_tri_[id] = tb + 2;
      legalize(t);
      legalize(tb);
      return;
    }
    const int u = oh - oh % 3;  // the other side (b, a, d) -> (a, d, id) and (d, b, id)
    const int d = v_[prevHalf(oh)];
    const int oad = opp_[nextHalf(oh)], odb = opp_[prevHalf(oh)];
    setTriangle(u, a, d, id);
    link(u, oad);
    link(u + 2, t + 1);  // id -> a  with  a -> id
    opp_[u + 1] = kNone;
    const int ud = addTriangle(d, b, id, odb, kNone, u + 1);
    link(ud + 1, tb + 2);  // b -> id  with  id -> b
    noteBoundary(u);
    noteBoundary(ud);
    legalize(t);
    legalize(tb);
    legalize(u);
    legalize(ud);
  }

  /// Restores the Delaunay property across half-edge a (whose triangle holds the new point
  /// opposite a), flipping recursively.
  void legalize(int a) {
    stack_.clear();
    stack_.push_back(a);
    while (!stack_.empty()) {
      a = stack_.back();
      stack_.pop_back();
      const int b = opp_[a];
      if (b == kNone) continue;
      const int an = nextHalf(a), ap = prevHalf(a), bn = nextHalf(b), bp = prevHalf(b);
      const int p0 = v_[a], p1 = v_[an], pl = v_[ap], pr = v_[bp];
      if (!inCircle(p_[p0], p_[p1], p_[pl], p_[pr], rank_.data(), p0, p1, pl, pr)) continue;
      // (p0, p1, pl) + (p1, p0, pr) -> (pr, p1, pl) + (pl, p0, pr)
      v_[a] = pr;
      v_[b] = pl;
      const int hal = opp_[ap], har = opp_[bp];
      link(a, har);
      link(b, hal);
      link(ap, bp);
      if (har == kNone) hull_tri_[pr] = a;  // edge pr -> p1 moved from bp to a
      if (hal == kNone) hull_tri_[pl] = b;  // edge pl -> p0 moved from ap to b
      stack_.push_back(a);
      stack_.push_back(bn);
    }
  }

  std::vector<P> p_;
  std::vector<int> rank_;
  std::vector<int> original_;  // input index of each point, in sweep order
  std::vector<int> order_, v_, opp_, hull_next_, hull_prev_, hull_tri_, hash_, stack_;
  int s0_ = kNone, s1_ = kNone, s2_ = kNone, hull_start_ = kNone, hash_size_ = 1;
  struct {
    i64 x, y;
  } centre_{0, 0};  // may lie outside the lattice's span
};

}  // namespace

Delaunay2dResult delaunay2d(const std::vector<Eigen::Vector2d>& points, double quantum,
                            const std::vector<int>& tie_rank) {
  if (!(quantum > 0)) throw InvalidArgument("delaunay2d: quantum must be > 0");
  Delaunay2dResult result;
  result.duplicate_of.assign(points.size(), -1);
  if (points.empty()) return result;
  Eigen::Vector2d lo = points[0], hi = points[0];
  for (const auto& p : points) {
    if (!p.allFinite()) throw InvalidArgument("delaunay2d: non-finite coordinate");
    lo = lo.cwiseMin(p);
    hi = hi.cwiseMax(p);
  }
  if ((hi - lo).maxCoeff() / quantum > double(1 << 29)) {  // keeps orient() within 64 bits
    throw InvalidArgument("delaunay2d: coordinate span / quantum exceeds 2^29; use a larger quantum");
  }
  std::vector<P> q(points.size());
  for (std::size_t i = 0; i < points.size(); ++i) {
    q[i] = {static_cast<std::int32_t>(std::llround((points[i].x() - lo.x()) / quantum)),
            static_cast<std::int32_t>(std::llround((points[i].y() - lo.y()) / quantum))};
  }
  std::vector<int> ids(points.size());
  std::iota(ids.begin(), ids.end(), 0);
  std::vector<int> rank = tie_rank;
  if (rank.empty()) {
    rank.resize(points.size());
    std::iota(rank.begin(), rank.end(), 0);
  } else if (rank.size() != points.size()) {
    throw InvalidArgument("delaunay2d: tie_rank must be empty or have one entry per point");
  }
  Triangulator t(std::move(q), std::move(rank));
  result.triangles = t.run(ids, result.duplicate_of);
  return result;
}

}  // namespace itmnav::terrain
