#include "itmnav/atlas/footprint.h"

#include <cmath>
#include <cstdint>
#include <cstring>
#include <map>
#include <unordered_map>

#include "itmnav/core/errors.h"

namespace itmnav::atlas {

std::size_t Footprint::vertexCount() const {
  std::size_t n = 0;
  for (const auto& r : rings) n += r.size();
  return n;
}

bool Footprint::contains(double x, double y) const {
  int winding = 0;
  for (const auto& ring : rings) {
    for (std::size_t i = 0; i < ring.size(); ++i) {
      const auto& a = ring[i];
      const auto& b = ring[(i + 1) % ring.size()];
      const double side = (b[0] - a[0]) * (y - a[1]) - (x - a[0]) * (b[1] - a[1]);  // > 0: (x, y) left of a->b
      if (a[1] <= y) {
        if (b[1] > y && side > 0) ++winding;
      } else if (b[1] <= y && side < 0) {
        --winding;
      }
    }
  }
  return winding != 0;
}

namespace {
void put(std::string& out, const void* p, std::size_t n) { out.append(static_cast<const char*>(p), n); }
}  // namespace

std::string Footprint::toBytes() const {
  std::string out;
  const auto count = static_cast<std::uint32_t>(rings.size());
  put(out, &count, sizeof count);
  for (const auto& ring : rings) {
    const auto n = static_cast<std::uint32_t>(ring.size());
    put(out, &n, sizeof n);
    put(out, ring.data(), ring.size() * sizeof(ring[0]));
  }
  return out;
}

Footprint Footprint::fromBytes(const std::string& bytes) {
  Footprint f;
  std::size_t at = 0;
  auto take = [&](void* p, std::size_t n) {
    if (bytes.size() - at < n) throw InvalidArgument("atlas: a footprint's bytes end early");
    std::memcpy(p, bytes.data() + at, n);
    at += n;
  };
  std::uint32_t count = 0;
  take(&count, sizeof count);
  if (count > bytes.size() / sizeof(std::uint32_t)) throw InvalidArgument("atlas: a footprint with more rings than bytes");
  f.rings.resize(count);
  for (auto& ring : f.rings) {
    std::uint32_t n = 0;
    take(&n, sizeof n);
    if (n > (bytes.size() - at) / sizeof(ring[0])) throw InvalidArgument("atlas: a footprint ring runs past its bytes");
    ring.resize(n);
    take(ring.data(), n * sizeof(ring[0]));
  }
  if (at != bytes.size()) throw InvalidArgument("atlas: bytes after a footprint's last ring");
  return f;
}

Footprint meshFootprint(const TriangleMesh& mesh, const Pose& pose) {
  // Directed edges of every triangle; an edge whose reverse is absent is on the boundary.
  auto key = [](int a, int b) { return (static_cast<std::uint64_t>(static_cast<std::uint32_t>(a)) << 32) | static_cast<std::uint32_t>(b); };
  std::unordered_map<std::uint64_t, int> directed;
  directed.reserve(mesh.triangles.size() * 3);
  for (const Triangle& t : mesh.triangles)
    for (int k = 0; k < 3; ++k) ++directed[key(t[k], t[(k + 1) % 3])];
  std::multimap<int, int> next;  // boundary edges a -> b
  for (const auto& [edge, count] : directed) {
    const int a = static_cast<int>(edge >> 32), b = static_cast<int>(edge & 0xffffffffu);
    const auto reverse = directed.find(key(b, a));
    const int opposite = reverse == directed.end() ? 0 : reverse->second;
    for (int k = opposite; k < count; ++k) next.emplace(a, b);  // unmatched copies only
  }
  Footprint f;
  while (!next.empty()) {
    std::vector<std::array<double, 2>> ring;
    auto it = next.begin();
    const int start = it->first;
    int at = start;
    do {
      const Point p = pose * mesh.vertices[static_cast<std::size_t>(at)];
      ring.push_back({p.x(), p.y()});
      const int to = it->second;
      next.erase(it);
      at = to;
      it = next.find(at);
    } while (at != start && it != next.end());
    if (ring.size() >= 3) f.rings.push_back(std::move(ring));
  }
  return f;
}

Footprint boxFootprint(double min_x, double max_x, double min_y, double max_y) {
  Footprint f;
  f.rings.push_back({{{min_x, min_y}}, {{max_x, min_y}}, {{max_x, max_y}}, {{min_x, max_y}}});
  return f;
}

}  // namespace itmnav::atlas
