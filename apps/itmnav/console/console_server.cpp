#include "console_server.h"

#include <fmt/core.h>

#include <chrono>
#include <cmath>
#include <fstream>
#include <sstream>

#include "cli_util.h"
#include "commands.h"
#include "console_data.h"
#include "mission_output.h"
#include "itmnav/core/errors.h"
#include "itmnav/io/dem_io.h"
#include "itmnav/io/scan_io.h"
#include "itmnav/navigation/mission.h"
#include "itmnav/report/json.h"
#include "itmnav/sim/world_io.h"
#include "itmnav/spatial/ray_caster.h"
#include "itmnav/terrain/dem_mesh.h"

#ifndef ITMNAV_WEB_DIST
#define ITMNAV_WEB_DIST ""
#endif

namespace itmnav::cli::console {
namespace fs = std::filesystem;
using nlohmann::json;

struct ConsoleServer::Live {
  std::string relative;
  fs::path staging, target;
  bool done = false;
};

/// A world folder's global map (for goals) and, once a mission is asked for, the world itself.
struct ConsoleServer::WorldState {
  Dem dem;
  terrain::Itm global_itm;
  std::unique_ptr<planning::PlanningContext> global;
  std::unique_ptr<sim::World> world;
  std::unique_ptr<spatial::RayCaster> caster;
};

fs::path defaultWebDir() {
  fs::path dir = ITMNAV_WEB_DIST;
  if (const char* env = std::getenv("ITMNAV_WEB_DIR"); env && *env) dir = env;
  std::error_code ec;
  if (dir.empty() || !fs::exists(dir / "index.html", ec))
    throw FileError(dir.empty() ? "ITMNAV_WEB_DIR" : (dir / "index.html").string(),
                    "the console's page is not built (npm was not found when itmnav was configured); "
                    "install nodejs and npm, re-run cmake, or set ITMNAV_WEB_DIR to a built page");
  return dir;
}

namespace {

std::string readWhole(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  if (!in) throw FileError(p.string(), "cannot read");
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

const char* contentType(const fs::path& p) {
  const std::string e = p.extension().string();
  if (e == ".html") return "text/html; charset=utf-8";
  if (e == ".js") return "text/javascript; charset=utf-8";
  if (e == ".css") return "text/css; charset=utf-8";
  if (e == ".json" || e == ".map") return "application/json";
  if (e == ".jsonl") return "application/x-ndjson";
  if (e == ".png") return "image/png";
  if (e == ".yaml" || e == ".txt") return "text/plain; charset=utf-8";
  return "application/octet-stream";
}

bool isDemFile(const fs::path& p) {
  const std::string e = p.extension().string();
  return e == ".tif" || e == ".tiff" || e == ".asc" || e == ".img" || e == ".lbl";
}

void sendJson(HttpResponse& res, const json& j, int status = 200) {
  res.status = status;
  res.set_content(j.dump(), "application/json");
}

json parseBody(const std::string& body, const char* expected) {
  try {
    json j = json::parse(body);
    if (!j.is_object()) throw RequestError(400, std::string("request body: expected ") + expected);
    return j;
  } catch (const json::exception& e) {
    throw RequestError(400, std::string("request body: expected ") + expected + " (" + e.what() + ")");
  }
}

Point xyField(const json& j, const char* key, bool required, const Point& fallback) {
  if (!j.contains(key)) {
    if (required) throw RequestError(400, std::string("request body: field '") + key + "' missing: expected [x, y] in metres");
    return fallback;
  }
  const json& v = j[key];
  if (!v.is_array() || v.size() != 2 || !v[0].is_number() || !v[1].is_number() || !std::isfinite(v[0].get<double>()) ||
      !std::isfinite(v[1].get<double>()))
    throw RequestError(400, std::string("request body: field '") + key + "': expected [x, y] in metres, got " + v.dump());
  return {v[0].get<double>(), v[1].get<double>(), NAN};
}

void requireOnMap(const Dem& dem, const Point& p, const char* what) {
  if (!std::isfinite(dem.heightAt(p.x(), p.y())))
    throw RequestError(422, fmt::format("{} ({:.2f}, {:.2f}) is off the global map (x {:.1f}..{:.1f} m, y {:.1f}..{:.1f} m)", what,
                                        p.x(), p.y(), dem.centerX(0), dem.centerX(dem.cols - 1), dem.centerY(dem.rows - 1),
                                        dem.centerY(0)));
}

std::optional<json> readJsonFile(const fs::path& p) {
  std::error_code ec;
  if (!fs::is_regular_file(p, ec)) return std::nullopt;
  try {
    return json::parse(readWhole(p));
  } catch (const json::exception& e) {
    throw ParseError({p.string(), std::nullopt, std::nullopt}, "(document)", "JSON", e.what());
  }
}

/// The complete lines of legs.jsonl (a line being written is left for the next poll).
std::vector<json> readLegs(const fs::path& p) {
  std::vector<json> legs;
  std::error_code ec;
  if (!fs::is_regular_file(p, ec)) return legs;
  const std::string text = readWhole(p);
  std::size_t start = 0;
  for (std::size_t nl; (nl = text.find('\n', start)) != std::string::npos; start = nl + 1) {
    if (nl == start) continue;
    try {
      legs.push_back(json::parse(text.substr(start, nl - start)));
    } catch (const json::exception& e) {
      throw ParseError({p.string(), static_cast<std::int64_t>(legs.size() + 1), std::nullopt}, "(line)", "one JSON object", e.what());
    }
  }
  return legs;
}

bool isMissionDir(const fs::path& d) {
  std::error_code ec;
  return fs::exists(d / "legs.jsonl", ec) || fs::exists(d / "mission.json", ec);
}

std::string parentOf(const std::string& relative) {
  const auto slash = relative.rfind('/');
  return slash == std::string::npos ? "" : relative.substr(0, slash);
}
std::string join(const std::string& dir, const std::string& name) { return dir.empty() ? name : dir + "/" + name; }

}  // namespace

ConsoleServer::ConsoleServer(fs::path root, ServerOptions options)
    : root_(std::move(root)), options_(std::move(options)), server_(makeHttpServer()) {
  if (options_.web_dir.empty()) options_.web_dir = defaultWebDir();
  routes();
}

ConsoleServer::~ConsoleServer() { stop(); }

void ConsoleServer::addLiveMission(const std::string& relative, const fs::path& staging, const fs::path& target) {
  std::lock_guard<std::mutex> lock(mutex_);
  auto l = std::make_shared<Live>();
  l->relative = relative, l->staging = staging, l->target = target;
  live_.push_back(std::move(l));
}

void ConsoleServer::liveMissionDone(const std::string& relative) {
  std::lock_guard<std::mutex> lock(mutex_);
  for (auto& l : live_)
    if (l->relative == relative) l->done = true;
}

fs::path ConsoleServer::resolve(const std::string& relative, bool directory) const {
  {
    std::lock_guard<std::mutex> lock(mutex_);
    for (const auto& l : live_) {
      const bool whole = relative == l->relative;
      const bool under = l->relative.empty() || relative.rfind(l->relative + "/", 0) == 0;
      if (!whole && !under) continue;
      const std::string rest = whole ? "" : relative.substr(l->relative.empty() ? 0 : l->relative.size() + 1);
      std::error_code ec;
      // Until the mission ends its files are in the staged folder; after, in place.
      const fs::path base = !l->done && fs::exists(l->staging, ec) ? l->staging : l->target;
      return resolveInside(base, rest, directory);
    }
  }
  return resolveInside(root_, relative, directory);
}

std::shared_ptr<ItmCosts> ConsoleServer::costs(const std::string& relative) {
  const fs::path file = resolve(relative);
  {
    std::lock_guard<std::mutex> lock(mutex_);
    if (auto it = costs_.find(relative); it != costs_.end()) return it->second;
  }
  fs::path planner;
  try {
    planner = resolve(join(parentOf(relative), "planner.json"));
  } catch (const RequestError&) {
  }
  auto c = std::make_shared<ItmCosts>(file, planner);
  std::lock_guard<std::mutex> lock(mutex_);
  return costs_.emplace(relative, std::move(c)).first->second;
}

Point ConsoleServer::defaultStart() const {
  // Where `itmnav demo` starts: the west end of the world, half way across.
  const auto desc = readJsonFile(root_ / sim::WorldFiles::kDescription);
  if (!desc) throw RequestError(409, "this folder is not a world (no world.json)");
  return {0.06 * desc->value("width_m", 0.0), 0.5 * desc->value("depth_m", 0.0), NAN};
}

json ConsoleServer::folderJson() const {
  json j = {{"root", fs::absolute(root_).filename().string()}, {"missions", json::array()}};
  std::error_code ec;
  const bool is_world = fs::exists(root_ / sim::WorldFiles::kDescription, ec) && fs::exists(root_ / sim::WorldFiles::kGlobalDem, ec);
  j["kind"] = is_world ? "world" : isMissionDir(root_) ? "mission" : "folder";
  if (is_world) {
    const auto desc = readJsonFile(root_ / sim::WorldFiles::kDescription);
    j["world"] = {{"description", *desc}, {"mesh", sim::WorldFiles::kMesh}, {"global_dem", sim::WorldFiles::kGlobalDem}};
    const Point start = defaultStart();
    j["world"]["default_start"] = {start.x(), start.y()};
  }
  std::vector<std::string> found;
  if (fs::is_directory(root_, ec)) {
    if (isMissionDir(root_)) found.push_back("");
    for (auto it = fs::recursive_directory_iterator(root_, fs::directory_options::skip_permission_denied, ec);
         it != fs::recursive_directory_iterator(); it.increment(ec)) {
      if (ec) break;
      if (it.depth() >= 3 || !it->is_directory(ec) || it->is_symlink(ec)) {
        if (it->is_directory(ec)) it.disable_recursion_pending();
        continue;
      }
      const std::string name = it->path().filename().string();
      if (name.find(".tmp") != std::string::npos || name == "node_modules") {
        it.disable_recursion_pending();
        continue;
      }
      if (isMissionDir(it->path())) found.push_back(fs::relative(it->path(), root_).generic_string());
    }
  }
  std::sort(found.begin(), found.end());
  std::lock_guard<std::mutex> lock(mutex_);
  for (const auto& l : live_)
    if (std::find(found.begin(), found.end(), l->relative) == found.end()) found.push_back(l->relative);
  for (const auto& f : found) {
    bool live = false, done = true;
    for (const auto& l : live_)
      if (l->relative == f) live = true, done = l->done;
    j["missions"].push_back({{"path", f}, {"live", live}, {"done", done}});
  }
  j["running"] = mission_running_.load();
  j["running_mission"] = mission_path_;
  j["mission_error"] = mission_error_;
  return j;
}

json ConsoleServer::missionJson(const std::string& relative, std::size_t since) const {
  const fs::path dir = resolve(relative, true);
  json j = {{"path", relative}, {"live", false}, {"done", true}};
  {
    std::lock_guard<std::mutex> lock(mutex_);
    for (const auto& l : live_)
      if (l->relative == relative) j["live"] = true, j["done"] = l->done;
  }
  const auto summary = readJsonFile(dir / "mission.json");
  const auto planner = readJsonFile(dir / "planner.json");
  j["summary"] = summary ? *summary : json(nullptr);
  j["planner"] = planner ? *planner : json(nullptr);
  std::vector<json> legs = readLegs(dir / "legs.jsonl");
  if (legs.empty() && summary && summary->contains("legs"))
    for (const auto& l : (*summary)["legs"]) legs.push_back(l);
  j["legs_total"] = legs.size();
  j["legs"] = json::array();
  for (std::size_t k = since; k < legs.size(); ++k) j["legs"].push_back(legs[k]);
  std::error_code ec;
  j["files"] = {{"terrain", fs::exists(dir / "terrain.tif", ec) ? "terrain.tif" : ""},
                {"global_dem", fs::exists(dir / "global_dem.tif", ec) ? "global_dem.tif" : ""},
                {"map", fs::exists(dir / "map.png", ec) ? "map.png" : ""}};
  return j;
}

ConsoleServer::WorldState& ConsoleServer::world() {
  std::lock_guard<std::mutex> lock(world_mutex_);
  if (!world_) {
    std::error_code ec;
    if (!fs::exists(root_ / sim::WorldFiles::kDescription, ec))
      throw RequestError(409, "this folder is not a world (no world.json): goals are taken on a world folder (itmnav terrain --out)");
    auto w = std::make_unique<WorldState>();
    w->dem = io::readDem((root_ / sim::WorldFiles::kGlobalDem).string());
    w->global_itm = terrain::buildItm(terrain::demToMesh(w->dem));
    const auto o = simMissionOptions(options_.config, options_.rover_file, options_.seed);
    w->global = std::make_unique<planning::PlanningContext>(w->global_itm, navigation::globalPlannerOptions(o.mission));
    world_ = std::move(w);
  }
  return *world_;
}

json ConsoleServer::planRequest(const std::string& body) {
  const json req = parseBody(body, R"({"from": [x, y], "to": [x, y]})");
  WorldState& w = world();
  const Point from = xyField(req, "from", false, defaultStart());
  const Point to = xyField(req, "to", true, Point::Zero());
  requireOnMap(w.dem, from, "start");
  requireOnMap(w.dem, to, "goal");
  std::lock_guard<std::mutex> lock(world_mutex_);  // the context's caches
  const planning::PlanResult r = planning::plan(*w.global, from, to);
  json j = report::planToJson(r, w.global_itm);
  if (r.status != planning::PlanStatus::ok) throw RequestError(422, "no global path: " + r.message);
  return j;
}

json ConsoleServer::startMission(const std::string& body) {
  const json req = parseBody(body, R"({"from": [x, y], "to": [x, y], "seed": S, "max_legs": N})");
  WorldState& w = world();
  const Point from = xyField(req, "from", false, defaultStart());
  const Point to = xyField(req, "to", true, Point::Zero());
  requireOnMap(w.dem, from, "start");
  requireOnMap(w.dem, to, "goal");
  std::uint64_t seed = options_.seed;
  if (req.contains("seed")) {
    if (!req["seed"].is_number_unsigned()) throw RequestError(400, "request body: field 'seed': expected a whole number >= 0");
    seed = req["seed"].get<std::uint64_t>();
  }
  int max_legs = 0;
  if (req.contains("max_legs")) {
    if (!req["max_legs"].is_number_integer() || req["max_legs"].get<int>() < 1 || req["max_legs"].get<int>() > 1000)
      throw RequestError(400, "request body: field 'max_legs': expected a whole number in 1..1000");
    max_legs = req["max_legs"].get<int>();
  }
  bool expected = false;
  if (!mission_running_.compare_exchange_strong(expected, true))
    throw RequestError(409, "a mission is running (" + mission_path_ + "): one at a time");
  std::string relative;
  try {
    fs::create_directories(root_ / "missions");
    for (int n = 1;; ++n) {
      relative = fmt::format("missions/{:03d}", n);
      std::error_code ec;
      if (!fs::exists(root_ / relative, ec)) break;
    }
    if (mission_thread_.joinable()) mission_thread_.join();
  } catch (...) {
    mission_running_ = false;
    throw;
  }
  {
    std::lock_guard<std::mutex> lock(mutex_);
    mission_path_ = relative;
    mission_error_.clear();
  }
  mission_thread_ = std::thread([this, relative, from, to, seed, max_legs] {
    try {
      {
        std::lock_guard<std::mutex> lock(world_mutex_);
        if (!world_->world) {
          world_->world = std::make_unique<sim::World>(sim::readWorld(root_.string()));
          world_->caster = std::make_unique<spatial::RayCaster>(world_->world->mesh);
        }
      }
      experiments::SimMissionOptions o = simMissionOptions(options_.config, options_.rover_file, seed);
      if (max_legs > 0) o.mission.max_legs = max_legs;
      o.mission.stop_requested = [this] { return stopping_.load(); };
      const fs::path out = root_ / relative;
      runMissionCommand(*world_->world, from, to, out.string(), o, "",
                        [&](MissionFolder& folder) { addLiveMission(relative, folder.currentPath(), out); });
    } catch (const std::exception& e) {
      std::lock_guard<std::mutex> lock(mutex_);
      mission_error_ = e.what();
      progress(fmt::format("console: mission {} failed: {}", relative, e.what()));
    }
    liveMissionDone(relative);
    mission_running_ = false;
  });
  return {{"mission", relative}, {"from", {from.x(), from.y()}}, {"to", {to.x(), to.y()}}, {"seed", seed}};
}

void ConsoleServer::routes() {
  auto& s = *server_;
  // Every handler's failures become a JSON error with a status the page can show.
  auto guarded = [](auto handler) {
    return [handler](const HttpRequest& req, HttpResponse& res) {
      try {
        handler(req, res);
      } catch (const RequestError& e) {
        sendJson(res, {{"error", e.what()}}, e.status());
      } catch (const ParseError& e) {
        sendJson(res, {{"error", e.what()}}, 422);
      } catch (const FileError& e) {
        sendJson(res, {{"error", e.what()}}, 422);
      } catch (const std::exception& e) {
        sendJson(res, {{"error", e.what()}}, 500);
      }
    };
  };
  auto param = [](const HttpRequest& req, const char* name) {
    if (!req.has_param(name)) throw RequestError(400, std::string("query parameter '") + name + "' missing");
    return req.get_param_value(name);
  };
  auto integer = [](const std::string& text, const char* name) {
    try {
      std::size_t used = 0;
      const long long v = std::stoll(text, &used);
      if (used != text.size() || v < 0 || v > 2147483647) throw std::invalid_argument(text);
      return static_cast<int>(v);
    } catch (const std::exception&) {
      throw RequestError(400, std::string("query parameter '") + name + "': expected a whole number >= 0, got '" + text + "'");
    }
  };

  s.Get("/favicon.ico", [](const HttpRequest&, HttpResponse& res) { res.status = 204; });
  s.Get("/", guarded([this](const HttpRequest&, HttpResponse& res) {
    res.set_content(readWhole(options_.web_dir / "index.html"), "text/html; charset=utf-8");
  }));
  s.Get(R"(/assets/([A-Za-z0-9_.-]+))", guarded([this](const HttpRequest& req, HttpResponse& res) {
    const fs::path p = resolveInside(options_.web_dir, req.matches[1]);
    res.set_content(readWhole(p), contentType(p));
  }));
  s.Get(R"(/files/(.+))", guarded([this](const HttpRequest& req, HttpResponse& res) {
    const fs::path p = resolve(req.matches[1]);
    res.set_content(readWhole(p), contentType(p));
  }));
  s.Get("/api/folder", guarded([this](const HttpRequest&, HttpResponse& res) { sendJson(res, folderJson()); }));
  s.Get("/api/mission", guarded([this, param, integer](const HttpRequest& req, HttpResponse& res) {
    const std::string since = req.has_param("since") ? req.get_param_value("since") : "0", path = param(req, "path");
    {
      // The console's own mission before its folder holds anything: pending, not missing.
      std::lock_guard<std::mutex> lock(mutex_);
      const bool live = std::any_of(live_.begin(), live_.end(), [&](const auto& l) { return l->relative == path; });
      if (mission_running_ && path == mission_path_ && !live) {
        sendJson(res, {{"path", path}, {"pending", true}, {"live", true}, {"done", false}, {"legs", json::array()}, {"legs_total", 0}});
        return;
      }
    }
    sendJson(res, missionJson(path, static_cast<std::size_t>(integer(since, "since"))));
  }));
  s.Get("/api/mesh", guarded([this, param, integer](const HttpRequest& req, HttpResponse& res) {
    const std::string rel = param(req, "file");
    const fs::path p = resolve(rel);
    std::string body;
    if (isDemFile(p)) {
      const Dem dem = io::readDem(p.string());
      const int step = std::max(1, static_cast<int>(std::ceil(std::sqrt(double(dem.rows) * dem.cols / 250000.0))));
      const TriangleMesh m = demDisplayMesh(dem, step);
      const terrain::Itm itm = terrain::buildItm(m);
      std::vector<float> height(m.triangles.size());
      for (std::size_t t = 0; t < height.size(); ++t) height[t] = static_cast<float>(itm.centroid[t].z());
      auto attributes = displayAttributes(m, itm);
      attributes.emplace_back("height_m", std::move(height));
      body = encodeMesh(m, attributes);
    } else if (p.extension() == ".ply") {
      const auto c = costs(rel);
      auto attributes = displayAttributes(c->itm().mesh, c->itm());
      if (req.has_param("cost") && req.get_param_value("cost") == "1") attributes.emplace_back("cost_per_m", c->costPerMetre());
      if (req.has_param("max_faces")) {
        // The coarse copy the page draws while the view moves (its face ids are not the ITM's).
        const int max_faces = integer(req.get_param_value("max_faces"), "max_faces");
        std::vector<float> source(c->itm().cellCount());
        for (std::size_t t = 0; t < source.size(); ++t) source[t] = static_cast<float>(t);
        attributes.emplace_back("source_face", std::move(source));  // exact in float below 2^24 faces
        body = encodeMesh(displayLod(c->itm().mesh, static_cast<std::size_t>(max_faces), attributes), attributes);
      } else {
        body = encodeMesh(c->itm().mesh, attributes);
      }
    } else {
      throw RequestError(415, "'" + rel + "': a mesh is a .ply, a DEM a .tif, .asc or .img");
    }
    res.set_content(body, "application/octet-stream");
  }));
  // A leg's scan (points) and the triangles its filters removed, in the world frame.
  s.Get("/api/scan", guarded([this, param](const HttpRequest& req, HttpResponse& res) {
    const std::string rel = param(req, "file");
    const PolarScan scan = io::readScan(resolve(rel).string());
    std::vector<std::pair<std::string, std::vector<float>>> none;
    res.set_content(encodeMesh(scanPoints(scan), none), "application/octet-stream");
  }));
  s.Get("/api/filtered", guarded([this, param](const HttpRequest& req, HttpResponse& res) {
    const std::string rel = param(req, "file");
    const PolarScan scan = io::readScan(resolve(rel).string());
    terrain::FilterOptions filters;
    try {
      const auto planner = readJsonFile(resolve(join(parentOf(rel), "planner.json")));
      if (planner && planner->contains("filters")) filters = report::filterOptionsFromJson((*planner)["filters"], "planner.json");
    } catch (const RequestError&) {
    }
    std::vector<float> removed_by;
    const TriangleMesh m = filteredOutTriangles(scan, filters, removed_by);
    res.set_content(encodeMesh(m, {{"removed_by", removed_by}}), "application/octet-stream");
  }));
  s.Get("/api/attribute", guarded([this, param](const HttpRequest& req, HttpResponse& res) {
    const std::string rel = param(req, "file"), name = param(req, "name");
    const auto c = costs(rel);
    std::vector<float> values;
    if (name == "cost_per_m") {
      values = c->costPerMetre();
    } else {
      for (auto& [n, v] : displayAttributes(c->itm().mesh, c->itm()))
        if (n == name) values = std::move(v);
      if (values.empty()) throw RequestError(404, "'" + rel + "' has no face attribute '" + name + "'");
    }
    res.set_content(std::string(reinterpret_cast<const char*>(values.data()), values.size() * sizeof(float)), "application/octet-stream");
  }));
  s.Get("/api/cell", guarded([this, param, integer](const HttpRequest& req, HttpResponse& res) {
    const std::string rel = param(req, "file");
    const int face = integer(param(req, "face"), "face");
    const auto c = costs(rel);
    json j = c->cell(face);
    j["file"] = rel;
    // Where a local plan of this folder's mission crossed the cell: the planner's own edge
    // cost, and the same move asked of the cost model now.
    j["on_plans"] = json::array();
    std::vector<json> legs;
    try {
      legs = readLegs(resolve(join(parentOf(rel), "legs.jsonl")));
    } catch (const RequestError&) {
    }
    const std::string name = fs::path(rel).filename().string();
    for (const auto& leg : legs) {
      if (leg.value("plan_itm_file", "") != name || !leg.contains("plan_cells")) continue;
      const auto& cells = leg["plan_cells"];
      for (std::size_t k = 1; k < cells.size(); ++k)
        if (cells[k].get<int>() == face)
          j["on_plans"].push_back({{"leg", leg["index"]}, {"step", k}, {"from", cells[k - 1]},
                                   {"planner_edge_cost", leg["plan_edge_costs"][k]}, {"terms", c->move(cells[k - 1].get<int>(), face)}});
    }
    sendJson(res, j);
  }));
  s.Get("/api/status", guarded([this](const HttpRequest&, HttpResponse& res) {
    std::lock_guard<std::mutex> lock(mutex_);
    sendJson(res, {{"running", mission_running_.load()}, {"mission", mission_path_}, {"error", mission_error_}});
  }));
  s.Post("/api/plan", guarded([this](const HttpRequest& req, HttpResponse& res) { sendJson(res, planRequest(req.body)); }));
  s.Post("/api/missions", guarded([this](const HttpRequest& req, HttpResponse& res) { sendJson(res, startMission(req.body), 202); }));
  s.set_payload_max_length(1 << 20);
}

void ConsoleServer::start() {
  if (options_.port == 0) {
    port_ = server_->bind_to_any_port(options_.host);
    if (port_ < 0) throw FileError(options_.host, "cannot bind a port for the console");
  } else {
    if (!server_->bind_to_port(options_.host, options_.port))
      throw FileError(fmt::format("{}:{}", options_.host, options_.port), "--port: cannot bind (in use, or not an address of this machine)");
    port_ = options_.port;
  }
  thread_ = std::thread([this] { server_->listen_after_bind(); });
}

void ConsoleServer::stop() {
  stopping_ = true;
  if (mission_thread_.joinable()) mission_thread_.join();
  if (server_) server_->stop();
  if (thread_.joinable()) thread_.join();
}

std::string ConsoleServer::url() const {
  const std::string host = options_.host == "0.0.0.0" ? "localhost" : options_.host;
  return fmt::format("http://{}:{}/", host, port_);
}

}  // namespace itmnav::cli::console
