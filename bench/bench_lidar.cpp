// LIDAR simulator kernel: one paper-sized sick360 scan (~111k returns) of the MET preset
// at its full 5 cm detail, and the Embree BVH build over the world mesh.
// Run: build/bench/bench_lidar --benchmark_repetitions=5 --benchmark_report_aggregates_only=true
#include <benchmark/benchmark.h>

#include "itmnav/sim/lidar.h"
#include "itmnav/sim/terrain.h"

namespace {

const itmnav::sim::World& world() {
  static const itmnav::sim::World w = itmnav::sim::makeMetWorld(1);
  return w;
}

void BM_Sick360Scan(benchmark::State& state) {
  const itmnav::spatial::RayCaster caster(world().mesh);
  const auto options = itmnav::sim::sensorPreset("sick360");
  const auto pose = itmnav::sim::sensorPoseAt(caster, 30, 15, 0, options.mast_height_m);
  std::size_t returns = 0, rays = 0;
  for (auto _ : state) {
    const auto scan = itmnav::sim::simulateScan(caster, pose, options);
    returns = scan.samples.size();
    rays = static_cast<std::size_t>(scan.rows) * scan.cols;
    benchmark::DoNotOptimize(scan.samples.data());
  }
  state.counters["returns"] = static_cast<double>(returns);
  state.counters["rays"] = static_cast<double>(rays);
}
BENCHMARK(BM_Sick360Scan)->Unit(benchmark::kMillisecond)->UseRealTime();

void BM_BuildRayCaster(benchmark::State& state) {
  for (auto _ : state) {
    const itmnav::spatial::RayCaster caster(world().mesh);
    benchmark::DoNotOptimize(&caster);
  }
  state.counters["triangles"] = static_cast<double>(world().mesh.triangles.size());
}
BENCHMARK(BM_BuildRayCaster)->Unit(benchmark::kMillisecond)->UseRealTime();

void BM_MakeMetWorld(benchmark::State& state) {
  for (auto _ : state) {
    const auto w = itmnav::sim::makeMetWorld(1);
    benchmark::DoNotOptimize(w.mesh.vertices.data());
  }
}
BENCHMARK(BM_MakeMetWorld)->Unit(benchmark::kMillisecond)->UseRealTime()->Iterations(3);

}  // namespace

BENCHMARK_MAIN();
