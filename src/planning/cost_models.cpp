#include "itmnav/planning/cost_models.h"
#include "itmnav/core/geometry.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include "itmnav/core/errors.h"
#include "itmnav/planning/footprint_grid.h"

namespace itmnav::planning {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

class DistanceCost : public CostModel {
 public:
  DistanceCost(const terrain::Itm& itm, AreaTerm form) : itm_(itm), form_(form) {}
  double edgeCost(int i, int j) override { return edgeTerms(i, j).cost; }
  EdgeTerms edgeTerms(int i, int j) override {
    EdgeTerms t;
    t.distance_m = (itm_.centroid[j] - itm_.centroid[i]).norm();
    t.area_term = areaTerm(t.distance_m, itm_.area[i], itm_.area[j], form_);
    t.cost = t.distance_m * t.area_term;
    return t;
  }
  bool cellTraversable(int) override { return true; }

 protected:
  const terrain::Itm& itm_;
  AreaTerm form_;
};

/// Eq. 1 with the slope of cell j itself in place of the footprint terms.
class SlopeCost : public DistanceCost {
 public:
  SlopeCost(const terrain::Itm& itm, const RoverModel& rover, AreaTerm form)
      : DistanceCost(itm, form), max_(rover.slope_max_deg * kDegree), weight_(rover.slope_weight) {}
  double edgeCost(int i, int j) override { return edgeTerms(i, j).cost; }
  EdgeTerms edgeTerms(int i, int j) override {
    EdgeTerms t = DistanceCost::edgeTerms(i, j);
    t.alpha = cellTraversable(j) ? 1 + weight_ * itm_.slope[j] / max_ : kInf;
    t.cost = std::isfinite(t.alpha) ? t.cost * t.alpha : kInf;
    return t;
  }
  bool cellTraversable(int cell) override { return itm_.slope[cell] <= max_; }

 private:
  double max_, weight_;
};

class FootprintCost : public CostModel {
 public:
  FootprintCost(const terrain::Itm& itm, const RoverModel& rover, AreaTerm form)
      : itm_(itm), rover_(rover), form_(form), cache_(itm.cellCount()), cached_(itm.cellCount(), 0) {
    if (rover.exact_footprint) {
      cells_of_vertex_.resize(itm.mesh.vertices.size());
      for (std::size_t t = 0; t < itm.cellCount(); ++t)
        for (int k = 0; k < 3; ++k) cells_of_vertex_[itm.mesh.triangles[t][k]].push_back(static_cast<int>(t));
    } else {
      grid_ = std::make_unique<FootprintGrid>(itm, rover.footprint_radius_m);
    }
  }
  double edgeCost(int i, int j) override {
    const FootprintTerms& f = terms(j);
    if (!std::isfinite(gammaPenalty(f.roughness_m, rover_))) return kInf;  // the search's fast path
    return edgeTerms(i, j).cost;
  }
  EdgeTerms edgeTerms(int i, int j) override {
    const FootprintTerms& f = terms(j);
    EdgeTerms t;
    t.footprint = true;
    t.roughness_m = f.roughness_m;
    t.footprint_cells = f.cells;
    t.gamma = gammaPenalty(f.roughness_m, rover_);
    const Vector travel = itm_.centroid[j] - itm_.centroid[i];
    const TrackAngles a = trackAngles(f.mean_normal, travel, itm_.up);
    t.theta = a.theta;
    t.phi = a.phi;
    t.alpha = alphaPenalty(a.theta, rover_);
    t.beta = betaPenalty(a.phi, rover_);
    t.distance_m = travel.norm();
    t.area_term = areaTerm(t.distance_m, itm_.area[i], itm_.area[j], form_);
    const bool finite = std::isfinite(t.gamma) && std::isfinite(t.alpha) && std::isfinite(t.beta);
    t.cost = finite ? t.distance_m * t.alpha * t.beta * t.gamma * t.area_term : kInf;  // Eq. 1
    return t;
  }
  bool cellTraversable(int cell) override {
    const FootprintTerms& f = terms(cell);
    if (!std::isfinite(gammaPenalty(f.roughness_m, rover_))) return false;
    // Climbing or descending straight along the gradient is the gentlest heading.
    const double tilt = std::acos(std::clamp(f.mean_normal.dot(itm_.up), -1.0, 1.0));
    return tilt <= std::max(rover_.theta_max_deg, -rover_.theta_min_deg) * kDegree;
  }
  std::size_t footprintsComputed() const override { return computed_; }
  std::optional<FootprintTerms> footprintTerms(int cell) override { return terms(cell); }

 private:
  const FootprintTerms& terms(int cell) {
    if (!cached_[cell]) {
      cache_[cell] = grid_ ? grid_->terms(cell) : computeFootprint(itm_, cells_of_vertex_, cell, rover_.footprint_radius_m);
      cached_[cell] = 1;
      ++computed_;
    }
    return cache_[cell];
  }
  const terrain::Itm& itm_;
  RoverModel rover_;
  AreaTerm form_;
  std::vector<std::vector<int>> cells_of_vertex_;  // exact footprints
  std::unique_ptr<FootprintGrid> grid_;            // binned footprints (default)
  std::vector<FootprintTerms> cache_;
  std::vector<char> cached_;
  std::size_t computed_ = 0;
};

}  // namespace

CostKind parseCostKind(const std::string& name) {
  if (name == "distance") return CostKind::distance;
  if (name == "slope") return CostKind::slope;
  if (name == "footprint") return CostKind::footprint;
  throw InvalidArgument("cost model '" + name + "': expected distance, slope or footprint");
}

const char* costKindName(CostKind kind) {
  switch (kind) {
    case CostKind::distance: return "distance";
    case CostKind::slope: return "slope";
    case CostKind::footprint: return "footprint";
  }
  return "?";
}

FootprintTerms computeFootprint(const terrain::Itm& itm, const std::vector<std::vector<int>>& cells_of_vertex,
                                int cell, double radius) {
  const Point& xj = itm.centroid[cell];
  const double r2 = radius * radius;
  // Walk outwards through shared vertices: a vertex within r brings in every cell around it.
  thread_local std::vector<int> cells, vertex_stack;
  thread_local std::vector<int> seen_cell_mark, seen_vertex_mark;
  thread_local int stamp = 0;
  if (seen_cell_mark.size() < itm.cellCount()) seen_cell_mark.assign(itm.cellCount(), 0);
  if (seen_vertex_mark.size() < itm.mesh.vertices.size()) seen_vertex_mark.assign(itm.mesh.vertices.size(), 0);
  if (++stamp == 0) {
    std::fill(seen_cell_mark.begin(), seen_cell_mark.end(), 0);
    std::fill(seen_vertex_mark.begin(), seen_vertex_mark.end(), 0);
    stamp = 1;
  }
  cells.clear();
  vertex_stack.clear();
  auto addCell = [&](int t) {
    if (seen_cell_mark[t] == stamp) return;
    seen_cell_mark[t] = stamp;
    cells.push_back(t);
    for (int k = 0; k < 3; ++k) {
      const int v = itm.mesh.triangles[t][k];
      if (seen_vertex_mark[v] == stamp) continue;
      seen_vertex_mark[v] = stamp;
      if ((itm.mesh.vertices[v] - xj).squaredNorm() < r2) vertex_stack.push_back(v);
    }
  };
  addCell(cell);
  std::vector<int> inside;  // vertices within r, for Eq. 9
  while (!vertex_stack.empty()) {
    const int v = vertex_stack.back();
    vertex_stack.pop_back();
    inside.push_back(v);
    for (int t : cells_of_vertex[v]) addCell(t);
  }
  FootprintTerms f;
  f.cells = static_cast<int>(cells.size());
  // Eq. 2 with each n_k in the mesh's own consistent orientation, the sum then turned up. A
  // patch's summed A_k n_k depends only on its rim, so range noise cancels; flipping every
  // n_k up first would not cancel the folded slivers of the close range, tilting n-bar by 10
  // degrees there (measured on sick360 scans) and faking 7 cm of roughness 0.4 m out.
  Vector sum = Vector::Zero();
  for (int t : cells) {
    const auto& tri = itm.mesh.triangles[t];
    const Point& a = itm.mesh.vertices[tri[0]];
    sum += 0.5 * (itm.mesh.vertices[tri[1]] - a).cross(itm.mesh.vertices[tri[2]] - a);
  }
  if (sum.dot(itm.up) < 0) sum = -sum;
  f.mean_normal = sum.norm() > 0 ? Vector(sum.normalized()) : itm.normal[cell];
  // Eq. 9 (printed with x_i; the plane goes through x_j, the cell being entered). A footprint
  // with no vertex inside r (one big cell) is measured on the cell's own corners.
  if (inside.empty())
    for (int k = 0; k < 3; ++k) inside.push_back(itm.mesh.triangles[cell][k]);
  for (int v : inside) f.roughness_m = std::max(f.roughness_m, std::abs(f.mean_normal.dot(itm.mesh.vertices[v] - xj)));
  return f;
}

TrackAngles trackAngles(const Vector& n, const Vector& travel, const Vector& up) {
  const Vector c = n.cross(travel);  // Eq. 3, c = n x (x_j - x_i) (printed as x_i - x_i)
  const Vector a = c.cross(n);       // Eq. 4: along the ground, forwards
  auto elevation = [&](const Vector& v) {
    const double z = v.dot(up);
    return std::atan2(z, (v - z * up).norm());
  };
  TrackAngles out;
  if (c.norm() < 1e-12) return out;  // no horizontal motion
  out.phi = std::abs(elevation(c));  // Eq. 5
  out.theta = elevation(a);          // Eq. 6
  return out;
}

double alphaPenalty(double theta, const RoverModel& rover) {
  const double tmax = rover.theta_max_deg * kDegree, tmin = rover.theta_min_deg * kDegree;
  if (theta > tmax || theta < tmin) return kInf;  // Eq. 7
  if (theta >= 0) return tmax > 0 ? 1 + rover.ka * theta / tmax : 1;
  return tmin < 0 ? 1 + rover.ka * theta / tmin : 1;
}

double betaPenalty(double phi, const RoverModel& rover) { return phi <= rover.phi_max_deg * kDegree ? 1 : kInf; }

double gammaPenalty(double roughness_m, const RoverModel& rover) { return roughness_m <= rover.delta_max_m ? 1 : kInf; }

AreaTerm parseAreaTerm(const std::string& name) {
  if (name == "paper") return AreaTerm::paper;
  if (name == "shape") return AreaTerm::shape;
  if (name == "none") return AreaTerm::none;
  throw InvalidArgument("area term '" + name + "': expected paper, shape or none");
}

const char* areaTermName(AreaTerm form) {
  switch (form) {
    case AreaTerm::paper: return "paper";
    case AreaTerm::shape: return "shape";
    case AreaTerm::none: return "none";
  }
  return "?";
}

double areaTerm(double distance, double area_i, double area_j, AreaTerm form) {
  if (form == AreaTerm::none) return 1;
  const double a = area_i + area_j;
  if (a <= 0) return kInf;  // two degenerate cells: nothing to stand on
  const double e = form == AreaTerm::paper ? distance / a : distance * distance / a;
  return std::exp(std::min(e, 50.0));
}

std::unique_ptr<CostModel> makeCostModel(CostKind kind, const terrain::Itm& itm, const RoverModel& rover,
                                         AreaTerm form) {
  switch (kind) {
    case CostKind::distance: return std::make_unique<DistanceCost>(itm, form);
    case CostKind::slope: return std::make_unique<SlopeCost>(itm, rover, form);
    case CostKind::footprint: return std::make_unique<FootprintCost>(itm, rover, form);
  }
  throw InvalidArgument("unknown cost model");
}

}  // namespace itmnav::planning
