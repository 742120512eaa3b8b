// The executive's maps: each ITM kept in its own (sensor) frame with an id and the pose that
// places it in the world, so that a better pose (scan matching, a loop closure) re-places the map
// without touching its geometry. World coordinates are derived on demand.
// MapStore is the interface; AtlasMapStore keeps the maps in an Atlas (paper §8): in a file with
// `itmnav mission --atlas DB`, in memory otherwise. There a map's pose is not stored but derived
// through the chain of relations from the site, so a new relation re-places every map after it.
#pragma once

#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "itmnav/atlas/atlas.h"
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
  /// Stores one leg's map: its sensor-frame mesh, the sensor's pose estimate (with its
  /// covariance) when it scanned, and the scan itself (kept when the store keeps scans).
  /// Returns the map's id (0, 1, ... in the order added).
  virtual int add(TriangleMesh sensor_frame_mesh, const PoseWithCovariance& sensor_estimate, const PolarScan* scan = nullptr) = 0;
  virtual std::size_t size() const = 0;
  /// The map with the pose that places it now.
  virtual const LocalMap& map(int id) const = 0;
  /// The map as the planner reads it, in the world frame.
  virtual const terrain::Itm& worldItm(int id) const = 0;
  /// Ids of the maps with terrain under (x, y), or a cell centroid within `radius` of it in
  /// xy, newest first.
  virtual std::vector<int> mapsCovering(double x, double y, double radius = 0) const = 0;
  /// The map's sensor pose as the store derives it now, with its covariance.
  virtual PoseWithCovariance estimate(int id) const = 0;
  /// Adds a relation between two maps (where `to`'s sensor frame lies in `from`'s): a scan
  /// match, an operator's word. Every pose derived through it follows.
  virtual void relate(int from, int to, const PoseWithCovariance& relative, const std::string& source) = 0;
  /// Adds a relation from the site (the world frame) to the map: where its sensor frame lies in
  /// the world, by a match against the global map, say.
  virtual void placeInSite(int id, const PoseWithCovariance& sensor_in_site, const std::string& source) = 0;
  /// Turns map `id` about its own origin by exp(`body_rotation`) (its own frame), with
  /// `rotation_covariance` as the rotation's uncertainty (its frame), by superseding the
  /// odometry relation that places it (from the previous map, or from the site for the first):
  /// every map placed through it turns with it.
  virtual void turnAtItsOrigin(int id, const Vector& body_rotation, const Eigen::Matrix3d& rotation_covariance) = 0;
  /// The pose source was corrected to `sensor_estimate` at the newest map: the next map's
  /// odometry relation starts from it.
  virtual void correctedTo(const PoseWithCovariance& sensor_estimate) = 0;
};

struct AtlasMapStoreOptions {
  std::string mission = "mission";  ///< labels the maps (their metadata)
  bool keep_scans = false;          ///< store each leg's scan beside its ITM
  double time = 0;                  ///< acquisition time written on the maps (seconds)
};

/// The maps of one mission in an Atlas. A `site` map (the world frame) is the Atlas's anchor,
/// made when absent and shared by the missions of one Atlas. Per leg, in one transaction: the
/// ITM (kind `itm`, PLY bytes, sensor frame, bounds and footprint in the site), the scan when kept
/// (kind `scan`), a `derived` relation scan -> ITM, and the `odometry` relation from the previous
/// leg's map (from the site for the first leg): the two estimates' relative pose with their
/// covariances taken as independent (conservative: at rest odometry re-reads its compass, so
/// heading errors do not add up by increments; a scan match then weighs more). Meshes are also
/// kept decoded in memory for the planner.
class AtlasMapStore : public MapStore {
 public:
  /// `atlas` must outlive the store.
  AtlasMapStore(atlas::Atlas& atlas, AtlasMapStoreOptions options);
  int add(TriangleMesh sensor_frame_mesh, const PoseWithCovariance& sensor_estimate, const PolarScan* scan = nullptr) override;
  std::size_t size() const override { return entries_.size(); }
  const LocalMap& map(int id) const override;
  const terrain::Itm& worldItm(int id) const override;
  std::vector<int> mapsCovering(double x, double y, double radius = 0) const override;
  PoseWithCovariance estimate(int id) const override;
  void relate(int from, int to, const PoseWithCovariance& relative, const std::string& source) override;
  void placeInSite(int id, const PoseWithCovariance& sensor_in_site, const std::string& source) override;
  void turnAtItsOrigin(int id, const Vector& body_rotation, const Eigen::Matrix3d& rotation_covariance) override;
  void correctedTo(const PoseWithCovariance& sensor_estimate) override { previous_estimate_ = sensor_estimate; }
  /// The map's id in the Atlas (its ITM), and its scan's when kept.
  long long atlasId(int id) const;
  std::optional<long long> atlasScanId(int id) const;
  const atlas::Atlas& atlas() const { return atlas_; }

 private:
  struct World {  // derived from a map and its pose
    terrain::Itm itm;
    std::unique_ptr<planning::CellLocator> locator;
    Bounds bounds;
  };
  struct Entry {
    LocalMap map;
    long long itm = 0;
    std::optional<long long> scan;
    long long pose_stamp = -1;  ///< relations_ when map.pose was derived
    std::unique_ptr<World> world;
  };
  const Entry& entry(int id) const;  ///< with its pose derived from the relations as they are now
  atlas::Atlas& atlas_;
  AtlasMapStoreOptions options_;
  long long site_ = 0;
  std::optional<PoseWithCovariance> previous_estimate_;
  long long relations_ = 0;  ///< relations added through the store: when it changes, poses are derived again
  mutable std::vector<Entry> entries_;
};

}  // namespace itmnav::navigation
