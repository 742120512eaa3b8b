// The Atlas's maps: payloads (in the file or beside it, SHA-256 checked), bounds in the R*Tree,
// footprints for the exact covering test, and the queries on them.
#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <set>
#include <sstream>

#include "atlas_db.h"
#include "sha256.h"

namespace itmnav::atlas {

namespace fs = std::filesystem;

namespace {

std::string readPayloadFile(const fs::path& file, const std::string& why) {
  std::ifstream in(file, std::ios::binary);
  if (!in) throw FileError(file.string(), why);
  std::ostringstream bytes;
  bytes << in.rdbuf();
  return bytes.str();
}

void checkBounds(const std::optional<SiteBounds>& b) {
  if (b && !(b->min_x <= b->max_x && b->min_y <= b->max_y && std::isfinite(b->min_x + b->max_x + b->min_y + b->max_y))) {
    throw InvalidArgument("atlas: map bounds must be finite with min <= max");
  }
}

void checkFootprint(const Footprint& f) {
  for (const auto& ring : f.rings) {
    if (ring.size() < 3) throw InvalidArgument("atlas: a footprint ring needs at least 3 vertices");
    for (const auto& v : ring)
      if (!std::isfinite(v[0]) || !std::isfinite(v[1])) throw InvalidArgument("atlas: a footprint's vertices must be finite");
  }
}

/// The R*Tree holds 32-bit floats: widened outwards so that it never misses; the exact test
/// against the doubles in `maps` follows every query.
double widened(double v, double direction) { return std::nextafter(static_cast<double>(static_cast<float>(v)), direction); }

}  // namespace

MapRecord Atlas::Impl::mapFrom(const Statement& s) const {
  MapRecord m;
  m.id = s.integer(0);
  m.kind = s.text(1);
  m.sensor = s.text(2);
  m.time = s.real(3);
  m.frame = s.text(4);
  m.metadata_json = s.text(5);
  m.payload_path = s.isNull(6) ? "" : s.text(6);
  m.payload_sha256 = s.text(7);
  if (!s.isNull(8)) m.bounds = SiteBounds{s.real(8), s.real(9), s.real(10), s.real(11)};
  if (!s.isNull(12)) {
    try {
      m.footprint = Footprint::fromBytes(s.blob(12));
    } catch (const InvalidArgument& e) {
      throw FileError(path, "map " + std::to_string(m.id) + "'s footprint is damaged: " + e.what());
    }
  }
  return m;
}

void Atlas::Impl::checkPayload(const MapRecord& m) const {
  const std::string digest = detail::sha256Hex(m.payload);
  if (digest != m.payload_sha256) {
    throw ParseError({m.payload_path.empty() ? path : (fs::path(path).parent_path() / m.payload_path).string(), std::nullopt, std::nullopt},
                     "payload of map " + std::to_string(m.id), "SHA-256 " + m.payload_sha256 + " (as stored)",
                     digest + ": changed since it was added");
  }
}

long long Atlas::Impl::insertMap(MapRecord m) const {
  if (m.kind.empty()) throw InvalidArgument("atlas: a map needs a kind (scan, itm, dem, image, ...)");
  checkBounds(m.bounds);
  checkFootprint(m.footprint);
  if (!std::isfinite(m.time)) throw InvalidArgument("atlas: map time must be finite");
  if (!m.payload_path.empty()) {
    if (fs::path(m.payload_path).is_absolute()) throw InvalidArgument("atlas: a payload path is relative to the Atlas's folder");
    m.payload_sha256 = detail::sha256Hex(readPayloadFile(fs::path(path).parent_path() / m.payload_path, "cannot read the payload file"));
    m.payload.clear();
  } else {
    m.payload_sha256 = detail::sha256Hex(m.payload);
  }
  Statement s(*this,
              "INSERT INTO maps(kind, sensor, time, frame, metadata, payload, payload_path, payload_sha256, min_x, max_x, min_y, "
              "max_y, footprint) VALUES (?, ?, ?, ?, ?, ?, ?, ?, ?, ?, ?, ?, ?)");
  s.bind(1, m.kind).bind(2, m.sensor).bind(3, m.time).bind(4, m.frame).bind(5, m.metadata_json);
  if (m.payload_path.empty())
    s.bindBlob(6, m.payload).bindNull(7);
  else
    s.bindNull(6).bind(7, m.payload_path);
  s.bind(8, m.payload_sha256);
  if (m.bounds)
    s.bind(9, m.bounds->min_x).bind(10, m.bounds->max_x).bind(11, m.bounds->min_y).bind(12, m.bounds->max_y);
  else
    s.bindNull(9).bindNull(10).bindNull(11).bindNull(12);
  if (m.footprint.empty())
    s.bindNull(13);
  else
    s.bindBlob(13, m.footprint.toBytes());
  s.run();
  const long long id = sqlite3_last_insert_rowid(db);
  if (m.bounds) {
    Statement r(*this, "INSERT INTO map_bounds(id, min_x, max_x, min_y, max_y) VALUES (?, ?, ?, ?, ?)");
    r.bind(1, id).bind(2, widened(m.bounds->min_x, -1e300)).bind(3, widened(m.bounds->max_x, 1e300));
    r.bind(4, widened(m.bounds->min_y, -1e300)).bind(5, widened(m.bounds->max_y, 1e300));
    r.run();
  }
  return id;
}

long long Atlas::addMap(MapRecord m) { return addMaps({std::move(m)}).front(); }

std::vector<long long> Atlas::addMaps(std::vector<MapRecord> maps) { return addMaps(std::move(maps), nullptr); }

std::vector<long long> Atlas::addMaps(std::vector<MapRecord> maps, const std::function<std::vector<Relation>(const std::vector<long long>&)>& relate) {
  Impl::Transaction t(*impl_);
  std::vector<long long> ids;
  ids.reserve(maps.size());
  for (auto& m : maps) ids.push_back(impl_->insertMap(std::move(m)));
  if (relate)
    for (const Relation& r : relate(ids)) impl_->insertRelation(r);
  t.commit();
  return ids;
}

MapRecord Atlas::map(long long id, bool with_payload) const {
  const std::string sql = std::string("SELECT ") + Impl::kMapColumns + ", payload FROM maps WHERE id = ?";
  Impl::Statement s(*impl_, sql.c_str());
  s.bind(1, id);
  if (!s.step()) throw InvalidArgument(impl_->path + ": no map " + std::to_string(id));
  MapRecord m = impl_->mapFrom(s);
  if (!with_payload) return m;
  m.payload = m.payload_path.empty() ? s.blob(13)
                                     : readPayloadFile(fs::path(impl_->path).parent_path() / m.payload_path,
                                                       "map " + std::to_string(id) + "'s payload file is missing");
  impl_->checkPayload(m);
  return m;
}

std::vector<MapRecord> Atlas::maps(const std::string& kind, const std::string& sensor, double time_min, double time_max) const {
  const std::string sql = std::string("SELECT ") + Impl::kMapColumns +
                          " FROM maps WHERE (?1 = '' OR kind = ?1) AND (?2 = '' OR sensor = ?2) AND time >= ?3 AND time <= ?4 ORDER BY id";
  Impl::Statement s(*impl_, sql.c_str());
  s.bind(1, kind).bind(2, sensor).bind(3, time_min).bind(4, time_max);
  std::vector<MapRecord> out;
  while (s.step()) out.push_back(impl_->mapFrom(s));
  return out;
}

std::vector<long long> Atlas::mapsCovering(double x, double y) const {
  Impl::Statement s(*impl_,
                    "SELECT maps.id, maps.footprint FROM map_bounds JOIN maps ON maps.id = map_bounds.id"
                    " WHERE map_bounds.min_x <= ?1 AND map_bounds.max_x >= ?1 AND map_bounds.min_y <= ?2 AND map_bounds.max_y >= ?2"
                    " AND maps.min_x <= ?1 AND maps.max_x >= ?1 AND maps.min_y <= ?2 AND maps.max_y >= ?2 ORDER BY maps.id");
  s.bind(1, x).bind(2, y);
  std::vector<long long> out;
  while (s.step()) {
    if (!s.isNull(1)) {
      Footprint f;
      try {
        f = Footprint::fromBytes(s.blob(1));
      } catch (const InvalidArgument& e) {
        throw FileError(impl_->path, "map " + std::to_string(s.integer(0)) + "'s footprint is damaged: " + e.what());
      }
      if (!f.contains(x, y)) continue;
    }
    out.push_back(s.integer(0));
  }
  return out;
}

void Atlas::place(long long map, std::optional<SiteBounds> bounds, const Footprint& footprint) {
  checkBounds(bounds);
  checkFootprint(footprint);
  Impl::Transaction t(*impl_);
  if (!impl_->mapExists(map)) throw InvalidArgument(impl_->path + ": no map " + std::to_string(map));
  Impl::Statement s(*impl_, "UPDATE maps SET min_x = ?, max_x = ?, min_y = ?, max_y = ?, footprint = ? WHERE id = ?");
  if (bounds)
    s.bind(1, bounds->min_x).bind(2, bounds->max_x).bind(3, bounds->min_y).bind(4, bounds->max_y);
  else
    s.bindNull(1).bindNull(2).bindNull(3).bindNull(4);
  if (footprint.empty())
    s.bindNull(5);
  else
    s.bindBlob(5, footprint.toBytes());
  s.bind(6, map);
  s.run();
  Impl::Statement drop(*impl_, "DELETE FROM map_bounds WHERE id = ?");
  drop.bind(1, map);
  drop.run();
  if (bounds) {
    Impl::Statement r(*impl_, "INSERT INTO map_bounds(id, min_x, max_x, min_y, max_y) VALUES (?, ?, ?, ?, ?)");
    r.bind(1, map).bind(2, widened(bounds->min_x, -1e300)).bind(3, widened(bounds->max_x, 1e300));
    r.bind(4, widened(bounds->min_y, -1e300)).bind(5, widened(bounds->max_y, 1e300));
    r.run();
  }
  t.commit();
}

std::vector<long long> Atlas::mapsNearPath(const std::vector<Point>& path, double distance) const {
  std::set<long long> found;
  for (std::size_t i = 0; i < path.size(); ++i) {
    const Point& a = path[i];
    const Point& b = i + 1 < path.size() ? path[i + 1] : path[i];
    Impl::Statement q(*impl_,
                      "SELECT maps.id, maps.min_x, maps.max_x, maps.min_y, maps.max_y FROM map_bounds JOIN maps ON maps.id = map_bounds.id"
                      " WHERE map_bounds.max_x >= ?1 AND map_bounds.min_x <= ?2 AND map_bounds.max_y >= ?3 AND map_bounds.min_y <= ?4");
    q.bind(1, std::min(a.x(), b.x()) - distance).bind(2, std::max(a.x(), b.x()) + distance);
    q.bind(3, std::min(a.y(), b.y()) - distance).bind(4, std::max(a.y(), b.y()) + distance);
    while (q.step()) {
      const SiteBounds box{q.real(1), q.real(2), q.real(3), q.real(4)};
      if (segmentBoxDistance(a, b, box) <= distance) found.insert(q.integer(0));
    }
  }
  return {found.begin(), found.end()};
}

double segmentBoxDistance(const Point& a, const Point& b, const SiteBounds& box) {
  // The distance from a point of the segment to the box is convex along it: ternary search
  // to 1e-9 of the segment's length finds its minimum.
  auto at = [&](double t) {
    const double x = a.x() + (b.x() - a.x()) * t, y = a.y() + (b.y() - a.y()) * t;
    const double dx = std::max({box.min_x - x, 0.0, x - box.max_x});
    const double dy = std::max({box.min_y - y, 0.0, y - box.max_y});
    return std::hypot(dx, dy);
  };
  double lo = 0, hi = 1;
  for (int k = 0; k < 100 && hi - lo > 1e-12; ++k) {
    const double m1 = lo + (hi - lo) / 3, m2 = hi - (hi - lo) / 3;
    if (at(m1) <= at(m2)) hi = m2;
    else lo = m1;
  }
  return std::min({at(0), at(1), at(0.5 * (lo + hi))});
}

}  // namespace itmnav::atlas
