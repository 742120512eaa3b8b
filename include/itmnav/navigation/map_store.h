// The executive's maps: each ITM kept in its own (sensor) frame with an id and the pose that
// places it in the world, so that a later, better pose (scan matching, a loop closure)
// re-places the map without touching its geometry. World coordinates are derived on demand.
// MapStore is the interface; InMemoryMapStore keeps one mission's maps; the Atlas (issue 17)
// implements it on disk.
#pragma once

#include <memory>
#include <optional>
#include <vector>

#include "itmnav/core/types.h"
#include "itmnav/planning/cell_locator.h"
#include "itmnav/terrain/itm.h"

namespace itmnav::navigation {

struct LocalMap {
  int id = -1;
  TriangleMesh mesh;            ///< sensor frame
  Pose pose = Pose::Identity(); ///< sensor frame -> world
  /// The mesh's vertices in the world frame (normals carried along).
  TriangleMesh worldMesh() const;
};

class MapStore {
 public:
  virtual ~MapStore() = default;
  /// Stores a map (sensor-frame mesh and the pose that places it); returns its id.
  virtual int add(TriangleMesh sensor_frame_mesh, const Pose& pose) = 0;
  virtual std::size_t size() const = 0;
  virtual const LocalMap& map(int id) const = 0;
  /// Re-places map `id`; its world ITM follows.
  virtual void setPose(int id, const Pose& pose) = 0;
  /// The map as the planner reads it, in the world frame.
  virtual const terrain::Itm& worldItm(int id) const = 0;
  /// Ids of the maps with terrain under (x, y), or a cell centroid within `radius` of it in
  /// xy, newest first.
  virtual std::vector<int> mapsCovering(double x, double y, double radius = 0) const = 0;
};

class InMemoryMapStore : public MapStore {
 public:
  int add(TriangleMesh sensor_frame_mesh, const Pose& pose) override;
  std::size_t size() const override { return maps_.size(); }
  const LocalMap& map(int id) const override;
  void setPose(int id, const Pose& pose) override;
  const terrain::Itm& worldItm(int id) const override;
  std::vector<int> mapsCovering(double x, double y, double radius = 0) const override;

 private:
  struct World {  // derived from a map and its pose
    terrain::Itm itm;
    std::unique_ptr<planning::CellLocator> locator;
    Bounds bounds;
  };
  const World& world(int id) const;
  std::vector<LocalMap> maps_;
  mutable std::vector<std::unique_ptr<World>> world_;  // built on first use, dropped by setPose
};

}  // namespace itmnav::navigation
