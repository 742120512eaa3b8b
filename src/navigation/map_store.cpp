#include "itmnav/navigation/map_store.h"

#include <string>

#include "itmnav/core/errors.h"
#include "itmnav/core/geometry.h"

namespace itmnav::navigation {

TriangleMesh LocalMap::worldMesh() const { return transformed(mesh, pose); }

int InMemoryMapStore::add(TriangleMesh sensor_frame_mesh, const Pose& pose) {
  LocalMap m;
  m.id = static_cast<int>(maps_.size());
  m.mesh = std::move(sensor_frame_mesh);
  m.pose = pose;
  maps_.push_back(std::move(m));
  world_.emplace_back();
  return maps_.back().id;
}

const LocalMap& InMemoryMapStore::map(int id) const {
  if (id < 0 || id >= static_cast<int>(maps_.size())) throw InvalidArgument("map store: no map with id " + std::to_string(id));
  return maps_[id];
}

void InMemoryMapStore::setPose(int id, const Pose& pose) {
  map(id);  // checks the id
  maps_[id].pose = pose;
  world_[id].reset();
}

const InMemoryMapStore::World& InMemoryMapStore::world(int id) const {
  const LocalMap& m = map(id);
  if (!world_[id]) {
    auto w = std::make_unique<World>();
    w->itm = terrain::buildItm(m.worldMesh());
    w->locator = std::make_unique<planning::CellLocator>(w->itm);
    w->bounds = meshBounds(w->itm.mesh);
    world_[id] = std::move(w);
  }
  return *world_[id];
}

const terrain::Itm& InMemoryMapStore::worldItm(int id) const { return world(id).itm; }

std::vector<int> InMemoryMapStore::mapsCovering(double x, double y, double radius) const {
  std::vector<int> ids;
  for (int id = static_cast<int>(maps_.size()) - 1; id >= 0; --id) {
    if (maps_[id].mesh.triangles.empty()) continue;
    const World& w = world(id);
    if (x < w.bounds.min.x() - radius || x > w.bounds.max.x() + radius || y < w.bounds.min.y() - radius || y > w.bounds.max.y() + radius)
      continue;
    const bool under = w.locator->locate(x, y) >= 0;
    if (under || (radius > 0 && w.locator->nearestCell(x, y, radius, [](int) { return true; }).first >= 0)) ids.push_back(id);
  }
  return ids;
}

}  // namespace itmnav::navigation
