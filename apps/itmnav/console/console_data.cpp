#include "console_data.h"

#include <cmath>
#include <cstring>
#include <fstream>
#include <map>
#include <limits>
#include <set>

#include "itmnav/core/errors.h"
#include "itmnav/core/geometry.h"
#include "itmnav/io/ply.h"
#include "itmnav/report/json.h"
#include "itmnav/core/geometry.h"
#include "itmnav/terrain/dem_mesh.h"
#include "itmnav/terrain/polar_triangulation.h"

namespace itmnav::cli::console {
namespace fs = std::filesystem;

fs::path resolveInside(const fs::path& root, const std::string& relative, bool directory) {
  if (relative.empty() && !directory) throw RequestError(400, "no file named");
  if (relative.front() == '/' || relative.find('\\') != std::string::npos || relative.find('\0') != std::string::npos)
    throw RequestError(403, "'" + relative + "': only paths inside the served folder, relative to it");
  const fs::path rel(relative);
  for (const auto& part : rel)
    if (part == "..") throw RequestError(403, "'" + relative + "': '..' is not served");
  std::error_code ec;
  const fs::path base = fs::weakly_canonical(root, ec);
  const fs::path full = fs::weakly_canonical(root / rel, ec);
  if (ec) throw RequestError(404, "'" + relative + "': not found");
  // A symbolic link inside the folder must not lead out of it.
  const auto [b, f] = std::mismatch(base.begin(), base.end(), full.begin(), full.end());
  if (b != base.end()) throw RequestError(403, "'" + relative + "' leads out of the served folder");
  if (directory ? !fs::is_directory(full, ec) : !fs::is_regular_file(full, ec))
    throw RequestError(404, "'" + relative + "': no such " + (directory ? "folder" : "file"));
  return full;
}

namespace {
void put(std::string& out, const void* data, std::size_t bytes) { out.append(static_cast<const char*>(data), bytes); }
}  // namespace

std::string encodeMesh(const TriangleMesh& mesh, const std::vector<std::pair<std::string, std::vector<float>>>& face_attributes) {
  Bounds b;
  for (const Point& p : mesh.vertices) b.add(p);
  const Point origin = b.empty() ? Point::Zero() : Point(0.5 * (b.min + b.max));
  nlohmann::json header = {{"vertices", mesh.vertices.size()}, {"faces", mesh.triangles.size()},
                           {"origin", {origin.x(), origin.y(), origin.z()}}, {"face_attributes", nlohmann::json::array()}};
  for (const auto& [name, values] : face_attributes) {
    if (values.size() != mesh.triangles.size()) throw InvalidArgument("face attribute '" + name + "': one value per face expected");
    header["face_attributes"].push_back(name);
  }
  std::string h = header.dump();
  h.append((4 - h.size() % 4) % 4, ' ');
  std::string out = "ITMB";
  const auto hl = static_cast<std::uint32_t>(h.size());
  put(out, &hl, 4);
  out += h;
  out.reserve(out.size() + mesh.vertices.size() * 12 + mesh.triangles.size() * (12 + 4 * face_attributes.size()));
  for (const Point& p : mesh.vertices) {
    const float v[3] = {static_cast<float>(p.x() - origin.x()), static_cast<float>(p.y() - origin.y()),
                        static_cast<float>(p.z() - origin.z())};
    put(out, v, sizeof v);
  }
  for (const Triangle& t : mesh.triangles) {
    const std::uint32_t i[3] = {static_cast<std::uint32_t>(t[0]), static_cast<std::uint32_t>(t[1]), static_cast<std::uint32_t>(t[2])};
    put(out, i, sizeof i);
  }
  for (const auto& [name, values] : face_attributes) put(out, values.data(), values.size() * sizeof(float));
  return out;
}

std::vector<std::pair<std::string, std::vector<float>>> displayAttributes(const TriangleMesh& mesh, const terrain::Itm& itm) {
  std::vector<std::pair<std::string, std::vector<float>>> out;
  std::vector<float> slope(itm.cellCount());
  for (std::size_t t = 0; t < slope.size(); ++t) slope[t] = static_cast<float>(itm.slope[t] / kDegree);
  out.emplace_back("slope_deg", std::move(slope));
  for (const auto& [name, a] : mesh.face_attributes) {
    if (name == "slope_deg" || a.values.size() != mesh.triangles.size()) continue;
    out.emplace_back(name, std::vector<float>(a.values.begin(), a.values.end()));
  }
  return out;
}

TriangleMesh demDisplayMesh(const Dem& dem, int step) {
  if (step <= 1) return terrain::demToMesh(dem);
  Dem coarse = dem;
  coarse.cols = (dem.cols + step - 1) / step;
  coarse.rows = (dem.rows + step - 1) / step;
  coarse.cell_x = dem.cell_x * step;
  coarse.cell_y = dem.cell_y * step;
  // Keep the first post's centre where it was.
  coarse.origin_x = dem.centerX(0) - 0.5 * coarse.cell_x;
  coarse.origin_y = dem.centerY(0) + 0.5 * coarse.cell_y;
  coarse.z.assign(static_cast<std::size_t>(coarse.rows) * coarse.cols, NAN);
  for (int r = 0; r < coarse.rows; ++r)
    for (int c = 0; c < coarse.cols; ++c) coarse.at(r, c) = dem.at(r * step, c * step);
  return terrain::demToMesh(coarse);
}

TriangleMesh displayLod(const TriangleMesh& mesh, std::size_t max_faces,
                        std::vector<std::pair<std::string, std::vector<float>>>& face_attributes) {
  if (mesh.triangles.size() <= max_faces || max_faces == 0) return mesh;
  Bounds b;
  for (const Point& p : mesh.vertices) b.add(p);
  const double area = std::max(1e-9, (b.max.x() - b.min.x()) * (b.max.y() - b.min.y()));
  // A full grid of cells of side c holds about 2 area / c^2 triangles.
  const double c = std::sqrt(2 * area / static_cast<double>(max_faces));
  const auto cols = static_cast<long long>(std::floor((b.max.x() - b.min.x()) / c)) + 1;
  std::map<long long, int> cluster_of_cell;
  std::vector<int> cluster(mesh.vertices.size());
  std::vector<Point> sum;
  std::vector<int> count;
  for (std::size_t v = 0; v < mesh.vertices.size(); ++v) {
    const Point& p = mesh.vertices[v];
    const long long key = static_cast<long long>(std::floor((p.y() - b.min.y()) / c)) * cols + static_cast<long long>(std::floor((p.x() - b.min.x()) / c));
    const auto [it, fresh] = cluster_of_cell.emplace(key, static_cast<int>(sum.size()));
    if (fresh) sum.push_back(Point::Zero()), count.push_back(0);
    cluster[v] = it->second;
    sum[static_cast<std::size_t>(it->second)] += p;
    ++count[static_cast<std::size_t>(it->second)];
  }
  TriangleMesh out;
  out.vertices.resize(sum.size());
  for (std::size_t k = 0; k < sum.size(); ++k) out.vertices[k] = sum[k] / count[k];
  std::set<std::array<int, 3>> seen;
  std::vector<std::size_t> source;
  for (std::size_t t = 0; t < mesh.triangles.size(); ++t) {
    const Triangle& tri = mesh.triangles[t];
    const int a = cluster[static_cast<std::size_t>(tri[0])], b2 = cluster[static_cast<std::size_t>(tri[1])], c2 = cluster[static_cast<std::size_t>(tri[2])];
    if (a == b2 || b2 == c2 || a == c2) continue;
    std::array<int, 3> k{a, b2, c2};
    std::sort(k.begin(), k.end());
    if (!seen.insert(k).second) continue;
    out.triangles.emplace_back(a, b2, c2);
    source.push_back(t);
  }
  for (auto& [name, values] : face_attributes) {
    std::vector<float> kept(source.size());
    for (std::size_t k = 0; k < source.size(); ++k) kept[k] = values[source[k]];
    values = std::move(kept);
  }
  return out;
}

TriangleMesh scanPoints(const PolarScan& scan) {
  TriangleMesh m;
  m.vertices.reserve(scan.samples.size());
  for (const auto& s : scan.samples) m.vertices.push_back(scan.sensor_pose * polarToCartesian(s));
  return m;
}

TriangleMesh filteredOutTriangles(const PolarScan& scan, const terrain::FilterOptions& filters, std::vector<float>& removed_by) {
  const terrain::PolarMesh full = terrain::triangulatePolar(scan);
  // A triangle is known by its three scan samples (the filters renumber vertices).
  auto key = [](const terrain::PolarMesh& m, const Triangle& t) {
    std::array<int, 3> k{m.sample[static_cast<std::size_t>(t[0])], m.sample[static_cast<std::size_t>(t[1])],
                         m.sample[static_cast<std::size_t>(t[2])]};
    std::sort(k.begin(), k.end());
    return k;
  };
  auto kept = [&](const terrain::FilterOptions& o) {
    const terrain::PolarMesh m = terrain::filterArtifacts(full, o);
    std::set<std::array<int, 3>> keys;
    for (const Triangle& t : m.mesh.triangles) keys.insert(key(m, t));
    return keys;
  };
  const double inf = std::numeric_limits<double>::infinity();
  const auto all = kept(filters);
  const auto by_range = kept({filters.min_range_ratio, inf, 90});
  const auto by_perimeter = kept({0, filters.max_perimeter_m, 90});
  std::vector<Triangle> out;
  removed_by.clear();
  for (const Triangle& t : full.mesh.triangles) {
    const auto k = key(full, t);
    if (all.count(k)) continue;
    out.push_back(t);
    removed_by.push_back(!by_range.count(k) ? 1.f : !by_perimeter.count(k) ? 2.f : 3.f);
  }
  return terrain::worldFrameMesh(terrain::withTriangles(full, std::move(out)));
}

namespace {
planning::PlannerOptions costOptionsBeside(const fs::path& planner_json) {
  std::error_code ec;
  if (planner_json.empty() || !fs::exists(planner_json, ec)) return {};
  std::ifstream in(planner_json);
  nlohmann::json j;
  try {
    j = nlohmann::json::parse(in);
  } catch (const nlohmann::json::exception& e) {
    throw ParseError({planner_json.string(), std::nullopt, std::nullopt}, "(document)", "JSON", e.what());
  }
  if (!j.contains("local_planner")) throw ParseError({planner_json.string(), std::nullopt, std::nullopt}, "local_planner", "an object", "nothing");
  return report::costOptionsFromJson(j["local_planner"], planner_json.string());
}
}  // namespace

ItmCosts::ItmCosts(const fs::path& ply, const fs::path& planner_json)
    : itm_(terrain::buildItm(io::readPly(ply.string()))), options_(costOptionsBeside(planner_json)) {}

planning::PlanningContext& ItmCosts::context() {
  if (!context_) context_ = std::make_unique<planning::PlanningContext>(itm_, options_);
  return *context_;
}

nlohmann::json ItmCosts::moveLocked(int from, int to) {
  const int n = static_cast<int>(itm_.cellCount());
  if (from < 0 || from >= n || to < 0 || to >= n) throw RequestError(404, "cells " + std::to_string(from) + ", " + std::to_string(to) + ": out of range");
  nlohmann::json j = report::toJson(context().cost->edgeTerms(from, to));
  j["from"] = from;
  j["to"] = to;
  return j;
}

nlohmann::json ItmCosts::move(int from, int to) {
  std::lock_guard<std::mutex> lock(mutex_);
  return moveLocked(from, to);
}

nlohmann::json ItmCosts::cell(int face) {
  if (face < 0 || face >= static_cast<int>(itm_.cellCount()))
    throw RequestError(404, "face " + std::to_string(face) + ": the ITM has faces 0.." + std::to_string(itm_.cellCount() - 1));
  const auto f = static_cast<std::size_t>(face);
  nlohmann::json j = {{"id", face},
                      {"centroid", report::toJson(itm_.centroid[f])},
                      {"area_m2", itm_.area[f]},
                      {"slope_deg", itm_.slope[f] / kDegree},
                      {"normal", {itm_.normal[f].x(), itm_.normal[f].y(), itm_.normal[f].z()}},
                      {"cost_model", report::costOptionsToJson(options_)}};
  std::lock_guard<std::mutex> lock(mutex_);
  j["traversable"] = context().cost->cellTraversable(face);
  j["moves_in"] = nlohmann::json::array();
  for (int nb : itm_.neighbours[f])
    if (nb >= 0) j["moves_in"].push_back(moveLocked(nb, face));
  return j;
}

const std::vector<float>& ItmCosts::costPerMetre() {
  std::lock_guard<std::mutex> lock(mutex_);
  if (cost_per_m_.size() == itm_.cellCount()) return cost_per_m_;
  std::vector<float> out(itm_.cellCount(), NAN);
  for (std::size_t j = 0; j < itm_.cellCount(); ++j) {
    double sum = 0;
    int n = 0;
    for (int i : itm_.neighbours[j]) {
      if (i < 0) continue;
      const double c = context().cost->edgeCost(i, static_cast<int>(j));
      const double d = (itm_.centroid[j] - itm_.centroid[static_cast<std::size_t>(i)]).norm();
      if (std::isfinite(c) && d > 0) sum += c / d, ++n;
    }
    if (n > 0) out[j] = static_cast<float>(sum / n);
  }
  cost_per_m_ = std::move(out);
  return cost_per_m_;
}

}  // namespace itmnav::cli::console
