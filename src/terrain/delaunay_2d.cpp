#include "itmnav/terrain/delaunay_2d.h"

#include <algorithm>
#include <cstdint>
#include <memory>
#include <numeric>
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
/// fallback. The perturbation is a consistent one, so the triangulation it defines is unique:
/// the same triangles whatever the order the points are inserted in.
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

/// The Hilbert curve as a state machine over its four orientations: per state and quadrant
/// (x bit << 1 | y bit), the quadrant's place along the curve and the state inside it; and the
/// same two levels at a time (per state and the two levels' bits x1 x0 y1 y0: four bits of
/// index and the state after), which halves the chain of dependent look-ups.
struct HilbertTables {
  std::uint8_t place2[4][16] = {}, next2[4][16] = {};
  constexpr HilbertTables() {
    constexpr std::uint8_t kPlace[4][4] = {{0, 1, 3, 2}, {0, 3, 1, 2}, {2, 3, 1, 0}, {2, 1, 3, 0}};
    constexpr std::uint8_t kNext[4][4] = {{1, 0, 3, 0}, {0, 2, 1, 1}, {2, 1, 2, 3}, {3, 3, 0, 2}};
    for (int state = 0; state < 4; ++state)
      for (int bits = 0; bits < 16; ++bits) {
        const int x1 = bits >> 3 & 1, x0 = bits >> 2 & 1, y1 = bits >> 1 & 1, y0 = bits & 1;
        const int q1 = x1 << 1 | y1, q0 = x0 << 1 | y0;
        const int mid = kNext[state][q1];
        place2[state][bits] = static_cast<std::uint8_t>(kPlace[state][q1] << 2 | kPlace[mid][q0]);
        next2[state][bits] = kNext[mid][q0];
      }
  }
};
constexpr HilbertTables kHilbert;

/// The index of (x, y) along a Hilbert curve over a 2^(2 pairs) square.
std::uint32_t hilbertIndex(std::uint32_t x, std::uint32_t y, int pairs) {
  std::uint32_t d = 0, state = 0;
  for (int b = 2 * pairs - 2; b >= 0; b -= 2) {
    const std::uint32_t bits = ((x >> b) & 3u) << 2 | ((y >> b) & 3u);
    d = d << 4 | kHilbert.place2[state][bits];
    state = kHilbert.next2[state][bits];
  }
  return d;
}

/// A deterministic scramble of a point's number (splitmix64's finalizer): its BRIO round.
std::uint64_t scramble(std::uint64_t z) {
  z += 0x9e3779b97f4a7c15ull;
  z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ull;
  z = (z ^ (z >> 27)) * 0x94d049bb133111ebull;
  return z ^ (z >> 31);
}

using detail::kNone;
/// Triangle t's half-edges are 4t, 4t + 1 and 4t + 2 (corner k to corner k + 1; the fourth
/// slot is unused): its triangle, next and previous half-edge are then bit operations, where the
/// modulo by 3 of the decimator's numbering (half_edge.h) took a tenth of the time on the flips'
/// path (4-6 % faster at 100 k to 1 M points; and a triangle never straddles a cache line).
int triangleOf(int h) { return h & ~3; }
int nextHalf(int h) { return (h & 3) == 2 ? h - 2 : h + 1; }
int prevHalf(int h) { return (h & 3) == 0 ? h + 2 : h - 1; }

/// Incremental Delaunay triangulation: points inserted in a biased randomized insertion order
/// (BRIO, Amenta, Choi and Rote, "Incremental constructions con BRIO", SoCG 2003: rounds of
/// doubling size, each along a Hilbert curve), each located by a visibility walk from the
/// triangle made last, its triangle (or edge) split and the Delaunay property restored by
/// Lawson's flips. A point outside the hull is joined to the hull edges it sees. The random
/// rounds keep the flips at about three a point; a sweep in order of distance from a seed
/// (this triangulator before) flipped 5-6 a point on jittered directions.
class Triangulator {
 public:
  /// `tie_rank`: per point, its rank for co-circular ties (see inCircle); empty: its number.
  Triangulator(std::vector<P> pts, const std::vector<int>& tie_rank) : p_(std::move(pts)), tie_rank_(tie_rank) {}

  /// Triangulates the points; those at the same lattice node as a lower-numbered one are
  /// recorded in `duplicate_of` and left out.
  std::vector<Triangle> run(std::vector<int>& duplicate_of) {
    order(duplicate_of);
    const int n = static_cast<int>(p_.size());
    if (n < 3) return {};
    // The first triangle: the first two points and the next one off their line.
    int s0 = 0, s1 = 1, s2 = kNone;
    for (int i = 2; i < n && s2 == kNone; ++i)
      if (orient(p_[s0], p_[s1], p_[i]) != 0) s2 = i;
    if (s2 == kNone) return {};  // all collinear
    if (orient(p_[s0], p_[s1], p_[s2]) < 0) std::swap(s0, s1);
    hull_next_.assign(n, kNone);
    hull_prev_.assign(n, kNone);
    hull_tri_.assign(n, kNone);
    hull_next_[s0] = s1, hull_next_[s1] = s2, hull_next_[s2] = s0;
    hull_prev_[s2] = s1, hull_prev_[s0] = s2, hull_prev_[s1] = s0;
    hull_tri_[s0] = 0, hull_tri_[s1] = 1, hull_tri_[s2] = 2;
    // At most 2n - 5 triangles: the slots never outgrow 8n (not zeroed: each is written
    // when its triangle is made).
    he_.reset(new HalfEdge[8 * static_cast<std::size_t>(n)]);
    addTriangle(s0, s1, s2, kNone, kNone, kNone);
    for (int id = 0; id < n; ++id)
      if (id != s0 && id != s1 && id != s2) insert(id);
    std::vector<Triangle> out(static_cast<std::size_t>(half_edges_) / 4);
    for (std::size_t t = 0; t < out.size(); ++t)
      out[t] = Triangle(original_[he_[4 * t].v], original_[he_[4 * t + 1].v], original_[he_[4 * t + 2].v]);
    return out;
  }

 private:
  /// A half-edge: its start vertex and its twin (kNone on the hull), side by side (the flips
  /// read both).
  struct HalfEdge {
    int v, opp;
  };

  /// Marks duplicates and renumbers the other points in insertion order (the arrays are then
  /// read nearly in sequence; a shuffled export would make every access a cache miss; the
  /// triangles are mapped back at the end). A radix sort by cell along a Hilbert curve over
  /// about 4n cells (stable: in a cell by number), the few points that share a cell sorted by
  /// position (those at one node are then neighbours, the lowest-numbered first); then a stable
  /// split into the BRIO rounds: each round in curve order, a point's round from its scrambled
  /// number (half the points in the last round, a quarter in the one before, ..., about 128 in
  /// the first).
  void order(std::vector<int>& duplicate_of) {
    const std::size_t count = p_.size();
    std::int32_t extent = 0;
    for (const P& q : p_) extent = std::max({extent, q.x, q.y});
    int bits = 1;
    while (bits < 30 && (extent >> bits) > 0) ++bits;
    int pairs = 1;  // the curve's levels, two at a time: 16^pairs >= 4 n
    while (2 * pairs < std::min(bits, 16) && (std::size_t{1} << (4 * pairs)) < 4 * count) ++pairs;
    const int shift = std::max(0, bits - 2 * pairs);
    struct Keyed {
      std::uint32_t cell;
      int id;
    };
    std::vector<Keyed> keyed(count);
    for (std::size_t k = 0; k < count; ++k) {
      const P& q = p_[k];
      keyed[k] = {hilbertIndex(std::uint32_t(q.x) >> shift, std::uint32_t(q.y) >> shift, pairs),
                  static_cast<int>(k)};
    }
    detail::radixSort(keyed, [](const Keyed& k) { return std::uint64_t{k.cell}; });
    auto samePlace = [this](int a, int b) { return p_[a].x == p_[b].x && p_[a].y == p_[b].y; };
    for (std::size_t a = 0; a < keyed.size();) {
      std::size_t b = a + 1;
      while (b < keyed.size() && keyed[b].cell == keyed[a].cell) ++b;
      if (b - a > 1) {
        std::sort(keyed.begin() + static_cast<long>(a), keyed.begin() + static_cast<long>(b), [this](const Keyed& u, const Keyed& v) {
          const P &pu = p_[u.id], &pv = p_[v.id];
          return pu.x != pv.x ? pu.x < pv.x : pu.y != pv.y ? pu.y < pv.y : u.id < v.id;
        });
        for (std::size_t k = a + 1; k < b; ++k) {
          const int prev = keyed[k - 1].id, keep = duplicate_of[prev] >= 0 ? duplicate_of[prev] : prev;
          if (samePlace(keyed[k].id, keep)) duplicate_of[keyed[k].id] = keep;
        }
      }
      a = b;
    }
    int rounds = 1;
    while ((std::size_t{64} << rounds) < count && rounds < 24) ++rounds;
    std::vector<std::size_t> start(static_cast<std::size_t>(rounds) + 1, 0);
    std::vector<std::uint8_t> round_of(keyed.size());
    std::size_t kept = 0;
    for (std::size_t k = 0; k < keyed.size(); ++k) {
      if (duplicate_of[keyed[k].id] >= 0) continue;
      const std::uint64_t z = scramble(static_cast<std::uint64_t>(keyed[k].id)) | (std::uint64_t{1} << 63);
      const int round = rounds - 1 - std::min(rounds - 1, __builtin_ctzll(z));
      round_of[k] = static_cast<std::uint8_t>(round);
      ++start[static_cast<std::size_t>(round) + 1];
      ++kept;
    }
    std::partial_sum(start.begin(), start.end(), start.begin());
    original_.resize(kept);
    std::vector<P> p(kept);
    std::vector<int> rank(tie_rank_.empty() ? 0 : kept);
    for (std::size_t k = 0; k < keyed.size(); ++k) {
      const int old = keyed[k].id;
      if (duplicate_of[old] >= 0) continue;
      const std::size_t now = start[round_of[k]]++;
      original_[now] = old;
      p[now] = p_[static_cast<std::size_t>(old)];
      if (!rank.empty()) rank[now] = tie_rank_[static_cast<std::size_t>(old)];
    }
    p_ = std::move(p);
    rank_ = std::move(rank);
    rank_of_ = rank_.empty() ? original_.data() : rank_.data();  // by default a point's rank is its number
  }

  /// Inserts point `id`: a visibility walk from the triangle made last (it never cycles on a
  /// Delaunay triangulation: Edelsbrunner, 1990; a scan of every triangle stands by all the
  /// same), which ends in the triangle holding the point or at a hull edge that sees it.
  void insert(int id) {
    const P& q = p_[id];
    int t = half_edges_ - 4, from = kNone;
    for (int steps = 0;; ++steps) {
      if (steps > half_edges_) return insertByScan(id);
      // The point's side of each edge (the one walked in through is known to be inside).
      const int a = he_[t].v, b = he_[t + 1].v, c = he_[t + 2].v;
      i64 side[3] = {1, 1, 1};
      int cross = kNone;
      if (t != from && (side[0] = orient(p_[a], p_[b], q)) < 0) cross = t;
      else if (t + 1 != from && (side[1] = orient(p_[b], p_[c], q)) < 0) cross = t + 1;
      else if (t + 2 != from && (side[2] = orient(p_[c], p_[a], q)) < 0) cross = t + 2;
      if (cross == kNone) return insertInto(t, id, side);
      if (he_[cross].opp == kNone) return addOutside(he_[cross].v, id);
      from = he_[cross].opp;
      t = triangleOf(from);
    }
  }

  /// The same by testing every triangle (the walk's safety net, never needed so far).
  void insertByScan(int id) {
    const P& q = p_[id];
    for (int t = 0; t < half_edges_; t += 4) {
      i64 side[3];
      for (int k = 0; k < 3; ++k) side[k] = orient(p_[he_[t + k].v], p_[he_[nextHalf(t + k)].v], q);
      if (side[0] >= 0 && side[1] >= 0 && side[2] >= 0) return insertInto(t, id, side);
    }
    for (int h = 0; h < half_edges_; ++h)
      if ((h & 3) != 3 && he_[h].opp == kNone && orient(p_[he_[h].v], p_[he_[nextHalf(h)].v], q) < 0) return addOutside(he_[h].v, id);
  }

  /// Point `id` inside triangle t or on one of its edges (`side`: its orientation against each,
  /// none negative): split it, then legalize.
  void insertInto(int t, int id, const i64 (&side)[3]) {
    if (side[0] == 0) return splitEdge(t, id);
    if (side[1] == 0) return splitEdge(t + 1, id);
    if (side[2] == 0) return splitEdge(t + 2, id);
    const int a = he_[t].v, b = he_[t + 1].v, c = he_[t + 2].v;
    const int ob = he_[t + 1].opp, oc = he_[t + 2].opp;
    he_[t + 2].v = id;  // (a, b, c) -> (a, b, id), (b, c, id), (c, a, id)
    const int t1 = addTriangle(b, c, id, ob, kNone, t + 1);
    const int t2 = addTriangle(c, a, id, oc, t + 2, t1 + 1);
    noteBoundary(t1);
    noteBoundary(t2);
    legalize(t);
    legalize(t1);
    legalize(t2);
  }

  int addTriangle(int a, int b, int c, int oa, int ob, int oc) {
    const int t = half_edges_;
    half_edges_ += 4;
    he_[t] = {a, kNone};
    he_[t + 1] = {b, kNone};
    he_[t + 2] = {c, kNone};
    link(t, oa);
    link(t + 1, ob);
    link(t + 2, oc);
    return t;
  }

  void link(int a, int b) {
    he_[a].opp = b;
    if (b != kNone) he_[b].opp = a;
  }

  bool visible(int e, int p) const { return orient(p_[e], p_[hull_next_[e]], p_[p]) < 0; }

  /// `id` outside the hull, seen by the hull edge from e: joined to every hull edge it sees (one
  /// run, on either side of e's). Hull half-edges are kept in hull_tri_ before every
  /// legalize(), so flips can move them (see legalize()).
  void addOutside(int e, int id) {
    int t = addTriangle(e, id, hull_next_[e], kNone, kNone, hull_tri_[e]);
    hull_tri_[id] = t + 1;
    hull_tri_[e] = t;
    legalize(t + 2);
    int n = hull_next_[e];
    while (visible(n, id)) {  // forward over the visible edges
      const int q = hull_next_[n];
      t = addTriangle(n, id, q, hull_tri_[id], kNone, hull_tri_[n]);
      hull_tri_[id] = t + 1;
      legalize(t + 2);
      n = q;
    }
    while (true) {  // and backward
      const int q = hull_prev_[e];
      if (!visible(q, id)) break;
      t = addTriangle(q, id, e, kNone, hull_tri_[e], hull_tri_[q]);
      hull_tri_[q] = t;
      legalize(t + 2);
      e = q;
    }
    hull_prev_[id] = e;
    hull_next_[e] = id;
    hull_prev_[n] = id;
    hull_next_[id] = n;
  }

  /// Records h as its start vertex's hull half-edge when it lies on the boundary.
  void noteBoundary(int h) {
    if (he_[h].opp == kNone) hull_tri_[he_[h].v] = h;
  }

  void setTriangle(int t, int a, int b, int c) {
    he_[t].v = a;
    he_[t + 1].v = b;
    he_[t + 2].v = c;
  }

  /// Splits the edge of half-edge h (a -> b, in triangle (a, b, c)) at point id.
  void splitEdge(int h, int id) {
    const int t = triangleOf(h);
    const int a = he_[h].v, b = he_[nextHalf(h)].v, c = he_[prevHalf(h)].v;
    const int oh = he_[h].opp, obc = he_[nextHalf(h)].opp, oca = he_[prevHalf(h)].opp;
    setTriangle(t, c, a, id);  // (c, a, id) and (b, c, id)
    link(t, oca);
    he_[t + 1].opp = kNone;
    he_[t + 2].opp = kNone;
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
    const int u = triangleOf(oh);  // the other side (b, a, d) -> (a, d, id) and (d, b, id)
    const int d = he_[prevHalf(oh)].v;
    const int oad = he_[nextHalf(oh)].opp, odb = he_[prevHalf(oh)].opp;
    setTriangle(u, a, d, id);
    link(u, oad);
    link(u + 2, t + 1);  // id -> a  with  a -> id
    he_[u + 1].opp = kNone;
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
      const int b = he_[a].opp;
      if (b == kNone) continue;
      const int an = nextHalf(a), ap = prevHalf(a), bn = nextHalf(b), bp = prevHalf(b);
      const int p0 = he_[a].v, p1 = he_[an].v, pl = he_[ap].v, pr = he_[bp].v;
      if (!inCircle(p_[p0], p_[p1], p_[pl], p_[pr], rank_of_, p0, p1, pl, pr)) continue;
      // (p0, p1, pl) + (p1, p0, pr) -> (pr, p1, pl) + (pl, p0, pr)
      he_[a].v = pr;
      he_[b].v = pl;
      const int hal = he_[ap].opp, har = he_[bp].opp;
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
  const std::vector<int>& tie_rank_;
  std::vector<int> rank_;       // tie_rank_ in insertion order (none when tie_rank_ is)
  const int* rank_of_ = nullptr;  // each point's rank, in insertion order
  std::vector<int> original_;  // input index of each point, in insertion order
  std::unique_ptr<HalfEdge[]> he_;
  int half_edges_ = 0;
  std::vector<int> hull_next_, hull_prev_, hull_tri_, stack_;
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
  if (!tie_rank.empty() && tie_rank.size() != points.size()) {
    throw InvalidArgument("delaunay2d: tie_rank must be empty or have one entry per point");
  }
  // Rounded to the nearest node, halves away from zero (llround's rule, without its call: v is
  // at least 0 and below 2^30, so truncation is its floor and v - floor(v) is exact).
  auto node = [quantum](double offset) {
    const double v = offset / quantum;
    const auto f = static_cast<std::int32_t>(v);
    return f + (v - f >= 0.5 ? 1 : 0);
  };
  std::vector<P> q(points.size());
  for (std::size_t i = 0; i < points.size(); ++i) q[i] = {node(points[i].x() - lo.x()), node(points[i].y() - lo.y())};
  Triangulator t(std::move(q), tie_rank);
  result.triangles = t.run(result.duplicate_of);
  return result;
}

}  // namespace itmnav::terrain
