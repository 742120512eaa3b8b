// What the console's page reads, computed by the backend: meshes in a compact binary form,
// per-face colouring attributes, and a cell's cost terms as the planner's own cost model gives
// them (never recomputed in JavaScript).
#pragma once

#include <filesystem>
#include <map>
#include <memory>
#include <mutex>
#include <stdexcept>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "itmnav/core/dem.h"
#include "itmnav/core/types.h"
#include "itmnav/planning/planner.h"
#include "itmnav/terrain/artifact_filters.h"
#include "itmnav/terrain/itm.h"

namespace itmnav::cli::console {

/// A request the server refuses: an HTTP status and a message for the page.
class RequestError : public std::runtime_error {
 public:
  RequestError(int status, const std::string& message) : std::runtime_error(message), status_(status) {}
  int status() const { return status_; }

 private:
  int status_;
};

/// `relative` (as a request names it, '/'-separated) inside `root`, or RequestError 403/404: no
/// absolute path, no `..`, no backslash, and nothing that a symbolic link leads out of `root`.
/// A file, or with `directory` a folder ("" is `root` itself).
std::filesystem::path resolveInside(const std::filesystem::path& root, const std::string& relative, bool directory = false);

/// The binary mesh the page reads (little-endian):
///   "ITMB", uint32 header length H, H bytes of JSON (padded with spaces to a multiple of 4):
///     {"vertices": V, "faces": F, "origin": [x, y, z], "face_attributes": [names]},
///   float32[3V] vertex positions relative to the origin, uint32[3F] indices,
///   float32[F] per face attribute in the header's order (NaN: no value).
std::string encodeMesh(const TriangleMesh& mesh, const std::vector<std::pair<std::string, std::vector<float>>>& face_attributes);

/// Every face attribute the PLY carries, plus slope_deg (from the mesh, against +z).
std::vector<std::pair<std::string, std::vector<float>>> displayAttributes(const TriangleMesh& mesh, const terrain::Itm& itm);

/// A DEM as a display mesh: every `step`-th post, holes left out.
TriangleMesh demDisplayMesh(const Dem& dem, int step);

/// A display copy of `mesh` with at most about `max_faces` triangles, for drawing while the view
/// moves: vertices merged on an xy grid (each cluster at its vertices' mean), collapsed and
/// repeated triangles dropped; each kept triangle takes the attributes of the first face that
/// became it. The mesh itself when it is small enough.
TriangleMesh displayLod(const TriangleMesh& mesh, std::size_t max_faces, std::vector<std::pair<std::string, std::vector<float>>>& face_attributes);

/// The scan's returns in the world frame (its sensor pose applied), as mesh vertices.
TriangleMesh scanPoints(const PolarScan& scan);
/// The triangles of the scan's polar triangulation that the filters removed (paper §4), in the
/// world frame, and for each the filter that removed it first: 1 range ratio (shadow),
/// 2 perimeter (frontier), 3 incidence (seen edge-on).
TriangleMesh filteredOutTriangles(const PolarScan& scan, const terrain::FilterOptions& filters, std::vector<float>& removed_by);

/// An ITM file with the planner's cost model over it. The cost options come from the
/// planner.json beside the file (a mission folder's), the planner's defaults otherwise.
class ItmCosts {
 public:
  /// Reads the PLY; the cost model is built on the first question.
  ItmCosts(const std::filesystem::path& ply, const std::filesystem::path& planner_json);
  const terrain::Itm& itm() const { return itm_; }
  /// id, centroid, area_m2, slope_deg, normal, traversable, and for every neighbour i the
  /// terms of the move from i into the cell (planning::EdgeTerms). RequestError 404 when out of range.
  nlohmann::json cell(int face);
  /// The terms of the move from `from` into `to` (neighbours or not: the planner only asks neighbours).
  nlohmann::json move(int from, int to);
  /// Per face: Eq. 1's cost per metre of the moves into it from its neighbours, mean over the
  /// finite ones; NaN when none is finite (no way in).
  const std::vector<float>& costPerMetre();

 private:
  planning::PlanningContext& context();  // under mutex_
  nlohmann::json moveLocked(int from, int to);
  terrain::Itm itm_;
  planning::PlannerOptions options_;
  std::unique_ptr<planning::PlanningContext> context_;
  std::vector<float> cost_per_m_;
  std::mutex mutex_;  // the cost model caches footprints: one question at a time
};

}  // namespace itmnav::cli::console
