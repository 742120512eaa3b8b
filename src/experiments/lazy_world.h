// A MET world and its ray caster, built once, on first use, by whichever thread asks first: the
// shared set-up of a split experiment's units (internal).
#pragma once

#include <memory>
#include <mutex>

#include "itmnav/sim/terrain.h"
#include "itmnav/spatial/ray_caster.h"

namespace itmnav::experiments {

class LazyMetWorld {
 public:
  LazyMetWorld(std::uint64_t seed, sim::TerrainOptions terrain) : seed_(seed), terrain_(std::move(terrain)) {}
  const sim::World& world() const { return built().world; }
  const spatial::RayCaster& caster() const { return *built().caster; }

 private:
  struct Built {
    sim::World world;
    std::unique_ptr<spatial::RayCaster> caster;
  };
  const Built& built() const {
    std::call_once(once_, [this] {
      auto b = std::make_unique<Built>();
      b->world = sim::makeMetWorld(seed_, terrain_);
      b->caster = std::make_unique<spatial::RayCaster>(b->world.mesh);
      built_ = std::move(b);
    });
    return *built_;
  }
  std::uint64_t seed_;
  sim::TerrainOptions terrain_;
  mutable std::once_flag once_;
  mutable std::unique_ptr<Built> built_;
};

}  // namespace itmnav::experiments
